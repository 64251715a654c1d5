"""Ctrl-C and SIGTERM in the Python commands, handled as the Rust command line
handles them (``src/cli/interrupt.rs``):

- ``install()`` makes SIGINT and SIGTERM raise ``KeyboardInterrupt`` in the main
  thread, which the command turns into its clean-up and one line. A signal the
  process inherited as ignored (``nohup``, a shell's background job) stays ignored.
- Inside ``shielded()`` (the renames that replace a result, and their undoing) a
  signal is held and acted on when the section ends, so that it never stops the
  section half-way.
- A second signal ends the process at once, by that signal (the way out of a
  clean-up that hangs), unless a shielded section is running: then as it ends.
- ``exit_status(code)``: once an interrupted command has cleaned up and said so,
  the process ends by the signal that interrupted it (a shell sees status 128 + n,
  and a shell loop around the command stops, as for any program a signal ends).

Only the command's own process installs this (``main()`` without arguments): a
caller of ``main(argv)`` keeps its own handlers and gets the exit status back.
"""

import contextlib
import os
import signal
import sys

SIGNALS = (signal.SIGINT, signal.SIGTERM)

_received = []  # the signals received, in order
_acted = 0  # how many of them have been acted on
_interrupted = False  # whether the first has been acted on
_depth = 0  # nesting of shielded() sections


def install():
    """SIGINT and SIGTERM raise ``KeyboardInterrupt`` (those not ignored)."""
    for signum in SIGNALS:
        if signal.getsignal(signum) is not signal.SIG_IGN:
            signal.signal(signum, _handler)


def _handler(signum, frame):
    _received.append(signum)
    if _depth == 0:
        _act(KeyboardInterrupt)


def _act(interrupt):
    """Acts on the signals received: the first raises ``interrupt`` (if not None), a
    later one ends the process."""
    global _acted, _interrupted
    _acted = len(_received)
    if _interrupted:
        _end_by(_received[-1])
    _interrupted = True
    if interrupt is not None:
        raise interrupt()


def _end_by(signum):
    """Ends the process by ``signum`` (its default action), output flushed."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    signal.signal(signum, signal.SIG_DFL)
    os.kill(os.getpid(), signum)
    os._exit(128 + signum)  # (not reached: the default action of both ends the process)


@contextlib.contextmanager
def shielded(interrupt=KeyboardInterrupt):
    """A section that a signal does not stop: one that arrives during it is acted on
    when it ends. A first one raises ``interrupt`` if the section completed; if the
    section raised, its exception goes on (and a later signal ends the process)."""
    global _depth
    _depth += 1
    completed = False
    try:
        yield
        completed = True
    finally:
        _depth -= 1
        if _depth == 0 and len(_received) > _acted:
            _act(interrupt if completed else None)


def exit_status(code):
    """``code``; but for an interrupted command (``code`` 130, after a signal) no
    return: the process ends by the signal that interrupted it."""
    if code == 130 and _interrupted:
        _end_by(_received[0])
    return code
