# SPDX-License-Identifier: BSD-3-Clause
"""Bad values and the friction of issue 15 from Python: each is refused naming what is wrong."""
import math
import pydoc

import numpy as np
import pytest

import omniprof


@pytest.mark.parametrize("cls, fields", [
    (omniprof.ExtractorOptions, {"selection": "nearest", "max_width": 7}),
    (omniprof.CameraGeometry, {"width": 640, "height": 480}),
    (omniprof.ExtractionSettings, {"rays": 512, "threshold": 30.0}),
    (omniprof.MirrorFitSettings, {"threshold": 30.0}),
    (omniprof.EdgeSettings, {"method": "ellipse"}),
    (omniprof.ParamEstimationSettings, {"min_segments": 30}),
    (omniprof.SensorConfig, {"baseline": 0.5}),
])
def test_every_options_type_takes_keywords(cls, fields):
    obj = cls(**fields)
    for key, value in fields.items():
        assert getattr(obj, key) == value
    with pytest.raises(TypeError, match="unknown setting 'bogus'"):
        cls(bogus=1)


def test_next_tells_a_timeout_from_the_end():
    src = omniprof.open("sim:mirror?frames=1")
    assert src.next(timeout=0.05) is None  # not started: a timeout
    src.start()
    assert src.next(timeout=5.0) is not None
    with pytest.raises(StopIteration):  # the end of the stream
        src.next(timeout=0.05)
    src.stop()


def test_help_shows_python_types_and_docstrings():
    text = pydoc.render_doc(omniprof._omniprof, renderer=pydoc.plaintext)
    assert "omniprof::" not in text
    assert "read_cloud(path: os.PathLike) -> numpy.ndarray" in text
    assert "truth.json" in omniprof.SceneTruth.load.__doc__
    assert "FormatError" in omniprof.SceneTruth.parse.__doc__


@pytest.mark.parametrize("bit_depth", [-1, 17, 99])
def test_bit_depth_is_checked(tmp_path, bit_depth):
    sensor = omniprof.default_sensor(64, 48)
    image = np.zeros((sensor.camera.height, sensor.camera.width), np.uint16)
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.Extractor(sensor).extract(image, bit_depth=bit_depth)
    assert info.value.key == "bit_depth"
    with omniprof.DatasetWriter(tmp_path / "ds", sensor) as writer:
        with pytest.raises(omniprof.ConfigError) as info:
            writer.write_frame(image, 0, 0, bit_depth=bit_depth)
    assert info.value.key == "bit_depth"


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_pose_at_refuses_non_finite_odometry(bad):
    rows = np.array([[0, 0, 0, 0, 1, 0, 0, 0], [1e9, bad, 0, 0, 1, 0, 0, 0]], dtype=float)
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.pose_at(rows, 500_000_000)
    assert info.value.key == "odometry" and "row 1" in str(info.value)


@pytest.mark.parametrize("settings, key", [
    (lambda: omniprof.MirrorFitSettings(threshold=math.nan), "threshold"),
    (lambda: omniprof.MirrorFitSettings(threshold=-5), "threshold"),
    (lambda: omniprof.MirrorFitSettings(max_rms_residual=-1), "max_rms_residual"),
])
def test_mirror_settings_are_checked(settings, key):
    image = np.zeros((64, 64), np.uint8)
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.fit_mirror(image, settings())
    assert info.value.key == key


def test_inverted_roi_is_refused():
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.TargetEdgeFinder(omniprof.default_sensor(), omniprof.EdgeSettings(roi=(500, 500, 100, 100)))
    assert info.value.key == "roi"
