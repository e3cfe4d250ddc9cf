# SPDX-License-Identifier: BSD-3-Clause
"""omniprof.Instrument with the virtual sensor: a complete dataset, the report of `capture --json`.

The fake-camera case is in test_aravis.py (it needs a network namespace).
"""
import _thread
import json
import os
import subprocess
import time

import numpy as np
import pytest

import omniprof

CLI = os.environ.get("OMNIPROF_BIN")


def rows(path):
    return path.read_text().splitlines()


def test_sim_capture_is_a_complete_dataset_with_the_simulations_odometry_and_the_cloud(tmp_path):
    inst = omniprof.Instrument("sim:corridor?frames=5")
    assert repr(inst) == "<Instrument sim:corridor>" and inst.source == "sim:corridor"
    report = inst.capture(tmp_path / "d", cloud=tmp_path / "d" / "cloud.ply")
    assert report["frames"] == 5 and report["profiles"] == 5 and report["points"] > 1000
    assert report["stopped"] is False and "error" not in report
    assert report["output"] == str(tmp_path / "d")
    d = tmp_path / "d"
    assert len(rows(d / "frames.csv")) == 6
    assert (d / "frames.raw").stat().st_size > 0 and (d / "sensor.json").exists()
    assert len(omniprof.read_cloud(d / "cloud.ply")) == report["points"]
    # odometry.csv is the simulated robot's trajectory.
    expected = omniprof.VirtualSensor("corridor", frames=5).odometry()
    np.testing.assert_allclose(omniprof.DatasetReader(d).odometry, expected, rtol=0, atol=1e-9)
    assert not (d / "lasers.json").exists() and not (d / "frame_poses.csv").exists()


def test_instrument_capture_takes_the_exposure_options(tmp_path):
    # Far too short for the pipe: auto lengthens it, and frames.csv records every frame's.
    inst = omniprof.Instrument("sim:pipe?frames=12&exposure_us=100")
    report = inst.capture(tmp_path / "d", exposure="auto", exposure_target=0.8, exposure_range=(50, 5000))
    assert report["exposure"]["exposure_us"] > 500
    header, *lines = rows(tmp_path / "d" / "frames.csv")
    assert header.startswith("index,timestamp_ns,exposure_us,")
    assert float(lines[0].split(",")[2]) == 100
    with pytest.raises(omniprof.ConfigError):
        inst.capture(tmp_path / "e", exposure="sometimes")


def test_a_replay_is_never_captured_into_its_own_dataset(tmp_path):
    d = tmp_path / "d"
    omniprof.Instrument("sim:board?frames=2").capture(d)
    before = sorted(p.name for p in d.iterdir())
    replay = omniprof.Instrument(f"replay:{d}")
    for output in (d, d / "sub", tmp_path):  # is it, lies inside it, holds it
        with pytest.raises(omniprof.ConfigError, match="overlaps the replayed dataset"):
            replay.capture(output, overwrite=True)
    assert sorted(p.name for p in d.iterdir()) == before and len(rows(d / "frames.csv")) == 3
    assert not (d / "sub").exists()


@pytest.mark.skipif(not CLI, reason="needs the omniprof program (OMNIPROF_BIN, set by ctest)")
def test_the_report_has_the_keys_of_capture_json(tmp_path):
    report = omniprof.Instrument("sim:board?frames=2").capture(tmp_path / "p")
    out = subprocess.run([CLI, "capture", "sim:board?frames=2", "--output", str(tmp_path / "c"), "--json", "--quiet"],
                         capture_output=True, text=True, check=True)
    cli = json.loads(out.stdout)
    assert set(report) == set(cli)
    assert report["frames"] == cli["frames"] == 2


def test_live_odometry_matches_every_frame_and_the_dataset_records_it(tmp_path):
    # odometry.csv behind the live interface (csv:, host clock) spanning the capture: x = t.
    now = time.monotonic_ns()
    ts = np.arange(now - 10**9, now + 60 * 10**9, 10**7, dtype=np.int64)
    samples = ["timestamp_ns,x,y,z,qw,qx,qy,qz"] + [f"{t},{(t - now) * 1e-9:.9f},0,0,1,0,0,0" for t in ts]
    (tmp_path / "odo.csv").write_text("\n".join(samples) + "\n")
    inst = omniprof.Instrument("sim:board?frames=4", odometry=f"csv:{tmp_path / 'odo.csv'}")
    report = inst.capture(tmp_path / "d")
    assert report["odometry"]["matched"] == 4 and report["odometry"]["unmatched"] == 0 and report["unposed"] == 0
    assert report["odometry"]["source"].startswith("csv:")
    table = rows(tmp_path / "d" / "frame_poses.csv")
    assert table[0].startswith("index,timestamp_ns,host_timestamp_ns,odometry,")
    assert len(table) == 5 and all(r.split(",")[3] == "matched" for r in table[1:])
    # The pose a frame got is the odometry at its arrival time.
    for r in table[1:]:
        f = r.split(",")
        assert float(f[6]) == pytest.approx((int(f[2]) - now) * 1e-9, abs=1e-6)
    assert len(omniprof.DatasetReader(tmp_path / "d").odometry) == 4


def test_options_reach_the_source_and_bad_ones_are_config_errors(tmp_path):
    config = tmp_path / "capture.json"
    config.write_text(json.dumps({"acquisition": {"frames": 3}}))
    assert omniprof.Instrument("sim:board", sensor=config).capture(tmp_path / "a")["frames"] == 3
    assert omniprof.Instrument("sim:board", options={"frames": "2"}).capture(tmp_path / "b")["frames"] == 2
    with pytest.raises(omniprof.ConfigError):
        omniprof.Instrument("sim:board?frames=1").capture(tmp_path / "c", format="jpeg2000")
    odo = tmp_path / "odo.csv"
    odo.write_text("timestamp_ns,x,y,z,qw,qx,qy,qz\n1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0,0\n")
    with pytest.raises(omniprof.ConfigError, match="extract"):  # odometry is matched as frames are extracted
        omniprof.Instrument("sim:board?frames=1", odometry=f"csv:{odo}").capture(tmp_path / "e", extract=False)
    with pytest.raises(omniprof.ConfigError):
        omniprof.Instrument("sim:board", lasers=["nonsense:0"])
    with pytest.raises(omniprof.IoError):
        omniprof.Instrument("sim:board", odometry=f"csv:{tmp_path / 'missing.csv'}")


def test_ctrl_c_ends_the_capture_with_a_complete_dataset_then_raises(tmp_path):
    inst = omniprof.Instrument("sim:board?frames=100000&rate=20")
    reports = []

    def progress(report):
        reports.append(report)
        _thread.interrupt_main()  # as if Ctrl-C were pressed now

    with pytest.raises(KeyboardInterrupt):
        inst.capture(tmp_path / "d", progress=progress)
    assert len(reports) == 1
    n = len(rows(tmp_path / "d" / "frames.csv")) - 1
    assert n >= reports[0]["frames"] and n < 100000
    assert len(omniprof.DatasetReader(tmp_path / "d")) == n
    # The instrument is ready for another capture.
    assert inst.capture(tmp_path / "e", frames=2)["frames"] == 2


def test_stop_from_another_thread_ends_the_capture(tmp_path):
    import threading

    inst = omniprof.Instrument("sim:board?frames=100000&rate=20")
    started = threading.Event()

    def progress(report):
        started.set()

    stopper = threading.Thread(target=lambda: (started.wait(60), inst.stop()))
    stopper.start()
    report = inst.capture(tmp_path / "d", progress=progress)
    stopper.join()
    assert report["stopped"] is True and 0 < report["frames"] < 100000
