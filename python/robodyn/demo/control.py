"""Demo section: the nine controllers of the course on the Puma 560, along one
reference, with a payload the controllers do not know; computed torque tracking the
time-optimal motion between the same two configurations (torques at their limits); the
Slotine–Li two-link adaptive example; a comparison table and plots."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

PAYLOAD = 2.5  # kg at the tool, unknown to every controller


def _runs(rd, robot, plant, ref, goal, t_final, say):
    from robodyn.control import catalogue

    # a bound on the acceleration error the payload causes, for sliding mode and robust control
    rho = 30.0
    out = {}
    for name in catalogue.NAMES:
        ctrl = catalogue.make(name, robot, goal, wn=10.0, uncertainty=rho)
        t0 = time.perf_counter()
        if name == "ilc":
            learned = rd.control.learn(robot, ctrl, ref, trials=10, t_final=t_final, plant=plant, q0=ref.evaluate(0.0)[0])
            res = learned.last
            say(f"   ILC error norms over 10 trials: {learned.error_norms[0]:.2e} -> {learned.error_norms[-1]:.2e} rad "
                f"(monotone: {bool(np.all(np.diff(learned.error_norms) < 0))})")
        else:
            res = rd.simulate(robot, ctrl, ref, t_final, plant=plant, q0=ref.evaluate(0.0)[0])
        out[name] = (res, time.perf_counter() - t0)
    return out


_STYLES = ["-", "--", ":", "-."]


def _compare_plot(runs: dict, t_ref: float, path: Path) -> None:
    """Small multiples of the tracking-error norm, one panel per controller (the others in grey
    behind it), and the shoulder torque of all of them with distinct line styles."""
    import matplotlib.pyplot as plt

    items = list(runs.items())
    ncol = 3
    nrow = -(-len(items) // ncol)
    fig = plt.figure(figsize=(12, 2.3 * nrow + 3.6), layout="constrained")
    gs = fig.add_gridspec(nrow + 1, ncol, height_ratios=[1] * nrow + [1.5])
    first = None
    for i, (name, (res, _)) in enumerate(items):
        ax = fig.add_subplot(gs[i // ncol, i % ncol], sharex=first, sharey=first)
        first = first or ax
        for other, (r2, _) in items:
            if other != name:
                ax.semilogy(r2.t, np.linalg.norm(r2.error, axis=1) + 1e-12, color="0.82", lw=0.8)
        ax.semilogy(res.t, np.linalg.norm(res.error, axis=1) + 1e-12, color=f"C{i}", lw=1.6)
        ax.axvline(t_ref, color="k", lw=0.7, ls=":")
        ax.set_title(res.label, fontsize=9, color=f"C{i}")
        ax.set_ylim(1e-7, 1)
        ax.grid(alpha=0.3)
        if i % ncol == 0:
            ax.set_ylabel("|q_ref - q| [rad]", fontsize=8)
        ax.tick_params(labelsize=7)
    first.text(t_ref, 2e-7, " reference\n ends", fontsize=7, va="bottom")
    ax = fig.add_subplot(gs[nrow, :])
    for i, (name, (res, _)) in enumerate(items):
        ax.plot(res.t, res.tau[:, 1], color=f"C{i}", ls=_STYLES[i % len(_STYLES)], lw=1.3, label=res.label)
    ax.axvline(t_ref, color="k", lw=0.7, ls=":", label=f"the quintic reference ends ({t_ref:g} s)")
    ax.set_ylabel("tau2 (shoulder) [N m]")
    ax.set_xlabel("t [s]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
    fig.suptitle(f"Puma 560, {len(items)} controllers along one quintic, +{PAYLOAD} kg payload unknown to them "
                 "(grey: the other controllers)")
    fig.savefig(path, dpi=100)
    plt.close(fig)


#: the Puma 560's torque limits for the time-optimal run [N m]: half its motors' peak torques
TAU_LIMITS = 0.5 * np.array([97.6, 186.4, 89.4, 24.2, 20.1, 21.3])


def _time_optimal_run(rd, robot, start, goal, quintic_time, say, path: Path) -> None:
    """Computed torque along the time-optimal motion from start to goal (TOPP-RA under joint
    speed 2 rad/s and TAU_LIMITS): the commanded torques against their limits over time."""
    import matplotlib.pyplot as plt

    from robodyn.control import catalogue

    # the simulated arm has no friction, so neither has the parameterisation
    tr = rd.trajectory.time_optimal([start, goal], robot, vlim=2.0, tau_limits=TAU_LIMITS, gridpoints=200, friction=False)
    t_final = round(tr.duration + 0.25, 3)
    res = rd.simulate(robot, catalogue.make("computed-torque", robot, goal, wn=10.0), tr, t_final, q0=start)
    ff = tr.resample(res.t[res.t <= tr.duration])
    ratio = np.abs(ff.tau) / TAU_LIMITS
    say(f"Time-optimal (TOPP-RA, |qd| <= 2 rad/s, |tau| <= {np.round(TAU_LIMITS, 1).tolist()} N m): {tr.duration:.3f} s "
        f"for the move the quintic takes {quintic_time:g} s; computed torque tracks it with max |e| "
        f"{np.abs(res.error).max():.1e} rad, peak |tau| / limit per joint {np.round(ratio.max(axis=0), 3).tolist()}")
    fig, axes = plt.subplots(2, 3, figsize=(12, 5.8), sharex=True, layout="constrained")
    for j, ax in enumerate(axes.ravel()):
        ax.axhspan(-TAU_LIMITS[j], TAU_LIMITS[j], color="C2", alpha=0.08)
        for side in (-1, 1):
            ax.axhline(side * TAU_LIMITS[j], color="C3", ls="--", lw=1.0, label="limit" if side > 0 else None)
        ax.plot(res.t, res.tau[:, j], color="C0", lw=1.6, label="computed torque (commanded)")
        ax.plot(ff.t, ff.tau[:, j], color="k", ls=":", lw=1.2, label="time-optimal feedforward")
        ax.axvline(tr.duration, color="0.5", lw=0.7)
        ax.set_title(f"q{j + 1}: peak {ratio[:, j].max():.0%} of its limit", fontsize=9)
        ax.set_ylim(-1.25 * TAU_LIMITS[j], 1.25 * TAU_LIMITS[j])
        ax.grid(alpha=0.3)
        if j % 3 == 0:
            ax.set_ylabel("tau [N m]")
        if j >= 3:
            ax.set_xlabel("t [s]")
    axes[1, 0].legend(fontsize=7, loc="lower left")
    binding = ", ".join(f"q{j + 1}" for j in np.flatnonzero(ratio.max(axis=0) > 0.999)) or "none"
    fig.suptitle(f"Puma 560, computed torque along the time-optimal motion ({tr.duration:.3f} s; the quintic takes "
                 f"{quintic_time:g} s): torques at their limits where they bind ({binding})")
    fig.savefig(path, dpi=100)
    plt.close(fig)


def section(outdir: Path, say) -> list[Path]:
    import matplotlib.pyplot as plt

    import robodyn as rd

    robot = rd.models.puma560()
    start = robot.configs["qn"]
    goal = start + np.array([0.6, -0.4, 0.5, 0.4, 0.5, 0.6])
    T, t_final = 1.5, 2.5
    ref = rd.trajectory.quintic(start, goal, duration=T)
    plant = rd.control.with_payload(robot, PAYLOAD, com=(0.0, 0.0, 0.05))
    say(f"Puma 560, quintic qn -> qn + [0.6, -0.4, 0.5, 0.4, 0.5, 0.6] rad in {T} s, {t_final} s simulated at 1 kHz (RK4), "
        f"+{PAYLOAD} kg payload unknown to the controllers")
    runs = _runs(rd, robot, plant, ref, goal, t_final, say)
    say(f"   {'controller':28s} {'RMS |e| [rad]':>14s} {'max |e| [rad]':>14s} {'final |e|':>10s} {'peak |tau| [N m]':>17s} {'run':>8s}")
    rows = []
    for name, (res, dt_run) in runs.items():
        en = np.linalg.norm(res.error, axis=1)
        rms, mx, fin, peak = float(np.sqrt(np.mean(en**2))), float(en.max()), float(en[-1]), float(res.peak_torque.max())
        rows.append((res.label, rms, mx, fin, peak))
        say(f"   {res.label:28s} {rms:14.3e} {mx:14.3e} {fin:10.2e} {peak:17.1f} {dt_run * 1e3:6.0f} ms")
    files = []
    p = outdir / "control_compare.png"
    _compare_plot(runs, T, p)
    files.append(p)
    # the bar chart of the table
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    labels = [r[0] for r in rows]
    y = np.arange(len(rows))
    ax[0].barh(y, [r[1] for r in rows], color="C0")
    ax[0].set_xscale("log")
    ax[0].set_yticks(y, labels, fontsize=8)
    ax[0].set_xlabel("RMS tracking error [rad]")
    ax[1].barh(y, [r[4] for r in rows], color="C1")
    ax[1].set_yticks(y, [""] * len(rows))
    ax[1].set_xlabel("peak |tau| [N m]")
    for a in ax:
        a.grid(alpha=0.3, axis="x")
        a.invert_yaxis()
    fig.tight_layout()
    p = outdir / "control_table.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    files.append(p)
    # the computed-torque run in full
    p = outdir / "control_computed_torque.png"
    runs["computed-torque"][0].plot(p)
    plt.close("all")
    files.append(p)
    # computed torque along the time-optimal motion: the torques at their limits
    p = outdir / "control_time_optimal.png"
    _time_optimal_run(rd, robot, start, goal, T, say, p)
    files.append(p)
    # Slotine & Li Example 9.2
    arm = rd.control.slotine_li_arm()
    ad = rd.control.Adaptive(arm, lam=20, kd=100, gamma=[0.03, 0.05, 0.1, 0.3], regressor="two-link")
    res = rd.simulate(arm, ad, rd.control.slotine_li_reference(), t_final=6.0)
    frozen = rd.simulate(arm, rd.control.Adaptive(arm, lam=20, kd=100, gamma=0.0, regressor="two-link"),
                         rd.control.slotine_li_reference(), t_final=6.0)
    late = np.abs(res.error[5000:]).max(axis=0)
    say(f"Slotine & Li Example 9.2 (two-link, a = [3.34, 0.97, 1.04, 0.6], a_hat(0) = 0): max |e| over 5-6 s "
        f"{np.round(late, 4).tolist()} rad (without adaptation {np.round(np.abs(frozen.error[5000:]).max(axis=0), 4).tolist()}); "
        f"a_hat(6 s) = {np.round(res.states[-1], 3).tolist()} (bounded, not the true a)")
    fig, ax = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for j in range(2):
        ax[0].plot(res.t, np.degrees(res.error[:, j]), label=f"q{j + 1}")
    ax[0].set_ylabel("error [deg]")
    ax[0].legend()
    for k, a_true in enumerate([3.34, 0.97, 1.04, 0.6]):
        ax[1].plot(res.t, res.states[:, k], color=f"C{k}", label=f"a_hat{k + 1}")
        ax[1].axhline(a_true, color=f"C{k}", ls=":", lw=0.8)
    ax[1].set_ylabel("estimates (dotted: true a)")
    ax[1].set_xlabel("t [s]")
    ax[1].legend(ncol=4, fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("Slotine-Li adaptive control, Slotine & Li (1991) Example 9.2")
    fig.tight_layout()
    p = outdir / "control_adaptive.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    files.append(p)
    return files
