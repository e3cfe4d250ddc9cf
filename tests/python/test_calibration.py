# SPDX-License-Identifier: BSD-3-Clause
"""Calibration from Python: the mirror centre, segment ends, F and b, the board measurement.

The data are the virtual sensor's `mirror` and `board` scenes (the same as the CLI
test tests/cli/calibrate.cmake) and synthetic board ends made like those of
tests/unit/test_param_estimation.cpp.
"""
import concurrent.futures
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import omniprof

BOARD = {"board": {"distances": [0.8, 1.1, 1.4, 1.7, 2.0, 2.3, 2.6], "alphas_deg": [25.96, 15.92, 6.98, -5.44]}}
SIDE = 0.31
TRUE_F, TRUE_B = 0.005166, 0.70212


@pytest.fixture(scope="module")
def mirror():
    vs = omniprof.VirtualSensor("mirror")
    return vs, [vs.render(k) for k in range(len(vs))]


@pytest.fixture(scope="module")
def board():
    vs = omniprof.VirtualSensor("board", config=BOARD)
    return vs, [vs.render(k) for k in range(len(vs))]


@pytest.fixture(scope="module")
def board_dataset(board, tmp_path_factory):
    """The board frames as a dataset, frame 3 spoiled on disk."""
    vs, frames = board
    d = tmp_path_factory.mktemp("board")
    with omniprof.DatasetWriter(d, vs.sensor, format="pgm") as w:
        for k, img in enumerate(frames):
            w.write_frame(img, index=k, timestamp_ns=vs.timestamp_ns(k))
    spoiled = sorted((d / "frames").iterdir())[3]
    spoiled.write_bytes(b"not an image")
    return d


# --- mirror centre -------------------------------------------------------------------

def test_mirror_centre_over_frames_matches_truth(mirror):
    vs, frames = mirror
    truth = vs.truth()["mirror"]
    cal = omniprof.MirrorCalibrator()
    for k, img in enumerate(frames):
        fit = cal.add(img, k)
        assert fit.ok and fit.status == "ok" and fit.reason == ""
        assert fit.boundary_points > 1000 and fit.rms_residual < 0.1
    r = cal.result()
    assert r.frames_used == len(frames) and r.rejected == []
    assert 0 <= r.minor_std < 0.05 and 0 <= r.eccentricity_std < 1e-3 and 0 <= r.angle_std_deg < 1
    assert np.allclose(r.ellipse.center, truth["center"], atol=0.01)
    assert r.ellipse.major == pytest.approx(truth["axes"][0], abs=0.1)
    assert r.eccentricity == pytest.approx(truth["eccentricity"], abs=1e-3)
    assert np.all(r.center_std < 0.01) and r.major_std < 0.05
    d = r.ellipse.to_dict()
    assert set(d) == {"center", "axes", "angle_deg", "eccentricity"}
    assert d["angle_deg"] == pytest.approx(truth["angle_deg"], abs=0.5)
    # What the operator is told (as `omniprof calibrate mirror --live sim:mirror`).
    a = omniprof.alignment_advice(r.ellipse, 2320, 1728)
    assert np.allclose(a.offset, [3.70, -2.30], atol=0.01)
    assert "move the mirror image left" in a.text
    assert not a.centred and not a.square and a.tilt_deg == pytest.approx(1.5, abs=0.05)
    assert a.eccentricity == pytest.approx(r.ellipse.eccentricity) and 0 <= a.tilt_axis_deg < 180
    assert omniprof.alignment_advice(r.ellipse, 2320, 1728, center_px=5, eccentricity=0.03).centred


def test_mirror_overlay_png(mirror, tmp_path):
    _, frames = mirror
    rim = omniprof.fit_mirror(frames[0]).ellipse
    omniprof.write_mirror_overlay(frames[0], rim, tmp_path / "rim.png")
    data = (tmp_path / "rim.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    assert [p.name for p in tmp_path.iterdir()] == ["rim.png"]  # written atomically, nothing left over
    with pytest.raises(omniprof.IoError):
        omniprof.write_mirror_overlay(frames[0], rim, tmp_path / "missing" / "rim.png")


def test_fit_mirror_reads_strided_views_and_16_bit_images(mirror):
    _, frames = mirror
    img = frames[0]
    ref = omniprof.fit_mirror(img).ellipse
    big = np.zeros((img.shape[0], img.shape[1] + 40), np.uint8)
    big[:, 20:-20] = img
    view = big[:, 20:-20]
    assert not view.flags.c_contiguous
    assert np.allclose(omniprof.fit_mirror(view).ellipse.center, ref.center, atol=1e-9)
    deep = img.astype(np.uint16) << 4
    fit = omniprof.fit_mirror(deep, omniprof.MirrorFitSettings(threshold=20 * 16), bit_depth=12)
    assert np.allclose(fit.ellipse.center, ref.center, atol=0.01)


def test_frames_without_a_mirror_are_rejected_saying_why():
    fit = omniprof.fit_mirror(np.zeros((480, 640), np.uint8))
    assert fit.status == "no_mirror" and not fit.ok
    assert "light the mirror" in fit.reason
    cal = omniprof.MirrorCalibrator(omniprof.MirrorFitSettings(threshold=30))
    assert cal.add(np.zeros((480, 640), np.uint8), 7).status == "no_mirror"
    cal.reject(8, "unreadable")
    with pytest.raises(omniprof.CalibrationError, match="light the mirror"):
        cal.result()
    with pytest.raises(TypeError, match="uint8 or uint16"):
        omniprof.fit_mirror(np.zeros((480, 640), np.float32))


def test_fit_ellipse_and_ellipse_geometry():
    e = omniprof.Ellipse(center=(100.0, 80.0), major=60.0, minor=40.0, angle_deg=30.0)
    assert e.eccentricity == pytest.approx(np.sqrt(1 - (40 / 60) ** 2))
    pts = np.array([e.point_at(t) for t in np.linspace(0, 2 * np.pi, 50, endpoint=False)])
    fit = omniprof.fit_ellipse(pts)
    assert fit.rms_residual < 0.02  # OpenCV fits in single precision
    assert np.allclose(fit.ellipse.center, [100, 80], atol=0.01)
    assert fit.ellipse.major == pytest.approx(60, abs=0.02) and fit.ellipse.minor == pytest.approx(40, abs=0.02)
    assert fit.ellipse.angle_deg == pytest.approx(30, abs=0.05)
    a, b = e.major_axis_ends()
    assert np.linalg.norm(a - b) == pytest.approx(60)
    assert e.distance((100.0, 80.0)) < 0 < e.distance((200.0, 80.0))
    assert abs(e.distance(pts[7])) < 1e-9
    with pytest.raises(omniprof.CalibrationError):
        omniprof.fit_ellipse(pts[:5])
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        omniprof.fit_ellipse(np.zeros((10, 3)))


# --- segment ends ----------------------------------------------------------------------

def side_from_ends(sensor, ends):
    p = omniprof.SensorModel(sensor).pixels_to_points(ends)
    return np.linalg.norm(p[0] - p[1])


def test_board_ends_triangulate_to_the_board_side(board):
    vs, frames = board
    finder = omniprof.TargetEdgeFinder(vs.sensor)
    assert finder.settings.threshold == vs.sensor.extraction.threshold  # as the CLI
    errors = []
    for img in frames[:4] + frames[-4:]:
        found = finder.find(img)
        assert len(found) == 1 and found.reason == ""
        s = found.segments[0]
        assert s.ends.shape == (2, 2) and all(0 < x < 0.5 for x in s.sigma)
        assert s.length_px > 25 and s.plateau > 0 and s.phi[0] != s.phi[1]
        errors.append(side_from_ends(vs.true_sensor, s.ends) - SIDE)
        o = s.observation(9, SIDE)
        assert o.frame == 9 and o.length == SIDE and np.array_equal(o.ends, s.ends) and o.sigma == s.sigma
    assert np.max(np.abs(errors)) < 0.001
    # The paper's region ellipse puts the ends well beyond the true ones.
    paper = omniprof.find_target_segments(frames[0], vs.sensor, omniprof.EdgeSettings(method="ellipse"))
    assert side_from_ends(vs.true_sensor, paper.segments[0].ends) - SIDE > 0.01


def test_four_threads_find_the_same_ends(board):
    vs, frames = board
    work = frames[::7]
    find = lambda img: omniprof.find_target_segments(img, vs.sensor).segments[0].ends  # noqa: E731
    single = [find(img) for img in work]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        multi = list(pool.map(find, work))
    assert all(np.array_equal(a, b) for a, b in zip(single, multi))


def test_frames_without_a_target_line_say_why(board):
    vs, frames = board
    dark = omniprof.find_target_segments(np.zeros_like(frames[0]), vs.sensor)
    assert len(dark) == 0 and "laser light" in dark.reason
    cut = omniprof.TargetEdgeFinder(vs.sensor, omniprof.EdgeSettings(roi=(0, 0, 1300, 1728)))
    assert cut.settings.roi == (0, 0, 1300, 1728)
    found = cut.find(frames[0])
    assert len(found) == 0 and found.reason
    with pytest.raises(omniprof.ConfigError):
        cut.find(frames[0][:100, :100])
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.EdgeSettings(method="hough")
    assert info.value.key == "method"
    with pytest.raises(TypeError, match="unknown setting 'treshold'"):
        omniprof.EdgeSettings(treshold=3)


# --- F and b -----------------------------------------------------------------------

def test_f_and_b_from_a_board_dataset_match_truth_and_the_cli(board_dataset, tmp_path):
    reader = omniprof.DatasetReader(board_dataset)
    obs = omniprof.observe_target(reader, omniprof.TargetEdgeFinder(reader.sensor), SIDE)
    assert obs.frames == 28 and len(obs) >= 26
    assert [r["frame"] for r in obs.rejected][:1] == [3]
    est = omniprof.estimate_parameters(reader.sensor, obs)
    assert est.focal_length == pytest.approx(TRUE_F, rel=5e-4)
    assert est.baseline == pytest.approx(TRUE_B, rel=1e-3)
    assert est.frames == 28 and est.frames_used >= 26 and est.rejected >= 1
    assert est.residual < 1e-4 and est.focal_length_sigma > 0 and est.baseline_sigma > 0
    assert est.curvature == pytest.approx(0.25 / est.focal_length)
    assert est.start == {"focal_length": reader.sensor.focal_length, "baseline": reader.sensor.baseline}
    assert 0.07 < est.old_errors[2]["error"] < 0.25 and est.old_errors[2]["range"] == 3.0
    assert est.sensor.focal_length == est.focal_length and est.sensor.baseline == est.baseline
    assert "F=5.16" in repr(est)
    # Every field of the JSON object is an attribute with the same value.
    for key, value in est.to_dict().items():
        got = getattr(est, key)
        assert (list(got) if key == "center" else got) == (list(value) if key == "center" else value), key
    assert est.range_min < 1.0 < 2.5 < est.range_max and 0 < est.iterations and est.cost > 0
    assert -1 <= est.correlation <= 1

    binary = os.environ.get("OMNIPROF_BIN")
    if not binary:
        pytest.skip("OMNIPROF_BIN not set (run through CTest)")
    out = subprocess.run([binary, "calibrate", "params", str(board_dataset), "--target-length", str(SIDE),
                          "--output", str(tmp_path / "calibrated.json"), "--json"],
                         capture_output=True, text=True, check=True)
    cli = json.loads(out.stdout)
    mine = est.to_dict()
    assert set(cli) - set(mine) == {"output"} and set(mine) <= set(cli)
    for key, value in mine.items():
        if isinstance(value, float):
            assert cli[key] == pytest.approx(value, rel=1e-9, abs=1e-15), key
        elif isinstance(value, tuple):
            assert cli[key] == pytest.approx(list(value)), key
        else:
            assert cli[key] == pytest.approx(value), key


def test_observe_target_releases_the_gil(board_dataset):
    reader = omniprof.DatasetReader(board_dataset)
    finder = omniprof.TargetEdgeFinder(reader.sensor)
    ticks = []
    done = threading.Event()
    counting = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(1)
            counting.set()
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    assert counting.wait(10), "the counting thread never started"
    before = len(ticks)
    omniprof.observe_target(str(board_dataset), finder, SIDE)  # by path, too
    during = len(ticks) - before
    done.set()
    t.join()
    assert during >= 10  # holding the GIL for the whole dataset would allow none


def board_segments(truth, noise_px=0.05, directions=(25.96, 15.92, 6.98, -5.44, 90, 160), seed=7):
    """Exact projections of board edges plus noise, like tests/unit/test_param_estimation.cpp."""
    model = omniprof.SensorModel(truth)
    rng = np.random.default_rng(seed)
    segments = []
    for direction in directions:
        for d in np.arange(0.8, 2.81, 0.1):
            yaw = (len(segments) % 5) * 4.0 - 8.0
            th, psi = np.radians(direction), np.radians(direction + yaw)
            c = d * np.array([np.cos(th), np.sin(th)])
            t = np.array([-np.sin(psi), np.cos(psi)])
            ends3 = [np.append(c + h * SIDE * t, -truth.baseline) for h in (-0.5, 0.5)]
            ends = model.points_to_pixels(np.array(ends3)) + rng.normal(0, noise_px, (2, 2))
            segments.append(omniprof.SegmentObservation(len(segments), ends, SIDE, sigma=(noise_px, noise_px)))
    return segments


def design_and_truth():
    design = omniprof.default_sensor()
    truth = omniprof.default_sensor()
    truth.focal_length, truth.baseline = TRUE_F, TRUE_B
    return design, truth


def test_f_and_b_from_synthetic_ends_with_outliers():
    design, truth = design_and_truth()
    segs = board_segments(truth)
    for s in segs[::11]:
        s.ends = s.ends + np.array([[25.0, 0.0], [0.0, 0.0]])  # spoiled ends
    est = omniprof.estimate_parameters(design, segs)
    assert est.focal_length == pytest.approx(TRUE_F, rel=5e-4)
    assert est.baseline == pytest.approx(TRUE_B, rel=1e-3)
    assert abs(est.focal_length - TRUE_F) < 4 * est.focal_length_sigma
    spoiled = {s.frame for s in segs[::11]}
    assert spoiled <= {r["frame"] for r in est.rejections}
    assert est.frames == len(segs) and est.segments_used <= len(segs) - len(spoiled)
    assert omniprof.range_error(truth, est.sensor, 2.8) == pytest.approx(0, abs=5e-4)
    assert 0.07 < omniprof.range_error(truth, design, 3.0) < 0.25
    assert 0 < omniprof.predicted_length_sigma(truth, segs[1]) < 1e-3
    # The mirror centre too, from segments in six directions.
    c = omniprof.estimate_parameters(design, tuple(segs), omniprof.ParamEstimationSettings(estimate_center=True))
    assert np.allclose(c.center, truth.center, atol=0.5) and np.all(c.center_sigma > 0)
    assert "center_sigma" in c.to_dict() and "center_sigma" not in est.to_dict()


def test_segments_that_cannot_determine_f_and_b_are_calibration_errors():
    design, truth = design_and_truth()
    segs = board_segments(truth)
    with pytest.raises(omniprof.CalibrationError, match="capture"):
        omniprof.estimate_parameters(design, segs[:5])
    one_distance = [s for s in segs if s.frame % 21 == 7]
    with pytest.raises(omniprof.CalibrationError, match="distances"):
        omniprof.estimate_parameters(design, one_distance, omniprof.ParamEstimationSettings(min_segments=5))
    with pytest.raises(omniprof.CalibrationError, match="converge"):
        omniprof.estimate_parameters(design, segs, omniprof.ParamEstimationSettings(max_iterations=1))
    with pytest.raises(TypeError):
        omniprof.estimate_parameters(design, [1, 2, 3])
    with pytest.raises(ValueError, match=r"\(2, 2\)"):
        omniprof.SegmentObservation(0, np.zeros((3, 2)), SIDE)


# --- the board ---------------------------------------------------------------------------

def test_measure_board_per_direction(board_dataset):
    reader = omniprof.DatasetReader(board_dataset)
    obs = omniprof.observe_target(reader, omniprof.TargetEdgeFinder(reader.sensor), SIDE)
    calibrated = omniprof.estimate_parameters(reader.sensor, obs).sensor
    m = omniprof.measure_board(calibrated, obs)
    assert m.nominal == SIDE and m.frames == 28 and m.measured == len(obs) and m.rejected >= 1
    assert len(m.directions) == 4
    for d in m.directions:
        assert abs(d["mean_error"]) < 2e-4 and d["std"] < 1e-3
        assert d["count"] == len(d["samples"]) and d["distance_min"] < d["distance_max"]
    assert m.samples.dtype == omniprof.board_sample_dtype and len(m.samples) == m.measured
    assert np.all(np.abs(m.samples["side"] - SIDE) < 1e-3)
    assert m.mean == pytest.approx(SIDE, abs=2e-4) and 0 < m.std < 1e-3
    assert m.mean_error == pytest.approx(m.mean - SIDE)
    # The design values measure the board far too long.
    assert omniprof.measure_board(reader.sensor, obs.segments).mean_error > 0.01
    with pytest.raises(omniprof.CalibrationError):
        omniprof.measure_board(calibrated, [])


@pytest.mark.parametrize("cls", [omniprof.MirrorFitSettings, omniprof.EdgeSettings, omniprof.ParamEstimationSettings])
def test_every_setting_round_trips(cls):
    default = cls()
    for name in (n for n in dir(default) if not n.startswith("_")):
        value = getattr(default, name)
        new = {bool: lambda v: not v, int: lambda v: v + 1, float: lambda v: v + 0.5, tuple: lambda v: (1, 2, 3, 4),
               str: lambda v: "ellipse" if v == "polar" else "polar"}[type(value)](value)
        assert getattr(cls(**{name: new}), name) == new, name
        assert getattr(cls(), name) == value  # defaults are per instance


def test_settings_take_keywords_and_document_units():
    s = omniprof.ParamEstimationSettings(min_segments=30, loss_scale=2.0)
    assert s.min_segments == 30 and s.loss_scale == 2.0 and not s.estimate_center
    assert omniprof.MirrorFitSettings(subpixel=False).subpixel is False
    with pytest.raises(TypeError, match="unknown setting"):
        omniprof.MirrorFitSettings(thresh=3)
    assert "metres" in omniprof.SegmentObservation.__doc__
    assert "GIL" in omniprof.estimate_parameters.__doc__
    assert "pixels" in omniprof.TargetEdgeFinder.__doc__
