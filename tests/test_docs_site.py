"""The documentation site builds with ``mkdocs build --strict`` (no broken link, no missing
reference) and holds the guides, the course notebooks and the API reference."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("mkdocs", reason="the docs-site test needs the docs extra (mkdocs, mkdocs-material, ...)")
pytest.importorskip("mkdocstrings", reason="the docs-site test needs mkdocstrings[python] (docs extra)")
pytest.importorskip("mkdocs_jupyter", reason="the docs-site test needs mkdocs-jupyter (docs extra)")

ROOT = Path(__file__).resolve().parents[1]


def test_site_builds_strictly(tmp_path):
    # the installed robodyn, whose compiled _core carries the Rust methods' docstrings
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    site = tmp_path / "site"
    r = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(site)], cwd=ROOT,
                       env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    # the guides, the ten chapters and the API pages are all there
    for page in ["index.html", "viewer/index.html", "glossary/index.html", "api/robot/index.html",
                 *[f"course/{p.stem}/index.html" for p in sorted((ROOT / "docs" / "course").glob("*.ipynb"))]]:
        assert (site / page).exists(), page
    assert len(list((site / "course").glob("*/index.html"))) == 10
    api = (site / "api" / "robot" / "index.html").read_text()
    # the Rust methods are documented with the class, from their docstrings
    for name in ("fk", "jacobian", "inverse_dynamics", "ik_analytic", "plot", "show"):
        assert f'id="robodyn.Robot.{name}"' in api, name
    assert (site / "img" / "viewer_puma.png").exists()


def test_japanese_readme_mirrors_the_english_one():
    import re

    def blocks(name):
        text = (ROOT / name).read_text()
        return {m: re.search(rf"<!-- {m} -->\s*```bash\n(.+?)\n```", text).group(1)
                for m in ("demo command", "test command")}

    assert blocks("README.ja.md") == blocks("README.md")
    ja = (ROOT / "README.ja.md").read_text()
    assert "クイックスタート" in ja and "README.md" in ja
