# SPDX-License-Identifier: BSD-3-Clause
import concurrent.futures
import json
import csv
import os
import subprocess

import numpy as np
import pytest

import omniprof


@pytest.fixture(scope="module")
def corridor():
    vs = omniprof.VirtualSensor("corridor", frames=4, seed=3)
    return vs, [vs.render(k) for k in range(4)]


def test_profile_is_a_structured_array_near_truth(corridor):
    vs, frames = corridor
    e = omniprof.Extractor(vs.sensor)
    p = e.extract(frames[0], index=0)
    peaks = p.peaks
    assert set(peaks.dtype.names) >= {"ray", "radius", "intensity", "width", "sigma", "saturated"}
    assert p.rays_with_peak == len(peaks) and p.rays_in_fan == len(e.fan_rays)
    truth = vs.ray_truth(0)
    hit = truth["hit"][peaks["ray"]]
    err = peaks["radius"][hit] - truth["radius"][peaks["ray"][hit]]
    assert np.mean(np.abs(err)) < 0.05
    assert len(peaks) >= 0.99 * truth["hit"].sum()


def test_strided_view_matches_contiguous_copy(corridor):
    vs, frames = corridor
    s = vs.sensor
    big = np.zeros((s.camera.height + 20, s.camera.width + 30), dtype=np.uint8)
    big[10:-10, 15:-15] = frames[1]
    view = big[10:-10, 15:-15]
    assert not view.flags.c_contiguous
    e = omniprof.Extractor(s)
    a = e.extract(view).peaks
    b = e.extract(np.ascontiguousarray(view)).peaks
    assert np.array_equal(a, b)


def test_wrong_dtype_and_shape(corridor):
    vs, frames = corridor
    e = omniprof.Extractor(vs.sensor)
    with pytest.raises(TypeError, match="uint8 or uint16"):
        e.extract(frames[0].astype(np.float32))
    with pytest.raises(ValueError, match="2-D"):
        e.extract(frames[0][None])
    with pytest.raises(omniprof.ConfigError):
        e.extract(frames[0][:100, :100])


def test_four_threads_give_the_same_results(corridor):
    vs, frames = corridor
    e = omniprof.Extractor(vs.sensor)
    single = [e.extract(f).peaks for f in frames * 4]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        multi = list(pool.map(lambda f: e.extract(f).peaks, frames * 4))
    for a, b in zip(single, multi):
        assert np.array_equal(a, b)


def test_uint16_with_bit_depth():
    vs = omniprof.VirtualSensor("corridor", frames=1, config={"render": {"bit_depth": 12}})
    img = vs.render(0)
    assert img.dtype == np.uint16 and img.max() < 4096
    p = omniprof.Extractor(vs.sensor).extract(img, bit_depth=12)
    assert len(p) > 1000


def test_options_and_help():
    o = omniprof.ExtractorOptions()
    o.selection = "nearest"
    assert o.selection == "nearest"
    with pytest.raises(omniprof.ConfigError):
        o.selection = "loudest"
    doc = omniprof.Extractor.__doc__
    assert "pixels" in doc and "uint16" in doc


def test_reconstruct_to_world_matches_truth(corridor):
    vs, frames = corridor
    e = omniprof.Extractor(vs.sensor)
    r = omniprof.Reconstructor(vs.sensor)
    p = e.extract(frames[2], index=2)
    pts = r.to_world(p, vs.base_pose(2))
    assert len(pts) == len(p)
    # Every point lies on a corridor surface (walls, floor, ceiling or an object) to < 2 mm.
    t = vs.scene_truth()
    assert t.scene_type == "corridor"
    dist = t.distance(np.column_stack([pts["x"], pts["y"], pts["z"]]).astype(float))
    assert np.sqrt(np.mean(dist**2)) < 0.002


def test_parity_with_the_cli(tmp_path, corridor):
    binary = os.environ.get("OMNIPROF_BIN")
    if not binary:
        pytest.skip("OMNIPROF_BIN not set (run through CTest)")
    vs, frames = corridor
    ds = tmp_path / "ds"
    with omniprof.DatasetWriter(ds, vs.sensor) as w:
        w.write_frame(frames[0], index=0, timestamp_ns=0)
    image = next((ds / "frames").iterdir())
    vs.sensor.save(tmp_path / "sensor.json")
    out = tmp_path / "profile.csv"
    subprocess.run([binary, "extract", str(image), "--sensor", str(tmp_path / "sensor.json"),
                    "--output", str(out)], check=True)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    peaks = omniprof.Extractor(vs.sensor).extract(frames[0]).peaks
    assert len(rows) == len(peaks)
    assert np.allclose([float(r["radius"]) for r in rows], peaks["radius"], atol=1e-4)
    assert [int(r["ray"]) for r in rows] == list(peaks["ray"])


def test_sim_source_iterates_with_frames(corridor):
    with omniprof.open("sim:corridor?frames=3&seed=3") as src:
        frames = list(src)
    assert [f.index for f in frames] == [0, 1, 2]
    assert frames[0].image.shape == (1728, 2320)


def test_sim_source_exposure_is_set_and_recorded():
    with omniprof.open("sim:pipe?frames=3&exposure_us=500") as src:
        first = src.next()
        assert first.exposure_us == 500 and first.info["exposure_us"] == 500
        limits = src.exposure_limits
        assert limits["max_us"] <= 1e6 / 80 + 1e-6  # the drive's 80 frames/s cap the exposure
        assert src.set_exposure(1e9) == (limits["max_us"], 0.0)
        assert src.set_exposure(2000) == (2000, 0.0)
        bright = src.next()
        assert bright.exposure_us == 2000
        # Four times the exposure: the line saturates; the profile carries the exposure.
        extractor = omniprof.Extractor(src.sensor)
        dim, lit = extractor.extract_frame(first), extractor.extract_frame(bright)
        assert lit.exposure_us == 2000 and dim.exposure_us == 500
        assert dim.saturated == 0 and lit.saturated > 0.9 * len(lit)


def test_simulate_returns_frames_and_truth():
    out = omniprof.simulate("board", frames=2)
    assert len(out["frames"]) == 2
    assert out["frames"][0].dtype == np.uint8
    assert isinstance(out["truth"], dict)
    assert isinstance(out["sensor"], omniprof.SensorConfig)


def test_profile_counters_and_peak_dtype(corridor):
    vs, frames = corridor
    p = omniprof.Extractor(vs.sensor).extract(frames[0], index=5, timestamp_ns=123)
    assert (p.index, p.timestamp_ns) == (5, 123)
    assert p.rays_total == vs.sensor.extraction.rays
    assert p.rays_in_fan == p.rays_with_peak + p.rays_without_peak
    assert p.saturated == int(p.peaks["saturated"].sum()) and p.ambiguous >= int(p.peaks["ambiguous"].sum())
    assert p.peaks.dtype == omniprof.peak_dtype
    assert len(omniprof.Profile()) == 0


def test_extractor_options_change_the_result(corridor):
    vs, frames = corridor
    base = omniprof.Extractor(vs.sensor).extract(frames[0]).peaks
    o = omniprof.ExtractorOptions()
    o.noise_sigma *= 2
    e = omniprof.Extractor(vs.sensor, o)
    # The predicted sigma grows with the noise floor, at most in proportion: where the
    # background samples show more noise than the floor, that noise counts (docs/extraction.md).
    doubled = np.median(e.extract(frames[0]).peaks["sigma"])
    assert np.median(base["sigma"]) * 1.05 < doubled <= 2 * np.median(base["sigma"]) * (1 + 1e-6)
    assert e.sensor.camera.width == vs.sensor.camera.width
    o = omniprof.ExtractorOptions()
    o.max_width, o.min_separation, o.background_samples = 3, 2, 4
    assert (o.max_width, o.min_separation, o.background_samples) == (3, 2, 4)
    assert np.all(omniprof.Extractor(vs.sensor, o).extract(frames[0]).peaks["width"] <= 3)


def test_source_frames_and_counters():
    with omniprof.open("sim:board", {"frames": "2", "rate": "50"}) as src:
        f = src.next(timeout=2.0)
        assert f is not None and f.host_timestamp_ns > 0 and f.bit_depth == 8
        assert repr(f) == "<Frame 0 2320x1728>"
        assert f.info == {"index": 0, "device_timestamp_ns": f.device_timestamp_ns,
                          "host_timestamp_ns": f.host_timestamp_ns, "status": "ok",
                          "exposure_us": 1000.0, "gain_db": 0.0}
        assert repr(src).startswith("<Source sim:")
        list(src)
        c = src.counters()
    assert c["completed"] == 2 and c["dropped"] == 0
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.open("sim:board?loudness=3")
    assert info.value.key == "loudness"


def test_virtual_sensor_truth_and_motion(tmp_path):
    vs = omniprof.VirtualSensor("corridor", frames=3, seed=2)
    assert len(vs) == 3 and vs.bit_depth == 8
    odo = vs.odometry()
    assert odo.shape[1] == 8 and len(odo) >= 2
    # The base pose of a frame is the odometry at its timestamp.
    k = 2
    assert np.allclose(vs.base_pose(k), omniprof.pose_at(odo, vs.timestamp_ns(k)), atol=1e-9)
    with pytest.raises(IndexError):
        vs.timestamp_ns(3)
    with pytest.raises(IndexError):
        vs.render(3)
    rt = vs.ray_truth(0)
    assert rt["hit"].shape == (vs.sensor.extraction.rays,) and np.isnan(rt["range"][~rt["hit"]]).all()
    assert omniprof.VirtualSensor("board", frames=2).odometry().shape == (0, 8)  # static base
    # truth.json, written and read back.
    (tmp_path / "truth.json").write_text(json.dumps(vs.truth()))
    t = omniprof.SceneTruth.load(tmp_path / "truth.json")
    assert t.scene_type == "corridor"
    assert t.nominal_sensor.baseline == vs.sensor.baseline and t.sensor.baseline == vs.true_sensor.baseline
    again = omniprof.SceneTruth.parse(json.dumps(vs.truth()), "mine.json")
    wall = np.array([[0.0, 1.0, 1.0]])  # the corridor's left wall is 1 m to the side
    assert t.distance(wall) == pytest.approx(again.distance(wall))
    with pytest.raises(omniprof.FormatError, match="mine.json"):
        omniprof.SceneTruth.parse("{", "mine.json")


def test_moving_targets_have_per_frame_truth():
    vs = omniprof.VirtualSensor("board", frames=2, config={"board": {"distances": [0.8, 2.0], "alphas_deg": [0.0]}})
    t = vs.scene_truth()
    e = omniprof.Extractor(vs.sensor)
    r = omniprof.Reconstructor(vs.true_sensor)
    for k in range(2):
        pts = r.to_world(e.extract(vs.render(k)), vs.base_pose(k))
        xyz = np.column_stack([pts["x"], pts["y"], pts["z"]]).astype(float)
        assert np.median(t.distance(xyz, frame=k)) < 0.002
        assert np.median(t.distance(xyz, frame=1 - k)) > 0.5  # the board was elsewhere then


def test_simulate_timestamps():
    out = omniprof.simulate("corridor", frames=3, seed=4)
    assert len(out["timestamps_ns"]) == 3 and out["timestamps_ns"] == sorted(out["timestamps_ns"])
    vs = omniprof.VirtualSensor("corridor", frames=3, seed=4)
    assert out["timestamps_ns"] == [vs.timestamp_ns(k) for k in range(3)]
    assert np.array_equal(out["frames"][1], vs.render(1))
