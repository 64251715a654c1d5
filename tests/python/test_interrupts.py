"""``pycli.interrupts``, the Ctrl-C and SIGTERM handling of the Python commands, each
case in a child process started with the default actions of SIGINT and SIGTERM: an
interrupt ends the process by its signal after the clean-up, a shielded section is
never stopped half-way, a second signal ends the process at once, an ignored signal
stays ignored."""

import signal
import subprocess
import sys
import textwrap

from conftest import ROOT

PRELUDE = """
import os, signal, sys
from pycli import interrupts
interrupts.install()
def say(text):
    print(text, flush=True)
def send(signum):
    os.kill(os.getpid(), signum)
"""


def child(body, ignore=()):
    """Runs ``body`` after ``PRELUDE`` in a new Python process; its status and output."""
    def dispositions():
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, signal.SIG_IGN if s in ignore else signal.SIG_DFL)

    done = subprocess.run([sys.executable, "-c", PRELUDE + textwrap.dedent(body)], cwd=ROOT,
                          capture_output=True, text=True, timeout=60, preexec_fn=dispositions)
    return done.returncode, done.stdout.split()


def test_an_interrupted_command_ends_by_its_signal_after_the_clean_up():
    for signum in (signal.SIGINT, signal.SIGTERM):
        code, said = child(f"""
            try:
                send({int(signum)})
                say("not-interrupted")
            except KeyboardInterrupt:
                say("cleaned-up")
            sys.exit(interrupts.exit_status(130))
            """)
        assert (code, said) == (-signum, ["cleaned-up"])


def test_a_command_that_was_not_interrupted_keeps_its_status():
    assert child("sys.exit(interrupts.exit_status(130))") == (130, [])
    assert child("sys.exit(interrupts.exit_status(0))") == (0, [])


def test_a_signal_in_a_shielded_section_waits_for_its_end():
    code, said = child("""
        class AfterCommit(KeyboardInterrupt):
            pass
        try:
            with interrupts.shielded(AfterCommit):
                send(signal.SIGTERM)
                say("section-completed")
        except AfterCommit:
            say("interrupted-after-it")
        sys.exit(interrupts.exit_status(130))
        """)
    assert (code, said) == (-signal.SIGTERM, ["section-completed", "interrupted-after-it"])


def test_a_failed_shielded_section_keeps_its_error():
    # The failure's message is what the command reports; the signal does not hide it.
    code, said = child("""
        try:
            with interrupts.shielded():
                send(signal.SIGINT)
                raise OSError("the undo failed")
        except OSError as e:
            say("error-reported")
            sys.exit(interrupts.exit_status(1))
        """)
    assert (code, said) == (1, ["error-reported"])


def test_a_second_signal_ends_the_clean_up_at_once():
    code, said = child("""
        try:
            send(signal.SIGINT)
        except KeyboardInterrupt:
            say("cleaning-up")
            send(signal.SIGTERM)
            say("not-reached")
        """)
    assert (code, said) == (-signal.SIGTERM, ["cleaning-up"])


def test_a_second_signal_lets_a_shielded_undo_end_first():
    code, said = child("""
        try:
            send(signal.SIGINT)
        except KeyboardInterrupt:
            with interrupts.shielded():
                send(signal.SIGTERM)
                say("undo-completed")
            say("not-reached")
        """)
    assert (code, said) == (-signal.SIGTERM, ["undo-completed"])


def test_an_ignored_signal_stays_ignored():
    code, said = child("""
        send(signal.SIGTERM)
        say("still-running")
        """, ignore=(signal.SIGTERM,))
    assert (code, said) == (0, ["still-running"])
