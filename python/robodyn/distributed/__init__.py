"""Beyond one machine: robodyn's batch kernels on Dask (``pip install "robodyn[dask]"``).

Each function takes a robot and ``dask.array`` inputs with one row per state (``(N, n)``, chunked
by rows) and returns a lazy dask array computed block by block by the Rust batch kernels on the
workers, equal to the in-memory call to the last bit. The robot travels to the workers pickled
(its core model as bytes plus its Python attributes, a few kB).

=========================================  ==========================================
``fk(robot, Q)``                           tool poses ``(N, 4, 4)``
``jacobian(robot, Q, frame="base")``       ``(N, 6, n)``
``inverse_dynamics(robot, Q, Qd, Qdd)``    ``(N, n)``
``mass_matrix(robot, Q)``                  ``(N, n, n)``
``forward_dynamics(robot, Q, Qd, Tau)``    ``(N, n)``
``ik(robot, T)``                           ``(q (N, n), success (N,))``
``compute(*arrays, progress=True)``        dask.compute with a progress bar
``regressor(robot, Q, Qd, Qdd)``           identification regressors ``(N, n, p)``
``identification.least_squares(robot, log)``  LS over Parquet/CSV partitions (tall-skinny QR)
``monte_carlo(robot, controller, ...)``    closed-loop runs → dask DataFrame of metrics
``summary_plot(df)``                       the spread of a Monte-Carlo study
=========================================  ==========================================

Ctrl-C stops the blocks running on the worker threads as well as the wait on the main thread
(see :func:`watch_interrupts`); with a distributed Client, :func:`compute` cancels its futures.

It runs the same on a laptop (threads or a ``distributed.LocalCluster``), on a SLURM cluster
(dask-jobqueue) or on Kubernetes: see docs/distributed.md.

>>> import numpy as np, dask.array as da, robodyn as rd
>>> from robodyn import distributed as rdd
>>> robot = rd.models.puma560()
>>> Q = da.from_array(robot.random_q(1000, rng=0), chunks=(256, 6))
>>> P = rdd.fk(robot, Q)                     # lazy, (1000, 4, 4)
>>> np.array_equal(P.compute(), robot.fk(Q.compute()))
True
"""
from __future__ import annotations

import functools

import numpy as np

__all__ = ["fk", "jacobian", "inverse_dynamics", "mass_matrix", "forward_dynamics", "ik",
           "compute", "require_dask", "watch_interrupts", "LANES", "monte_carlo", "summary_plot", "regressor", "identification"]

from ..errors import ShapeError
from ._dask import LANES, require_dask, watch_interrupts


def _rows(robot, x, what: str, width: int | None = None):
    """``x`` as a 2-D dask array (N, width), one row per state, chunked by rows only, each chunk
    a multiple of LANES rows (the last one excepted)."""
    da = require_dask()
    width = robot.n if width is None else width
    if not isinstance(x, da.Array):
        x = da.from_array(np.asarray(x, dtype=float))
    if x.ndim != 2 or x.shape[1] != width:
        raise ShapeError(f"{what}: expected a dask array of shape (N, {width}), got {x.shape}")
    x = x.astype(float)
    rows = x.chunks[0]
    step = max(LANES, (max(rows) // LANES) * LANES) if rows and max(rows) >= LANES else LANES
    if any(r % LANES for r in rows[:-1]):
        x = x.rechunk({0: step})
    return x.rechunk({1: -1})


def _aligned(robot, arrays, names):
    """the inputs as row-chunked dask arrays sharing one row chunking"""
    xs = [_rows(robot, a, nm) for a, nm in zip(arrays, names)]
    n_rows = {x.shape[0] for x in xs}
    if len(n_rows) != 1:
        raise ShapeError(f"{', '.join(names)}: expected the same number of rows, got {[x.shape[0] for x in xs]}")
    return [x.rechunk({0: xs[0].chunks[0]}) for x in xs]


def _call(robot, method, kwargs, *blocks):
    """one block: the robot's batch method on numpy rows"""
    return np.asarray(getattr(robot, method)(*blocks, **kwargs), dtype=float)


def _map(robot, method, arrays, names, tail, **kwargs):
    """a row-wise robot method over dask arrays; ``tail`` is the shape of one row's answer"""
    da = require_dask()
    xs = _aligned(robot, arrays, names)
    chunks = (xs[0].chunks[0],) + tuple((t,) for t in tail)
    extra = len(tail) - 1
    return da.map_blocks(functools.partial(_call, robot, method, kwargs), *xs, dtype=float, chunks=chunks,
                         new_axis=list(range(2, 2 + extra)) if extra > 0 else None,
                         name=f"robodyn-{method}")


def fk(robot, Q):
    """Tool poses of every row of ``Q`` (N, n) → lazy (N, 4, 4) [m] (see :meth:`robodyn.Robot.fk`).

    >>> import numpy as np, dask.array as da, robodyn as rd
    >>> from robodyn import distributed as rdd
    >>> r = rd.models.puma560()
    >>> Q = da.from_array(r.random_q(64, rng=0), chunks=(32, 6))  # rad, 2 blocks
    >>> P = rdd.fk(r, Q)
    >>> P.shape, bool(np.array_equal(P.compute(), r.fk(Q.compute())))
    ((64, 4, 4), True)
    """
    return _map(robot, "fk", [Q], ["Q"], (4, 4))


def jacobian(robot, Q, frame: str = "base"):
    """Geometric Jacobians, rows [v; ω] → lazy (N, 6, n) (see :meth:`robodyn.Robot.jacobian`).

    >>> import numpy as np, dask.array as da, robodyn as rd
    >>> from robodyn import distributed as rdd
    >>> r = rd.models.puma560()
    >>> Q = da.from_array(r.random_q(64, rng=0), chunks=(32, 6))
    >>> J = rdd.jacobian(r, Q, frame="tool")
    >>> J.shape, J.chunks[0], bool(np.array_equal(J.compute(), r.jacobian(Q.compute(), "tool")))
    ((64, 6, 6), (32, 32), True)
    """
    return _map(robot, "jacobian", [Q], ["Q"], (6, robot.n), frame=frame)


def inverse_dynamics(robot, Q, Qd, Qdd, **options):
    """Joint torques by the RNEA for every row → lazy (N, n); ``options`` as in
    :meth:`robodyn.Robot.inverse_dynamics` (gravity, friction, armature).

    >>> import numpy as np, dask.array as da, robodyn as rd
    >>> from robodyn import distributed as rdd
    >>> r = rd.models.puma560()
    >>> Q = da.from_array(r.random_q(64, rng=0), chunks=(32, 6))
    >>> Z = da.zeros((64, 6), chunks=(32, 6))  # at rest: the gravity torques [N m]
    >>> tau = rdd.inverse_dynamics(r, Q, Z, Z)
    >>> tau.shape, bool(np.array_equal(tau.compute(), r.gravity_torques(Q.compute())))
    ((64, 6), True)
    """
    return _map(robot, "inverse_dynamics", [Q, Qd, Qdd], ["Q", "Qd", "Qdd"], (robot.n,), **options)


def mass_matrix(robot, Q, **options):
    """Joint-space inertia matrices by the CRBA → lazy (N, n, n) [kg m^2].

    >>> import numpy as np, dask.array as da, robodyn as rd
    >>> from robodyn import distributed as rdd
    >>> r = rd.models.puma560()
    >>> Q = da.from_array(r.random_q(64, rng=0), chunks=(32, 6))
    >>> M = rdd.mass_matrix(r, Q)
    >>> M.shape, bool(np.array_equal(M.compute(), r.mass_matrix(Q.compute())))
    ((64, 6, 6), True)
    """
    return _map(robot, "mass_matrix", [Q], ["Q"], (robot.n, robot.n), **options)


def forward_dynamics(robot, Q, Qd, Tau, **options):
    """Joint accelerations for torques ``Tau`` → lazy (N, n) [rad/s^2].

    >>> import numpy as np, dask.array as da, robodyn as rd
    >>> from robodyn import distributed as rdd
    >>> r = rd.models.puma560()
    >>> Q = da.from_array(r.random_q(64, rng=0), chunks=(32, 6))
    >>> Z = da.zeros((64, 6), chunks=(32, 6))
    >>> qdd = rdd.forward_dynamics(r, Q, Z, rdd.inverse_dynamics(r, Q, Z, Z))  # holding torques
    >>> qdd.shape, bool(np.allclose(qdd.compute(), 0.0, atol=1e-9))  # so no acceleration
    ((64, 6), True)
    """
    return _map(robot, "forward_dynamics", [Q, Qd, Tau], ["Q", "Qd", "Tau"], (robot.n,), **options)


def regressor(robot, Q, Qd, Qdd, **options):
    """Identification regressors Y(q, q̇, q̈) for every row → lazy (N, n, p); ``options`` as in
    :meth:`robodyn.Robot.regressor` (friction, armature, gravity); p is read from one row.

    >>> import numpy as np, dask.array as da, robodyn as rd
    >>> from robodyn import distributed as rdd
    >>> r = rd.models.puma560()
    >>> Q = da.from_array(r.random_q(64, rng=0), chunks=(32, 6))
    >>> Z = da.zeros((64, 6), chunks=(32, 6))
    >>> Y = rdd.regressor(r, Q, Z, Z, friction=False, armature=False)  # 10 columns per link
    >>> Y.shape, bool(np.array_equal(Y.compute(), r.regressor(Q.compute(), Z.compute(), Z.compute(), friction=False, armature=False)))
    ((64, 6, 60), True)
    """
    p = np.asarray(robot.regressor(np.zeros(robot.n), np.zeros(robot.n), np.zeros(robot.n), **options)).shape[1]
    return _map(robot, "regressor", [Q, Qd, Qdd], ["Q", "Qd", "Qdd"], (robot.n, p), **options)


def _ik_block(robot, kwargs, T):
    res = robot.ik(T, **kwargs)
    return np.concatenate([np.asarray(res.q, dtype=float), np.asarray(res.success, dtype=float)[:, None]], axis=1)


def ik(robot, T, **options):
    """Numerical IK of every target pose in ``T`` (N, 4, 4), block by block on the workers.

    Returns ``(q, success)``: lazy (N, n) joint values and (N,) booleans; ``options`` as in
    :meth:`robodyn.Robot.ik` (seed, mask, tol, ...). A block's answers equal the in-memory batch of
    the same rows; the restarts are seeded per call, so use the same chunking to reproduce a run.

    >>> import numpy as np, dask.array as da, robodyn as rd
    >>> from robodyn import distributed as rdd
    >>> r = rd.models.puma560()
    >>> T = rdd.fk(r, da.from_array(r.random_q(16, rng=0), chunks=(8, 6)))  # reachable targets
    >>> q, ok = rdd.compute(*rdd.ik(r, T), progress=False)
    >>> q.shape, bool(ok.all()), bool(np.allclose(r.fk(q), T.compute(), atol=1e-7))
    ((16, 6), True, True)
    """
    da = require_dask()
    if not isinstance(T, da.Array):
        T = da.from_array(np.asarray(T, dtype=float))
    if T.ndim != 3 or T.shape[1:] != (4, 4):
        raise ShapeError(f"T: expected a dask array of shape (N, 4, 4), got {T.shape}")
    T = T.astype(float).rechunk({1: -1, 2: -1})
    out = da.map_blocks(functools.partial(_ik_block, robot, options), T, dtype=float, drop_axis=[2],
                        chunks=(T.chunks[0], (robot.n + 1,)), name="robodyn-ik")
    return out[:, :robot.n], out[:, robot.n] > 0.5


def compute(*arrays, progress: bool = True, **kwargs):
    """``dask.compute(*arrays)`` with a progress bar: dask's ProgressBar on the local schedulers,
    ``distributed.progress`` when a distributed Client is active.

    >>> import numpy as np, dask.array as da, robodyn as rd
    >>> from robodyn import distributed as rdd
    >>> r = rd.models.planar2r()
    >>> Q = da.from_array(np.zeros((16, 2)), chunks=(8, 2))
    >>> P, J = rdd.compute(rdd.fk(r, Q), rdd.jacobian(r, Q), progress=False)  # one pass over Q
    >>> type(P).__name__, P.shape, J.shape
    ('ndarray', (16, 4, 4), (16, 6, 2))
    """
    import dask
    if not progress:
        return dask.compute(*arrays, **kwargs)
    try:
        from distributed import default_client, progress as dist_progress
        client = default_client()
    except (ImportError, ValueError):
        client = None
    if client is not None:
        futures = client.compute(list(arrays), **kwargs)
        try:
            dist_progress(futures, notebook=False)
            return tuple(client.gather(futures))
        except KeyboardInterrupt:
            client.cancel(futures)       # Ctrl-C: the cluster's workers stop these tasks too
            raise
    from dask.diagnostics import ProgressBar
    with ProgressBar():
        return dask.compute(*arrays, **kwargs)


from . import identification  # noqa: E402
from .montecarlo import monte_carlo, summary_plot  # noqa: E402
