site_name: robodyn
site_description: Robot manipulators — modelling, kinematics, dynamics, identification and control, with a fast Rust core
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  _ext/
hooks:
  - docs/_ext/site.py
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    - scheme: default
      primary: indigo
plugins:
  - search
  - mkdocs-jupyter:
      # the notebooks are executed by tests/test_notebooks.py; ROBODYN_DOCS_EXECUTE=1 renders outputs too
      execute: !ENV [ROBODYN_DOCS_EXECUTE, false]
      include: ["course/*.ipynb"]
      include_source: true
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          # the installed package (its compiled _core documents the Rust methods)
          options:
            extensions:
              - docs/_ext/site.py:DoctestFence
            docstring_style: google
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences
  - pymdownx.highlight
extra_javascript: []
not_in_nav: |
  /img/*
nav:
  - Home: index.md
  - Guides:
      - 3D viewer, teach and playback: viewer.md
      - Robot files: robot_files.md
      - Inverse kinematics: ik.md
      - Dynamics: dynamics.md
      - Lagrange in closed form: lagrange.md
      - Identification: identification.md
      - "ROS 2: bags, xacro, trajectories": ros.md
      - Control: control.md
      - Collision and obstacle avoidance: collision.md
      - Time-optimal and jerk-limited motion: trajectories.md
      - What the peers compute: peers.md
      - URDF arms on the fast kernels: urdf_fast.md
      - Beyond one machine (pickle, Dask): distributed.md
      - Robustness and errors: robustness.md
      - Glossary (ISO 8373 / JIS B 0134): glossary.md
      - Architecture: architecture.md
  - Course:
      - 1 Robots, joints, mobility: course/01_robots.ipynb
      - 2 Rotations and transforms: course/02_rotations.ipynb
      - 3 DH and forward kinematics: course/03_dh_fk.ipynb
      - 4 Jacobian, singularities, statics: course/04_jacobian.ipynb
      - 5 Inverse kinematics: course/05_ik.ipynb
      - 6 Trajectories, teach and playback: course/06_trajectories.ipynb
      - 7 Dynamics: course/07_dynamics.ipynb
      - 8 Identification: course/08_identification.ipynb
      - 9 Control: course/09_control.ipynb
      - 10 Redundancy and obstacle avoidance: course/10_redundancy.ipynb
  - API reference:
      - Robot: api/robot.md
      - Models: api/models.md
      - Spatial maths: api/spatial.md
      - Trajectories: api/trajectory.md
      - Mechanisms: api/mechanism.md
      - Inverse kinematics: api/ik.md
      - Symbolic dynamics: api/symbolic.md
      - Identification: api/identification.md
      - Control: api/control.md
      - Viewer and plotting: api/viewer.md
      - "ROS 2 files": api/ros.md
      - Distributed (Dask): api/distributed.md
      - Errors: api/errors.md
