"""Actuator torques of a Delta and leg forces of a Stewart-Gough platform along a platform
trajectory: each mechanism is a tree of legs plus loop closures (robodyn.closed_chain), the
tree's motion follows from the platform's (prescribed_motion), the actuated efforts from the
closed-chain inverse dynamics.

Run:  python examples/parallel_robot_dynamics.py [out.png]  (default parallel_robot_dynamics.png)
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from robodyn import closed_chain as cc  # noqa: E402

t = np.linspace(0.0, 1.0, 101)
w = 2 * np.pi


def circle(radius, depth):
    """A horizontal circle of ``radius`` [m] in 1 s, bobbing ``depth`` [m] twice: x, x_dot, x_dd (T, 3)."""
    x = np.column_stack([radius * np.cos(w * t) - radius, radius * np.sin(w * t), depth * np.sin(2 * w * t)])
    xd = np.column_stack([-radius * w * np.sin(w * t), radius * w * np.cos(w * t), 2 * w * depth * np.cos(2 * w * t)])
    xdd = np.column_stack([-radius * w**2 * np.cos(w * t), -radius * w**2 * np.sin(w * t),
                           -4 * w**2 * depth * np.sin(2 * w * t)])
    return x, xd, xdd


# the Delta: the platform centre (joints q1..q3) on a 0.1 m circle
delta, delta_loops = cc.delta()
x, xd, xdd = circle(0.10, 0.03)
motion = cc.prescribed_motion(delta, delta_loops, [0, 1, 2], delta.home[:3] + x, xd, xdd, delta.home)
tau_delta, _ = cc.inverse_dynamics(delta, *motion, delta_loops)
static_delta, _ = cc.inverse_dynamics(delta, motion[0], 0 * motion[1], 0 * motion[2], delta_loops)

# the Stewart-Gough platform: a 4 cm circle, the platform tilting 0.1 rad about x and y
stewart, stewart_loops = cc.stewart_gough()
x, xd, xdd = circle(0.04, 0.02)
tilt = 0.1 * np.column_stack([np.sin(w * t), np.cos(w * t) - 1, 0 * t])
tilt_d = 0.1 * w * np.column_stack([np.cos(w * t), -np.sin(w * t), 0 * t])
tilt_dd = -0.1 * w**2 * np.column_stack([np.sin(w * t), np.cos(w * t), 0 * t])
motion = cc.prescribed_motion(stewart, stewart_loops, range(6), stewart.home[:6] + np.hstack([x, tilt]),
                              np.hstack([xd, tilt_d]), np.hstack([xdd, tilt_dd]), stewart.home)
force_stewart, _ = cc.inverse_dynamics(stewart, *motion, stewart_loops)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
for i, k in enumerate(range(3, 12, 3)):
    line, = ax1.plot(t, tau_delta[:, k], label=f"θ{i + 1}")
    ax1.plot(t, static_delta[:, k], "--", color=line.get_color(), lw=0.8)
ax1.set(xlabel="t [s]", ylabel="actuator torque [N m]",
        title="Delta (FlexPicker-like): platform on a 0.1 m circle in 1 s\n(dashed: gravity alone at the same poses)")
ax1.title.set_fontsize(10)
ax1.legend(fontsize=8)
for i, k in enumerate(range(8, 24, 3)):
    ax2.plot(t, force_stewart[:, k], label=f"leg {i + 1}")
ax2.set(xlabel="t [s]", ylabel="leg force [N]",
        title="Stewart-Gough (symmetric 6-6): platform on a 4 cm circle\ntilting 0.1 rad, in 1 s")
ax2.title.set_fontsize(10)
ax2.set_ylim(-15, 90)
ax2.legend(fontsize=8, ncol=3, loc="upper center")
out = sys.argv[1] if len(sys.argv) > 1 else "parallel_robot_dynamics.png"
fig.savefig(out, dpi=110)
print(f"Delta torques {np.abs(tau_delta).max():.2f} N m at most, Stewart leg forces "
      f"{force_stewart[:, 8::3].min():.1f} .. {force_stewart[:, 8::3].max():.1f} N; wrote {out}")
