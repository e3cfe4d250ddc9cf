# SPDX-License-Identifier: BSD-3-Clause
import json

import numpy as np
import pytest

import omniprof


def test_default_sensor_is_the_paper_design():
    c = omniprof.default_sensor()
    assert c.camera.width == 2320 and c.camera.height == 1728
    assert c.curvature == pytest.approx(48.22)
    assert np.allclose(c.center, [1159.5, 863.5])
    assert np.allclose(c.mount, np.eye(4))


def test_save_load_round_trip(tmp_path):
    c = omniprof.default_sensor(640, 480)
    c.baseline = 0.7
    path = tmp_path / "sensor.json"
    c.save(path)
    back = omniprof.load_sensor(str(path))
    assert back.baseline == pytest.approx(0.7)
    assert json.loads(back.to_json())["camera"]["width"] == 640


def test_config_error_names_the_key():
    text = omniprof.default_sensor().to_json().replace('"baseline": 0.7569', '"baseline": -1')
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.parse_sensor(text, "mine.json")
    assert info.value.key == "laser.baseline"
    assert "mine.json" in str(info.value)
    assert isinstance(info.value, ValueError) and isinstance(info.value, omniprof.Error)


def test_missing_file_is_io_error(tmp_path):
    with pytest.raises(omniprof.IoError):
        omniprof.load_sensor(tmp_path / "nope.json")
    with pytest.raises(OSError):
        omniprof.load_sensor(tmp_path / "nope.json")


def test_vectorised_model_matches_scalar():
    m = omniprof.SensorModel(omniprof.default_sensor())
    r_px = np.linspace(0, 1000, 101)
    rho = m.range_from_pixel_radius(r_px)
    assert rho.shape == r_px.shape
    for a, b in zip(r_px[::10], rho[::10]):
        if np.isfinite(b):
            assert m.range_from_pixel_radius(float(a)) == pytest.approx(b, rel=1e-15)
    # Past the singularity: NaN in arrays, DomainError for scalars.
    singular_px = m.singular_radius / m.effective_pixel
    assert np.isnan(m.range_from_pixel_radius(np.array([singular_px + 1.0])))[0]
    with pytest.raises(omniprof.DomainError):
        m.range_from_pixel_radius(singular_px + 1.0)
    back = m.pixel_radius_from_range(rho[np.isfinite(rho)])
    assert np.allclose(back, r_px[np.isfinite(rho)], rtol=1e-12, atol=1e-9)
    # Any shape works.
    grid = m.range_from_radius(np.full((3, 4), 1e-3))
    assert grid.shape == (3, 4)


def test_pixels_to_points_and_back():
    m = omniprof.SensorModel(omniprof.default_sensor())
    uv = np.array([[1159.5 + 300, 863.5], [1159.5, 863.5 + 500], [900.0, 700.0]])
    pts = m.pixels_to_points(uv)
    assert pts.shape == (3, 3)
    assert np.allclose(pts[:, 2], -m.baseline)
    assert pts[1, 1] > 0 and abs(pts[1, 0]) < 1e-12  # phi grows from +u towards +v
    assert np.allclose(m.points_to_pixels(pts), uv, atol=1e-8)
    with pytest.raises(ValueError):
        m.pixels_to_points(np.zeros((4, 3)))


def test_uncertainty():
    m = omniprof.SensorModel(omniprof.default_sensor())
    assert m.quantization_range_error_at_range(3.0) == pytest.approx(0.010, abs=2e-5)
    sig = m.range_sigma(np.array([500.0, 800.0]), 0.05)
    assert sig[1] > sig[0] > 0


def test_design_reproduces_table_4():
    d = omniprof.design(frame_rate=25)
    assert d.curvature == pytest.approx(48.22, abs=0.01)
    assert d.baseline == pytest.approx(0.7569, abs=2e-4)
    assert d.to_dict()["samples_per_second"] == 25 * 1536
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.design(max_error=1e-5)
    assert info.value.key == "max-error"


def test_geometry_and_extraction_settings_are_editable_in_place():
    c = omniprof.default_sensor(640, 480)
    assert (c.camera.width, c.camera.height, c.camera.pixel_size) == (640, 480, 7e-6)
    c.camera.pixel_size = 5e-6
    c.extraction.rays = 1024
    c.extraction.threshold = 30
    c.extraction.r_min, c.extraction.r_max = 20.0, 200.0
    c.fan_start_deg, c.fan_end_deg = -30.0, 210.0
    c.validate()
    back = json.loads(c.to_json())
    assert back["camera"]["pixel_size"] == 5e-6 and back["extraction"]["rays"] == 1024
    assert back["extraction"]["r_min"] == 20.0 and back["laser"]["fan"] == [-30.0, 210.0]
    geometry = omniprof.CameraGeometry()
    geometry.width, geometry.height, geometry.pixel_size = 320, 240, 1e-5
    c.camera = geometry
    settings = omniprof.ExtractionSettings()
    settings.rays, settings.threshold, settings.r_min, settings.r_max = 512, 20.0, 10.0, 110.0
    c.extraction = settings
    c.center = (159.5, 119.5)
    c.validate()
    c.extraction.r_max = 5.0  # below r_min
    with pytest.raises(omniprof.ConfigError) as info:
        c.validate()
    assert "r_max" in info.value.key or "r_min" in info.value.key


def test_returned_sensors_are_copies():
    vs = omniprof.VirtualSensor("board", frames=1)
    s = vs.sensor
    s.baseline = 1.0
    assert vs.sensor.baseline != 1.0  # the virtual sensor's own file is untouched
    model = omniprof.SensorModel(vs.sensor)
    cfg = model.config
    cfg.focal_length = 1.0
    assert model.config.focal_length == vs.sensor.focal_length
    import copy
    c = omniprof.default_sensor()
    d = copy.deepcopy(c)
    d.baseline = 2.0
    assert copy.copy(c).baseline == c.baseline != d.baseline


def test_the_rest_of_the_model():
    m = omniprof.SensorModel(omniprof.default_sensor())
    assert m.config.camera.width == 2320 and m.focal_length == pytest.approx(1 / (4 * m.curvature))
    assert m.baseline == pytest.approx(0.7569)
    r = np.array([1e-4, 5e-4, 1e-3, 2e-3])
    rho = m.range_from_radius(r)
    assert np.allclose(m.radius_from_range(rho), r, rtol=1e-12)
    h = 1e-9
    numeric = (m.range_from_radius(r + h) - m.range_from_radius(r - h)) / (2 * h)
    assert np.allclose(m.range_derivative(r), numeric, rtol=1e-5)
    # Eq. 11 is half a pixel diagonal's worth of range, to first order.
    q = m.quantization_range_error(r)
    assert np.allclose(q, m.range_derivative(r) * m.effective_pixel * np.sqrt(2) / 2, rtol=0.01)
    assert m.quantization_angle_error(1e-3, 0.3) > 0
    assert m.ray_angle(512) == pytest.approx(np.pi / 2)
    assert m.in_fan(0.0) and not m.in_fan(np.radians(260))
    # (N, 2) input as a strided view gives the same points as a contiguous copy.
    uv = np.array([[1459.5, 863.5, 0], [1159.5, 1363.5, 0], [900.0, 700.0, 0]])[:, :2]
    assert not uv.flags.c_contiguous
    assert np.array_equal(m.pixels_to_points(uv), m.pixels_to_points(np.ascontiguousarray(uv)))


def test_design_fields_and_sweep_arrays():
    d = omniprof.design(frame_rate=25, depth_of_field=0.002)
    assert d.focal_length == pytest.approx(1 / (4 * d.curvature))
    assert d.mirror_diameter > 0 and 0 < d.mirror_depth < d.mirror_diameter
    assert d.max_range_error == pytest.approx(0.01, rel=0.01)
    assert 0 < d.max_angle_error_deg < 1
    assert d.samples_per_profile == 1536 and d.profiles_per_second == 25
    assert d.samples_per_second == 25 * 1536
    assert isinstance(d.warnings, list) and all(isinstance(w, str) for w in d.warnings)
    assert set(d.to_dict()) >= {"curvature", "baseline", "mirror_diameter", "warnings"}
    sw = omniprof.design_sweep(curvature_steps=41, baseline_steps=31)
    assert sw["curvature"].shape == (41,) and sw["baseline"].shape == (31,)
    grid = sw["max_range_error"]
    assert grid.shape == (31, 41) and np.isnan(grid).any() and np.isfinite(grid).any()
    assert np.nanmin(grid) < 0.01 < np.nanmax(grid)
    assert sw["theta_deg"].shape == sw["angle_error_deg"].shape
    assert isinstance(sw["design"], omniprof.Design)


def test_typo_inside_a_section_is_named_with_a_suggestion():
    doc = json.loads(omniprof.default_sensor().to_json())
    doc["extraction"]["treshold"] = doc["extraction"].pop("threshold")
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.parse_sensor(json.dumps(doc), "mine.json")
    assert info.value.key == "extraction.treshold"
    assert "did you mean 'extraction.threshold'?" in str(info.value)


def test_top_level_near_miss_is_an_error_other_sections_are_ignored():
    doc = json.loads(omniprof.default_sensor().to_json())
    doc["other_tool"] = {"anything": 1}
    omniprof.parse_sensor(json.dumps(doc))
    doc["extration"] = {}
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.parse_sensor(json.dumps(doc))
    assert info.value.key == "extration"


def test_unsupported_format_names_the_supported_one():
    doc = json.loads(omniprof.default_sensor().to_json())
    doc["format"] = "omniprof-sensor/99"
    with pytest.raises(omniprof.ConfigError, match="omniprof-sensor/1") as info:
        omniprof.parse_sensor(json.dumps(doc))
    assert info.value.key == "format"


def test_scaled_or_nan_mount_is_refused_and_never_saved(tmp_path):
    c = omniprof.default_sensor(640, 480)
    c.mount = np.diag([2.0, 2.0, 2.0, 1.0])
    with pytest.raises(omniprof.ConfigError) as info:
        c.validate()
    assert info.value.key == "mount.rotation"
    with pytest.raises(omniprof.ConfigError):
        c.save(tmp_path / "sensor.json")
    assert not (tmp_path / "sensor.json").exists()
    m = np.eye(4)
    m[0, 3] = np.nan
    c.mount = m
    with pytest.raises(omniprof.ConfigError) as info:
        c.validate()
    assert info.value.key == "mount.translation"


def test_yaml_alias_bomb_fails_fast(tmp_path):
    lines = ["a0: &a0 [1, 1]"]
    lines += [f"a{i}: &a{i} [*a{i - 1}, *a{i - 1}]" for i in range(1, 41)]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(omniprof.Error, match="alias"):
        omniprof.load_sensor(path)


def test_unknown_uri_options_are_named(tmp_path):
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.open("sim:corridor?speeed=1")
    assert info.value.key == "speeed"
    c = omniprof.default_sensor(320, 240)
    with omniprof.DatasetWriter(tmp_path / "ds", c) as w:
        w.write_frame(np.zeros((240, 320), dtype=np.uint8), index=0, timestamp_ns=0)
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.open("replay:" + str(tmp_path / "ds") + "?bogus=1")
    assert info.value.key == "bogus"


def test_scene_config_key_is_named_once():
    with pytest.raises(omniprof.ConfigError) as info:
        omniprof.VirtualSensor("corridor", config={"rendr": {}})
    assert info.value.key == "rendr"
    assert str(info.value).count("rendr") == 1
