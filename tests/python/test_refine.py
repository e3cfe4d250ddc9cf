# SPDX-License-Identifier: BSD-3-Clause
"""Trajectory refinement from Python (docs/reconstruction.md): process(refine=True) on a
simulated corridor drive with jittered odometry, and TrajectoryRefiner on arrays."""
import json
import os
import subprocess

import numpy as np
import pytest

import omniprof

JITTER = {"odometry_error": {"jitter_position": 0.005, "jitter_rotation_deg": 0.3, "scale": 0.01}}


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    binary = os.environ.get("OMNIPROF_BIN")
    if not binary:
        pytest.skip("OMNIPROF_BIN not set (run through CTest)")
    d = tmp_path_factory.mktemp("refine")
    config = d / "jitter.json"
    config.write_text(json.dumps(JITTER))
    subprocess.run([binary, "simulate", "corridor", "--output",
                    str(d / "drive"), "--frames", "50", "--format", "pgm", "--config", str(config)],
                   check=True, capture_output=True)
    return d


def test_process_refine_reports_and_writes_the_trajectory(drive):
    plain = omniprof.process(drive / "drive", [drive / "plain.ply"])
    assert "refinement" not in plain
    options = omniprof.RefinerOptions(window_frames=25)
    out = omniprof.process(drive / "drive", [drive / "refined.ply"], refine=True,
                           trajectory=drive / "trajectory.csv", refiner=options)
    r = out["refinement"]
    assert r["window_count"] == 2 and len(r["windows"]) == 2
    assert r["rms_after"] < r["rms_before"]
    assert out["points"] == plain["points"]
    poses = omniprof.read_odometry(drive / "trajectory.csv")
    assert len(poses) == 50


def test_straight_walls_are_reported(drive):
    # 50 frames are 25 cm: no straight stretch of 2 m, so no bias is removed, and it says so.
    options = omniprof.RefinerOptions(window_frames=25, straight_walls=True)
    out = omniprof.process(drive / "drive", [drive / "walls.ply"], refine=True, refiner=options)
    bias = out["refinement"]["heading_bias"]
    assert bias["walls"] == 0 and not bias["applied"] and bias["deg_per_m"] == 0


def test_process_refine_options_need_refine(drive):
    with pytest.raises(omniprof.ConfigError, match="needs refine=True"):
        omniprof.process(drive / "drive", [drive / "x.ply"], trajectory=drive / "t.csv")
    assert not (drive / "x.ply").exists()


def test_refiner_keeps_clean_odometry_and_names_bad_input():
    # Two profiles of the same floor seen from one pose: nothing to correct.
    pose = np.eye(4)
    xs = np.linspace(-0.5, 0.5, 200, dtype=np.float32)
    floor = np.stack([xs, np.zeros_like(xs), np.full_like(xs, -0.5)], axis=1)
    refiner = omniprof.TrajectoryRefiner(np.eye(4))
    refined, report = refiner.refine([pose, pose], [floor, floor], [0, 1000])
    assert len(refined) == 2 and np.allclose(refined[0], pose) and np.allclose(refined[1], pose)
    assert report["window_count"] >= 1
    with pytest.raises(omniprof.ConfigError, match="points"):
        refiner.refine([pose, pose], [floor], [0, 1000])
    with pytest.raises(omniprof.ConfigError, match=r"points\[0\]"):
        refiner.refine([pose], [np.zeros((4, 2))], [0])
    with pytest.raises(omniprof.ConfigError) as e:
        omniprof.TrajectoryRefiner(np.eye(4), omniprof.RefinerOptions(window_frames=1))
    assert e.value.key == "window_frames"
    with pytest.raises(TypeError, match="windowframes"):
        omniprof.RefinerOptions(windowframes=3)
