"""Closed-loop control: the controllers of the course and the simulator that runs them.

Controllers (each a class with its law in the docstring): :class:`PID`, :class:`PD`,
:class:`PDGravity`, :class:`StateFeedback` (LQR / pole placement on :func:`linearize`),
:class:`ComputedTorque`, :class:`ResolvedAcceleration`, :class:`SlidingMode`,
:class:`Adaptive` (Slotine–Li), :class:`Robust` (Lyapunov redesign), :class:`ILC`
(iterative learning, :func:`learn`). :func:`simulate` / :func:`simulate_batch` run them in the
Rust loop; a Python callable ``controller(t, q, qd, ref) -> tau`` is accepted too.

>>> import numpy as np, robodyn as rd
>>> r = rd.models.puma560()
>>> res = rd.simulate(r, rd.control.ComputedTorque(r, kp=400, kd=40), r.configs["qn"], t_final=1.0, q0=r.configs["qz"])
>>> bool(np.abs(res.error[-1]).max() < 1e-3)
True
"""
from . import catalogue
from ._common import ClearanceWarning, ControlError
from .controllers import (PD, PID, Adaptive, ComputedTorque, Controller, PDGravity, ResolvedAcceleration, Robust,
                          SlidingMode, StateFeedback, slotine_li_arm, slotine_li_reference)
from .ilc import ILC, LearnResult, learn
from .linear import Linearization, closed_loop_poles, linearize, linearize_fd
from .sim import SimResult, sample_reference, scaled_parameters, simulate, simulate_batch, with_payload

__all__ = ["ControlError", "ClearanceWarning", "Controller", "PID", "PD", "PDGravity", "StateFeedback", "ComputedTorque", "ResolvedAcceleration",
           "SlidingMode", "Adaptive", "Robust", "ILC", "learn", "LearnResult", "linearize", "linearize_fd", "Linearization",
           "closed_loop_poles", "simulate", "simulate_batch", "SimResult", "with_payload", "scaled_parameters",
           "slotine_li_arm", "slotine_li_reference", "sample_reference", "CONTROLLERS", "catalogue"]

#: CLI / demo names of the controller families
CONTROLLERS = ["pid", "pd-gravity", "lqr", "computed-torque", "resolved-acceleration", "sliding-mode", "adaptive", "robust", "ilc"]
