"""Ctrl-C interrupts a long solve: the GIL is released and signals are
handled while the solver works."""

import os
import select
import signal
import subprocess
import sys
import time

import pytest

CHILD = r"""
import signal, sys, time, tvl
# Python's own Ctrl-C handler, also when this test runs in the background
# of a non-interactive shell (which starts its children with SIGINT ignored).
signal.signal(signal.SIGINT, signal.default_int_handler)
# About 3e9 element-frequencies: tens of seconds on two cores.
text = '''frequency 10Hz..500Hz points=1000000
track t {
  mass_spring wagon mass=22500kg k=8MN/m damp=10%
  mass_spring axle mass=1500kg k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=2100kg/m3 E=200MPa damp=15% sublayers=4
  mat mat thickness=40mm rho=10kg/m3 s=20MN/m3 damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
  sweep mat.s 10MN/m3..100MN/m3 steps=300
}
'''
m = tvl.loads(text)
print("ready", flush=True)
t = time.perf_counter()
try:
    m.solve(spectra=False)
    print("finished", time.perf_counter() - t, flush=True)
except KeyboardInterrupt:
    print("interrupted", time.perf_counter() - t, flush=True)
"""


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process is POSIX")
def test_ctrl_c_interrupts_a_long_solve():
    p = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "ready", p.stderr.read()
        time.sleep(1.0)
        p.send_signal(signal.SIGINT)
        # The answer to the signal is the next line the child prints; how
        # long the child then takes to exit (its abandoned solve is dropped
        # with the process) is not what is tested, so it is not waited for.
        ready, _, _ = select.select([p.stdout], [], [], 120)
        out = p.stdout.readline() if ready else ""
    finally:
        if p.poll() is None:
            p.kill()
        p.wait()
    # KeyboardInterrupt reached the caller while the solver still had most
    # of its work before it ("finished" otherwise, nothing if it hung).
    assert out.split()[:1] == ["interrupted"], out or "no answer to SIGINT within 120 s"
