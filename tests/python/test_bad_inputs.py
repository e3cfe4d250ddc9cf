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
try:
    print("go", flush=True)  # inside: a Ctrl-C before the sweep starts is caught too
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


# process() with the GIL released: Ctrl-C ends it within a frame, and no output is left.
PROCESS_CHILD = """
import pathlib, sys, threading, time
import omniprof
work = pathlib.Path(sys.argv[1])
omniprof.Instrument("sim:corridor?frames=60").capture(work / "d", extract=False)
(work / "out").mkdir()
def announce():  # once process() is writing its temporary file
    while not list((work / "out").glob(".c.ply.tmp-*")):
        time.sleep(0.005)
    print("go", flush=True)
threading.Thread(target=announce, daemon=True).start()
try:
    omniprof.process(work / "d", [work / "out" / "c.ply"], threads=1)
except KeyboardInterrupt:
    print("interrupted", sorted(p.name for p in (work / "out").iterdir()), flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def test_process_stops_on_ctrl_c_and_leaves_nothing(tmp_path):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in [os.environ.get("OMNIPROF_PYTHONPATH"), *sys.path] if p)
    child = subprocess.Popen([sys.executable, "-c", PROCESS_CHILD, str(tmp_path)], stdout=subprocess.PIPE,
                             text=True, env=env)
    assert child.stdout.readline().strip() == "go"
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=120)
    assert child.returncode == 3, out
    assert out.strip() == "interrupted []"


# TrajectoryRefiner.refine() on a worker thread: Ctrl-C ends it within a correspondence
# search. The child times one whole refinement, then the same one interrupted as it starts
# (the interrupting thread gets the GIL once refine() releases it); the interrupted one
# must end long before a whole one would.
REFINE_CHILD = """
import _thread, sys, threading, time
import numpy as np
import omniprof
rng = np.random.default_rng(1)
t = np.linspace(0.0, 2 * np.pi, 600, endpoint=False)
box = np.stack([np.zeros_like(t), np.clip(1.5 * np.cos(t), -1, 1), np.clip(1.5 * np.sin(t), -0.5, 1)], axis=1)
poses, points = [], []
for k in range(300):
    pose = np.eye(4)
    pose[0, 3] = 0.005 * k
    pose[1, 3] = rng.normal(0, 0.005)
    poses.append(pose)
    points.append((box + rng.normal(0, 0.0002, box.shape)).astype(np.float32))
times = [k * 25_000_000 for k in range(300)]
refiner = omniprof.TrajectoryRefiner(np.eye(4))
start = time.monotonic()
refiner.refine(poses, points, times)
whole = time.monotonic() - start
entered = threading.Event()
def interrupt():
    entered.wait()
    _thread.interrupt_main()  # as if Ctrl-C were pressed now
threading.Thread(target=interrupt, daemon=True).start()
start = time.monotonic()
try:
    entered.set()
    refiner.refine(poses, points, times)
except KeyboardInterrupt:
    print("interrupted", time.monotonic() - start, whole, flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def test_refine_stops_on_ctrl_c():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in [os.environ.get("OMNIPROF_PYTHONPATH"), *sys.path] if p)
    child = subprocess.run([sys.executable, "-c", REFINE_CHILD], capture_output=True, text=True, env=env,
                           timeout=300)
    assert child.returncode == 3, child.stdout + child.stderr
    word, interrupted, whole = child.stdout.split()
    assert word == "interrupted"
    assert float(interrupted) < 0.25 * float(whole), child.stdout
