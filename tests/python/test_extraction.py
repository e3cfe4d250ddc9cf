import concurrent.futures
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


def test_simulate_returns_frames_and_truth():
    out = omniprof.simulate("board", frames=2)
    assert len(out["frames"]) == 2
    assert out["frames"][0].dtype == np.uint8
    assert isinstance(out["truth"], dict)
    assert isinstance(out["sensor"], omniprof.SensorConfig)
