"""Ctrl-C (SIGINT from another process) during a long run or sweep raises
KeyboardInterrupt within a second and leaves the interpreter usable; the
package installs no signal handler and leaves no thread or process behind."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import FIG13

CHILD = r"""
import os, signal, sys, time
import fpiac

def tasks():
    return len(os.listdir("/proc/self/task"))

def children():
    return sum(len(open(f"/proc/self/task/{t}/children").read().split()) for t in os.listdir("/proc/self/task"))

before = tasks()
assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
g = fpiac.load(sys.argv[1])
print("ready", flush=True)
try:
    if sys.argv[2] == "run":
        g.run(duration=1e5)  # 1e8 cycles: minutes
    else:
        fpiac.sweep(sys.argv[1], grid={"desired.a": "1:9:400"}, duration=1000.0, threads=2)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
assert tasks() == before and children() == 0, (tasks(), before, children())
r = g.run(duration=0.5)  # still usable
print("usable", r.rows, flush=True)
"""


@pytest.mark.parametrize("what", ["run", "sweep"])
def test_sigint_raises_keyboard_interrupt_within_a_second(what):
    p = subprocess.Popen([sys.executable, "-c", CHILD, str(FIG13), what], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(1.0)  # well inside the run
        assert p.poll() is None
        sent = time.monotonic()
        os.kill(p.pid, signal.SIGINT)
        line = p.stdout.readline().strip()
        latency = time.monotonic() - sent
        assert line == "interrupted", p.stderr.read()
        assert latency < 1.0, latency
        assert p.stdout.readline().strip() == "usable 500"
        assert p.wait(timeout=30) == 0, p.stderr.read()
    finally:
        if p.poll() is None:
            p.kill()
