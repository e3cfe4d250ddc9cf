# SPDX-License-Identifier: BSD-3-Clause
"""Every example in python_bindings/examples runs on small data."""
import os
import subprocess
import sys

import numpy as np
import pytest

import omniprof

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "python_bindings", "examples")


def run(script, *args):
    env = dict(os.environ, MPLBACKEND="Agg")
    env["PYTHONPATH"] = os.pathsep.join(p for p in [os.environ.get("OMNIPROF_PYTHONPATH"), env.get("PYTHONPATH")] if p)
    out = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *map(str, args)], env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout


@pytest.fixture(scope="module")
def corridor_dataset(tmp_path_factory):
    """A 4-frame simulated corridor written through the Python API, with its truth."""
    d = tmp_path_factory.mktemp("corridor")
    vs = omniprof.VirtualSensor("corridor", frames=4, seed=5)
    with omniprof.DatasetWriter(d, vs.sensor) as w:
        for k in range(len(vs)):
            w.write_frame(vs.render(k), index=k, timestamp_ns=vs.timestamp_ns(k))
        w.write_odometry(vs.odometry())
    (d / "truth.json").write_text(__import__("json").dumps(vs.truth()))
    return d


def test_design_sweep_plot(tmp_path):
    out = run("design_sweep_plot.py", tmp_path)
    assert "48.2" in out
    assert (tmp_path / "design_sweep.png").stat().st_size > 10_000
    assert (tmp_path / "angle_error.png").exists()


def test_plot_profile(tmp_path, corridor_dataset):
    out = run("plot_profile.py", corridor_dataset, tmp_path / "p.png", "--frame", 1)
    assert "4 frames" in out
    assert (tmp_path / "p.png").stat().st_size > 10_000


def test_live_sim_capture(tmp_path):
    out = run("live_sim_capture.py", "--frames", 4, "--rate", 100, "--output", tmp_path / "live.ply")
    frames, points = out.split()[0], out.split()[2]
    assert int(frames) == 4 and int(points) > 4000
    assert len(omniprof.read_cloud(tmp_path / "live.ply")) == int(points)


def test_compare_to_truth(tmp_path, corridor_dataset):
    reader = omniprof.DatasetReader(corridor_dataset)
    ex = omniprof.Extractor(reader.sensor)
    rec = omniprof.Reconstructor(reader.sensor)
    odo = reader.odometry
    with omniprof.open_cloud_writer(tmp_path / "c.ply") as w:
        for frame in reader:
            w.write(rec.to_world(ex.extract_frame(frame), omniprof.pose_at(odo, frame.device_timestamp_ns)))
    out = run("compare_to_truth.py", tmp_path / "c.ply", corridor_dataset, "--histogram", tmp_path / "h.png")
    rms_mm = float(out.split("RMS ")[1].split()[0])
    assert rms_mm < 0.5
    assert (tmp_path / "h.png").exists()


def write_dataset(directory, vs):
    with omniprof.DatasetWriter(directory, vs.sensor, format="raw") as w:
        for k in range(len(vs)):
            w.write_frame(vs.render(k), index=k, timestamp_ns=vs.timestamp_ns(k))
    return directory


def test_calibrate_sensor(tmp_path):
    # One instrument: the rim centred on the board scene's true mirror centre.
    mirror = write_dataset(tmp_path / "mirror",
                           omniprof.VirtualSensor("mirror", frames=2, config={"mirror": {"center_offset": [0, 0]}}))
    vs = omniprof.VirtualSensor("board", config={"board": {"distances": [0.8, 1.2, 1.6, 2.0, 2.4],
                                                           "alphas_deg": [25.96, 15.92, 6.98, -5.44]}})
    board = write_dataset(tmp_path / "board", vs)
    out = run("calibrate_sensor.py", mirror, board, tmp_path / "calibrated.json", "--plot", tmp_path / "side.png")
    assert "mirror centre (1159.50" in out and out.count("direction") == 4
    calibrated = omniprof.load_sensor(tmp_path / "calibrated.json")
    assert calibrated.focal_length == pytest.approx(vs.true_sensor.focal_length, rel=5e-4)
    assert calibrated.baseline == pytest.approx(vs.true_sensor.baseline, rel=1e-3)
    assert np.allclose(calibrated.center, vs.true_sensor.center, atol=0.01)
    assert (tmp_path / "side.png").stat().st_size > 10_000
