"""Ctrl-C stops long Rust calls (issue 19): a SIGINT sent 0.1 s into a batch, a simulation or a
batch of simulations raises KeyboardInterrupt within about 0.2 s (the workers check between rows
and chunks; the calling thread checks for signals every 20 ms). The bound here, 1 s, allows for
a loaded 2-core machine (0.52 s was seen at load 16): it is a correctness bound (before: 9 s and
more), not a benchmark.

Each call runs in a child process (the signal goes to that process's main thread, as Ctrl-C
does); the child reports, per call, the seconds from the signal to the KeyboardInterrupt.
"""
import json
import subprocess
import sys
import textwrap

import pytest

CHILD = textwrap.dedent(r"""
    import json, os, signal, sys, threading, time
    import numpy as np
    import robodyn as rd
    from robodyn.control import ComputedTorque

    panda = rd.models.get("panda")
    planar = rd.models.planar2r()
    T = panda.fk(panda.qr)
    far = T.copy(); far[:3, 3] = [3.0, 0.0, 0.0]          # out of reach: every restart runs
    q = np.random.default_rng(0).uniform(-1, 1, (300_000, 7))
    out = np.zeros((300_000, 7, 7))
    chain = rd.Robot.from_dh([rd.DHLink(a=0.1, alpha=0.3, mass=1.0) for _ in range(30)])   # 50 us a regressor row
    qc = np.random.default_rng(1).uniform(-1, 1, (80_000, 30))

    CASES = {
        "ik_batch": lambda: panda.ik(np.repeat(T[None], 200_000, 0), max_restarts=200),
        "ik_batch_unreachable": lambda: panda.ik(np.repeat(far[None], 20_000, 0), max_restarts=200),
        "coriolis_matrix_out": lambda: panda.coriolis_matrix(q, q, out=out),
        "forward_dynamics_derivatives": lambda: panda.forward_dynamics_derivatives(q[:150_000], q[:150_000], q[:150_000]),
        "regressor": lambda: chain.regressor(qc, qc, qc, columns=[0, 5]),
        "simulate": lambda: rd.simulate(planar, ComputedTorque(kp=100, kd=20), [0.3, 0.0], t_final=100.0, substeps=100),
        "simulate_batch": lambda: rd.simulate_batch(planar, ComputedTorque(kp=100, kd=20), [0.3, 0.0], t_final=20.0, substeps=200,
                                             q0=np.zeros((8, 2))),
    }
    name = sys.argv[1]
    sent = []
    def interrupt():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)
    timer = threading.Timer(0.1, interrupt)   # early: on a quiet machine the shortest case takes 0.3 s
    timer.start()
    t0 = time.perf_counter()
    try:
        CASES[name]()
        timer.cancel()
        print(json.dumps({"finished": time.perf_counter() - t0}))
    except KeyboardInterrupt:
        late = time.perf_counter() - sent[0]
        extra = {"out_all_nan": bool(np.isnan(out).all())} if name.endswith("_out") else {}
        print(json.dumps({"late": late, **extra}))
""")

NAMES = ["ik_batch", "ik_batch_unreachable", "coriolis_matrix_out", "forward_dynamics_derivatives", "regressor",
         "simulate", "simulate_batch"]


@pytest.mark.parametrize("name", NAMES)
def test_ctrl_c_stops_the_call(name):
    p = subprocess.run([sys.executable, "-c", CHILD, name], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    r = json.loads(p.stdout.strip().splitlines()[-1])
    assert "finished" not in r, f"{name} finished in {r.get('finished'):.2f} s, before the interrupt: make it longer"
    assert r["late"] < 1.0, f"{name}: KeyboardInterrupt {r['late']:.2f} s after SIGINT"
    if "out_all_nan" in r:
        assert r["out_all_nan"], "out= must be all NaN after an interrupt (never half-written)"


DASK_CHILD = textwrap.dedent(r"""
    import json, os, signal, threading, time
    import numpy as np, dask, dask.array as da
    import robodyn as rd
    from robodyn import distributed as rdd

    panda = rd.models.get("panda")
    far = panda.fk(panda.qr); far[:3, 3] = [3.0, 0.0, 0.0]     # out of reach: ~10 s a block
    q, ok = rdd.ik(panda, da.from_array(np.repeat(far[None], 4000, 0), chunks=(1000, 4, 4)), max_restarts=200)
    sent = []
    def interrupt():
        c0 = time.process_time()
        while time.process_time() - c0 < 0.2:                   # the workers' blocks are running
            time.sleep(0.01)
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)
    threading.Thread(target=interrupt, daemon=True).start()
    try:
        dask.compute(q, scheduler="threads", num_workers=2)
        print(json.dumps({"finished": True}))
    except KeyboardInterrupt:
        late = time.perf_counter() - sent[0]
        time.sleep(0.3)                                          # the workers' next check
        c0 = time.process_time(); time.sleep(1.0)
        print(json.dumps({"late": late, "cpu_after": time.process_time() - c0}))
""")


def test_ctrl_c_stops_the_dask_workers_blocks():
    """Python delivers SIGINT to the main thread, waiting in dask.compute; the blocks on Dask's
    worker threads must stop too (before the hook they ran on: 0.13-1 s of CPU per 0.5 s)."""
    p = subprocess.run([sys.executable, "-c", DASK_CHILD], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    r = json.loads(p.stdout.strip().splitlines()[-1])
    assert "finished" not in r
    assert r["late"] < 1.0, f"KeyboardInterrupt {r['late']:.2f} s after SIGINT"
    assert r["cpu_after"] < 0.05, f"the workers still ran {r['cpu_after']:.2f} s of CPU in the second after Ctrl-C"
