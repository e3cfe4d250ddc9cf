# SPDX-License-Identifier: BSD-3-Clause
"""Bad input through the Python API (issue 15): bounded before allocation, interruptible."""
import os
import signal
import subprocess
import sys

import pytest

import omniprof


@pytest.mark.parametrize(
    "steps, error",
    [
        ({"curvature_steps": 10**9}, "curvature_steps: 1000000000 steps is more than"),
        ({"curvature_steps": 10**9, "baseline_steps": 10**9}, "steps is more than"),
        ({"curvature_steps": 10_000, "baseline_steps": 10_000}, "grid is more than the 16000000 nodes"),
    ],
)
def test_design_sweep_grids_are_bounded(steps, error):
    with pytest.raises(omniprof.ConfigError, match=error):
        omniprof.design_sweep(**steps)


# The largest sweep allowed takes many seconds; Ctrl-C must end it, not wait for it.
CHILD = """
import sys
import omniprof
print("go", flush=True)
try:
    omniprof.design_sweep(curvature_steps=4000, baseline_steps=4000)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def test_design_sweep_stops_on_ctrl_c():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in [os.environ.get("OMNIPROF_PYTHONPATH"), *sys.path] if p)
    child = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE, text=True, env=env)
    assert child.stdout.readline().strip() == "go"
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=120)
    assert child.returncode == 3, out
    assert "finished" not in out
