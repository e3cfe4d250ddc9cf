# SPDX-License-Identifier: BSD-3-Clause
import gc

import numpy as np
import pytest

import omniprof


def small_sensor():
    s = omniprof.default_sensor(320, 240)
    return s


def write_dataset(path, frames=3, fmt="png", dtype=np.uint8):
    sensor = small_sensor()
    rng = np.random.default_rng(1)
    images = []
    with omniprof.DatasetWriter(path, sensor, format=fmt) as w:
        for k in range(frames):
            img = rng.integers(0, 200, size=(240, 320)).astype(dtype)
            images.append(img)
            w.write_frame(img, index=k, timestamp_ns=k * 40_000_000)
        w.write_odometry(np.array([[0, 0, 0, 0, 1, 0, 0, 0], [200_000_000, 1.0, 0, 0, 1, 0, 0, 0]], dtype=float))
    return images


@pytest.mark.parametrize("fmt", ["png", "pgm", "tiff", "raw"])
def test_write_then_iterate(tmp_path, fmt):
    images = write_dataset(tmp_path / "ds", fmt=fmt)
    frames = list(omniprof.open(str(tmp_path / "ds")))
    assert len(frames) == 3
    for k, f in enumerate(frames):
        assert f.index == k
        assert f.device_timestamp_ns == k * 40_000_000
        assert np.array_equal(f.image, images[k])
        assert not f.image.flags.writeable


def test_random_access_and_odometry(tmp_path):
    images = write_dataset(tmp_path / "ds")
    r = omniprof.DatasetReader(tmp_path / "ds")
    assert len(r) == 3
    assert np.array_equal(r.read(2), images[2])
    with pytest.raises(IndexError):
        r.read(3)
    odo = r.odometry
    assert odo.shape == (2, 8)
    mid = omniprof.pose_at(odo, 100_000_000)
    assert mid[0, 3] == pytest.approx(0.5)
    assert omniprof.pose_at(odo, 300_000_000) is None


def test_view_outlives_source_and_frame(tmp_path):
    images = write_dataset(tmp_path / "ds")
    src = omniprof.open("replay:" + str(tmp_path / "ds"))
    frame = src.next()
    image = frame.image
    del frame, src
    gc.collect()
    assert np.array_equal(image, images[0])  # the view keeps its frame and source alive


def test_context_manager_and_end_of_stream(tmp_path):
    write_dataset(tmp_path / "ds", frames=2)
    with omniprof.open(str(tmp_path / "ds")) as src:
        assert src.next() is not None
        assert src.next() is not None
        with pytest.raises(StopIteration):  # the end, not a timeout
            src.next(timeout=0.1)
        assert src.counters()["completed"] == 2


def test_strided_image_is_written_correctly(tmp_path):
    big = np.arange(480 * 640, dtype=np.uint32).reshape(480, 640).astype(np.uint8)
    view = big[::2, ::2]  # column-strided: copied once; row-strided views are not
    with omniprof.DatasetWriter(tmp_path / "ds", small_sensor()) as w:
        w.write_frame(view, index=0, timestamp_ns=0)
        w.write_frame(big[100:340, 200:520], index=1, timestamp_ns=1)
    r = omniprof.DatasetReader(tmp_path / "ds")
    assert np.array_equal(r.read(0), view)
    assert np.array_equal(r.read(1), big[100:340, 200:520])


def test_bad_images_are_clear_errors(tmp_path):
    with omniprof.DatasetWriter(tmp_path / "ds", small_sensor()) as w:
        with pytest.raises(TypeError, match="uint8 or uint16"):
            w.write_frame(np.zeros((240, 320), dtype=np.float32), index=0, timestamp_ns=0)
        with pytest.raises(ValueError, match="2-D"):
            w.write_frame(np.zeros((240, 320, 3), dtype=np.uint8), index=0, timestamp_ns=0)
        with pytest.raises(omniprof.ConfigError):
            w.write_frame(np.zeros((100, 100), dtype=np.uint8), index=0, timestamp_ns=0)


def test_missing_dataset_and_unknown_scheme(tmp_path):
    with pytest.raises(omniprof.Error):
        omniprof.open("replay:" + str(tmp_path / "missing"))
    with pytest.raises(omniprof.ConfigError):
        omniprof.open("bogus:thing")


def test_malformed_odometry_names_line(tmp_path):
    p = tmp_path / "odometry.csv"
    p.write_text("timestamp_ns,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n5,zz,0,0,1,0,0,0\n")
    with pytest.raises(omniprof.FormatError, match="3"):
        omniprof.read_odometry(p)


@pytest.mark.parametrize("ext", ["ply", "obj", "pcd"])
def test_cloud_round_trip(tmp_path, ext):
    pts = np.zeros(100, dtype=omniprof.point_dtype)
    pts["x"] = np.linspace(0, 1, 100)
    pts["y"] = 2.0
    pts["z"] = -0.5
    pts["intensity"] = 7
    pts["ray"] = np.arange(100)
    path = tmp_path / f"c.{ext}"
    omniprof.write_cloud(path, pts)
    back = omniprof.read_cloud(path)
    assert len(back) == 100
    assert np.allclose(back["x"], pts["x"], atol=1e-6)
    if ext == "ply":
        assert np.array_equal(back["ray"], pts["ray"])
    # (N, 3) coordinates work too
    omniprof.write_cloud(tmp_path / f"d.{ext}", np.column_stack([pts["x"], pts["y"], pts["z"]]))
    assert len(omniprof.read_cloud(tmp_path / f"d.{ext}")) == 100


def test_cloud_writer_discards_on_exception(tmp_path):
    path = tmp_path / "c.ply"
    with pytest.raises(RuntimeError):
        with omniprof.open_cloud_writer(path) as w:
            w.write(np.zeros((5, 3)))
            raise RuntimeError("boom")
    assert not path.exists()
    assert list(tmp_path.iterdir()) == []


def test_writer_counts_closes_and_refuses_to_overwrite(tmp_path):
    sensor = small_sensor()
    img = np.zeros((240, 320), np.uint8)
    w = omniprof.DatasetWriter(tmp_path / "ds", sensor, format="pgm")
    w.write_frame(img, index=0, timestamp_ns=0)
    w.write_frame(img, index=1, timestamp_ns=5)
    assert w.frames_written == 2
    w.close()
    with pytest.raises(omniprof.IoError, match="closed"):
        w.write_frame(img, index=2, timestamp_ns=9)
    with pytest.raises(omniprof.IoError, match="already holds a dataset"):
        omniprof.DatasetWriter(tmp_path / "ds", sensor)
    with omniprof.DatasetWriter(tmp_path / "ds", sensor, overwrite=True) as again:
        again.write_frame(img, index=0, timestamp_ns=0)
    r = omniprof.DatasetReader(tmp_path / "ds")
    assert len(r) == 1 and r.timestamp_ns(0) == 0 and str(r.path).endswith("ds")
    # Another sensor file than the dataset's.
    other = small_sensor()
    other.baseline = 0.5
    other.save(tmp_path / "other.json")
    assert omniprof.DatasetReader(tmp_path / "ds", sensor=tmp_path / "other.json").sensor.baseline == 0.5


def test_odometry_round_trip_and_slerp(tmp_path):
    half = np.sqrt(0.5)
    rows = np.array([[0, 0, 0, 0, 1, 0, 0, 0],
                     [1_000_000_000, 2.0, 0, 1.0, half, 0, 0, half]])  # 90 degrees about z
    omniprof.write_odometry(tmp_path / "odometry.csv", rows)
    back = omniprof.read_odometry(tmp_path / "odometry.csv")
    assert np.allclose(back, rows)
    mid = omniprof.pose_at(back, 500_000_000)
    assert np.allclose(mid[:3, 3], [1.0, 0, 0.5])
    angle = np.degrees(np.arctan2(mid[1, 0], mid[0, 0]))
    assert angle == pytest.approx(45.0)
    assert np.allclose(mid[:3, :3] @ mid[:3, :3].T, np.eye(3))
    assert omniprof.pose_at(back, -1) is None
    with pytest.raises(ValueError, match=r"\(N, 8\)"):
        omniprof.pose_at(np.zeros((2, 7)), 0)


@pytest.mark.parametrize("column, value, message", [(1, np.nan, "row 1 holds a NaN or infinite value"),
                                                     (7, np.inf, "row 1 holds a NaN or infinite value"),
                                                     (4, 0.0, "row 1 has a zero quaternion")])
def test_bad_odometry_rows_are_named_as_rows_and_as_records(tmp_path, column, value, message):
    rows = np.array([[0, 0, 0, 0, 1, 0, 0, 0], [1_000_000_000, 2.0, 0, 1.0, 1, 0, 0, 0]])
    rows[1, column] = value
    if column == 4:
        rows[1, 4:] = 0
    records = np.zeros(2, dtype=omniprof.odometry_dtype)
    for i, name in enumerate(omniprof.odometry_dtype.names):
        records[name] = rows[:, i]
    for given in (rows, records):
        with pytest.raises(omniprof.Error, match=message):
            omniprof.write_odometry(tmp_path / "odometry.csv", given)
        assert not (tmp_path / "odometry.csv").exists()


def test_cloud_writer_points_commit_and_discard(tmp_path):
    path = tmp_path / "c.pcd"
    w = omniprof.open_cloud_writer(path)
    w.write(np.zeros((4, 3)))
    w.write(np.ones((3, 3)))
    assert w.points == 7
    assert not path.exists()  # nothing under the name before commit
    w.commit()
    assert len(omniprof.read_cloud(path)) == 7
    with pytest.raises(ValueError, match="already committed"):
        w.write(np.zeros((1, 3)))
    d = omniprof.open_cloud_writer(tmp_path / "d.obj")
    d.write(np.zeros((2, 3)))
    d.discard()
    assert not (tmp_path / "d.obj").exists() and sorted(p.name for p in tmp_path.iterdir()) == ["c.pcd"]
    with pytest.raises(omniprof.Error):
        omniprof.open_cloud_writer(tmp_path / "e.xyz")


def test_reconstruction_in_the_sensor_frame_and_the_sigma_filter():
    vs = omniprof.VirtualSensor("corridor", frames=1, seed=3)
    profile = omniprof.Extractor(vs.sensor).extract(vs.render(0))
    pts = omniprof.Reconstructor(vs.sensor).to_sensor(profile)
    assert pts.dtype == omniprof.point_dtype and len(pts) == len(profile)
    assert np.allclose(pts["z"], -vs.sensor.baseline)
    model = omniprof.SensorModel(vs.sensor)
    peaks = profile.peaks
    assert np.allclose(np.hypot(pts["x"], pts["y"]), model.range_from_pixel_radius(peaks["radius"]), rtol=1e-5)
    assert np.array_equal(pts["ray"], peaks["ray"])
    sigma = pts["range_sigma"]
    cut = float(np.median(sigma))
    kept = omniprof.Reconstructor(vs.sensor, max_range_sigma=cut).to_sensor(profile)
    assert 0 < len(kept) < len(pts) and np.all(kept["range_sigma"] <= cut)
