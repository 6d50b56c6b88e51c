"""The Dask import with its install hint, the Ctrl-C hook for the workers' blocks, and the row
chunking of the batch kernels."""
from __future__ import annotations

import signal
import threading

from .. import _core

#: rows per SIMD register in the batch kernels: row chunks are rounded to a multiple of it so that
#: every row is computed by the same kernel as in the in-memory call (bit-identical answers)
LANES = 8

_INSTALL = 'robodyn.distributed needs Dask: pip install "robodyn[dask]" (dask[distributed])'


def require_dask():
    """The ``dask.array`` module, or an ImportError that says how to install it; also hooks
    Ctrl-C so that it stops the blocks running on Dask's worker threads (:func:`watch_interrupts`).

    >>> from robodyn.distributed import require_dask
    >>> require_dask().__name__
    'dask.array'
    """
    try:
        import dask.array as da
    except ImportError as e:                      # pragma: no cover - exercised by monkeypatching
        raise ImportError(_INSTALL) from e
    watch_interrupts()
    return da


def _on_sigint(signum, frame):
    """Python's own SIGINT handler, which first stops every robodyn call running on any thread"""
    _core._cancel_running()
    signal.default_int_handler(signum, frame)


def watch_interrupts() -> bool:
    """Make Ctrl-C stop robodyn's work on every thread, not only the main one.

    Python delivers SIGINT to the main thread only: while it waits in ``dask.compute``, the blocks
    on Dask's worker threads would run to their end. Where SIGINT still has Python's default
    handler (and only from the main thread), this installs one that behaves the same (it raises
    KeyboardInterrupt) after stopping every robodyn batch call in flight, which then raise
    KeyboardInterrupt on their threads within about 20 ms plus one chunk. A handler of your own is
    left alone. True when the hook is in place.

    >>> import signal
    >>> from robodyn.distributed import watch_interrupts
    >>> watch_interrupts(), signal.getsignal(signal.SIGINT).__name__
    (True, '_on_sigint')
    """
    if threading.current_thread() is not threading.main_thread():
        return signal.getsignal(signal.SIGINT) is _on_sigint
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, _on_sigint)
    return signal.getsignal(signal.SIGINT) is _on_sigint
