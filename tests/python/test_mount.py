# SPDX-License-Identifier: BSD-3-Clause
"""Mount calibration from Python (docs/reconstruction.md): calibrate_mount on a simulated
straight drive (which determines nothing: a typed error, no file) and MountCalibrator on
arrays; the numbers are held by the C++ tests on the L corridor."""
import os
import subprocess

import numpy as np
import pytest

import omniprof


BINARY = os.environ.get("OMNIPROF_BIN")


@pytest.fixture(scope="module")
def straight(tmp_path_factory):
    """A 40-frame straight corridor drive, rendered by `omniprof simulate`."""
    if not BINARY:
        pytest.skip("OMNIPROF_BIN not set (run through CTest)")
    drive = tmp_path_factory.mktemp("mount") / "drive"
    subprocess.run([BINARY, "simulate", "corridor", "--frames", "40", "--format", "pgm", "--output", str(drive)],
                   check=True, capture_output=True)
    return drive


def test_straight_drive_is_refused_by_type_and_writes_nothing(straight):
    with pytest.raises(omniprof.CalibrationError, match="determines none"):
        omniprof.calibrate_mount(straight, output=straight.parent / "mount.json")
    assert not (straight.parent / "mount.json").exists()


def test_bad_input_is_named(straight):
    with pytest.raises(omniprof.ConfigError) as e:
        omniprof.calibrate_mount(straight, options=omniprof.MountCalibrationOptions(min_gap=0))
    assert e.value.key == "min_gap"
    with pytest.raises(omniprof.ConfigError) as e:
        omniprof.calibrate_mount(straight, frames=(5, 1000))
    assert e.value.key == "frames"
    with pytest.raises(TypeError, match="mingap"):
        omniprof.MountCalibrationOptions(mingap=3)


def test_calibrator_on_arrays():
    pose = np.eye(4)
    xs = np.linspace(-0.5, 0.5, 200, dtype=np.float32)
    floor = np.stack([xs, np.zeros_like(xs), np.full_like(xs, -0.5)], axis=1)
    calibrator = omniprof.MountCalibrator()
    with pytest.raises(omniprof.CalibrationError):
        calibrator.calibrate([pose, pose], [floor, floor], [0, 1000], np.eye(4))
    with pytest.raises(omniprof.ConfigError, match=r"points\[0\]"):
        calibrator.calibrate([pose], [np.zeros((4, 2))], [0], np.eye(4))
