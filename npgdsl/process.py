"""The ``npgc`` process itself (issue 12, start-up): its cycle collector and its end.

A command of the command line is one process that ends when the command does. Python's
cycle collector costs such a process twice: collections while the modules, the front end
and the kernel are loaded (0.06 s for ``npgc sim fictive``, 0.11 s for ``npgc sim``; almost
everything allocated then lives to the end), and the full collections of the interpreter's
shutdown, which walk every object once more; the shutdown then tears down every module and
object (and DART's world and LLVM's engine behind them): 0.15-0.2 s in all. So, only when
this process *is* ``npgc`` (the console script, or ``python -m npgdsl.cli``; never when
``main`` is called from a test or another program):

* ``sim`` and ``check`` (PAUSED) run with the collector paused, as the front end's passes
  already do (objects are still freed by their reference counts; only cycles wait, and the
  process ends with the command);
* when any command is done, every object is frozen (``gc.freeze``): the shutdown's
  collections skip them;
* every command but the long-running ones (LONG_RUNNING: the language server, the viewer,
  sweeps, tuning) then ends the process itself (:func:`finish`; ``npgc --help`` too): stdout
  and stderr flushed, the ``atexit`` handlers run (``weakref.finalize`` among them),
  ``os._exit`` with the command's exit code. Every file a command writes is closed by then
  (atomic writes); a thread still running means the ordinary end.
"""
from __future__ import annotations

import contextlib
import gc
import os
import sys
from collections.abc import Sequence

__all__ = ["is_entry", "entry_process", "finish", "PAUSED", "LONG_RUNNING"]

PAUSED = ("sim", "check")
LONG_RUNNING = ("lsp", "view", "sweep", "tune")
_SCRIPTS = ("npgc", "npgc.exe", "npgc-script.py")


def is_entry() -> bool:
    """This process is ``npgc``: its main program is the console script or ``-m npgdsl.cli``."""
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    if spec is not None and getattr(spec, "name", None) == "npgdsl.cli":
        return True
    return os.path.basename(getattr(main, "__file__", None) or "") in _SCRIPTS


def _command(argv: Sequence[str]) -> str | None:
    return next((a for a in argv if not a.startswith("-")), None)


@contextlib.contextmanager
def entry_process(argv: Sequence[str] | None):
    """Around a command of ``npgc`` (``argv``: its arguments, None for ``sys.argv[1:]``)."""
    if not is_entry():
        yield
        return
    if _command(sys.argv[1:] if argv is None else argv) in PAUSED:
        gc.disable()
    try:
        yield
    finally:
        gc.freeze()  # the process ends now: its shutdown need not walk these objects again


def finish(code: int, argv: Sequence[str] | None) -> int:
    """The end of a command of the npgc process that is not LONG_RUNNING: standard streams
    flushed, the ``atexit`` handlers run (``weakref.finalize`` among them), then the process
    ends without the interpreter's teardown of every module and object (and the C++
    destructors of DART's world and LLVM's engine behind them). Anywhere else (and while a
    thread still runs): returns ``code``."""
    import atexit

    threading = sys.modules.get("threading")
    if not is_entry() or _command(sys.argv[1:] if argv is None else argv) in LONG_RUNNING \
            or not hasattr(atexit, "_run_exitfuncs") or (threading is not None and threading.active_count() > 1):
        return code  # the ordinary end (it joins the threads still running)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing more can be said there
            pass
    atexit._run_exitfuncs()
    os._exit(code)
