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
