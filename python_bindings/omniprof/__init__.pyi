"""Type stubs for the omniprof extension module (SI units unless a name says pixels)."""
from typing import Any, Callable, Iterable, Optional, overload
import os
import numpy as np
import numpy.typing as npt

__version__: str

class Error(Exception): ...
class ConfigError(Error, ValueError):
    key: str
class IoError(Error, OSError): ...
class FormatError(Error): ...
class DomainError(Error): ...
class DeviceError(Error): ...
class DeviceLostError(DeviceError): ...
class CalibrationError(Error): ...

class CameraGeometry:
    width: int
    height: int
    pixel_size: float
    def __init__(self, **fields: Any) -> None: ...

class ExtractionSettings:
    rays: int
    threshold: float
    r_min: float
    r_max: float
    def __init__(self, **fields: Any) -> None: ...

class SensorConfig:
    camera: CameraGeometry
    magnification: float
    focal_length: float
    center: npt.NDArray[np.float64]
    baseline: float
    fan_start_deg: float
    fan_end_deg: float
    extraction: ExtractionSettings
    mount: npt.NDArray[np.float64]
    @property
    def curvature(self) -> float: ...
    def __init__(self, **fields: Any) -> None: ...
    def validate(self) -> None: ...
    def to_json(self) -> str: ...
    def save(self, path: str | os.PathLike[str]) -> None: ...

def load_sensor(path: str | os.PathLike[str]) -> SensorConfig: ...
def parse_sensor(text: str, source: str = ...) -> SensorConfig: ...
def default_sensor(width: int = 2320, height: int = 1728) -> SensorConfig: ...

class SensorModel:
    def __init__(self, config: SensorConfig) -> None: ...
    config: SensorConfig
    curvature: float
    focal_length: float
    baseline: float
    effective_pixel: float
    singular_radius: float
    @overload
    def range_from_radius(self, r: float) -> float: ...
    @overload
    def range_from_radius(self, r: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def radius_from_range(self, rho: Any) -> Any: ...
    def range_from_pixel_radius(self, r_px: Any) -> Any: ...
    def pixel_radius_from_range(self, rho: Any) -> Any: ...
    def range_derivative(self, r: Any) -> Any: ...
    def range_sigma(self, r_px: Any, sigma_r_px: float) -> Any: ...
    def quantization_range_error(self, r: Any) -> Any: ...
    def quantization_range_error_at_range(self, rho: Any) -> Any: ...
    def quantization_angle_error(self, r: float, theta: float) -> float: ...
    def pixels_to_points(self, uv: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def points_to_pixels(self, points: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def ray_angle(self, i: int) -> float: ...
    def in_fan(self, phi: float) -> bool: ...

class Design:
    curvature: float
    focal_length: float
    baseline: float
    mirror_diameter: float
    mirror_depth: float
    max_range_error: float
    max_angle_error_deg: float
    samples_per_profile: int
    profiles_per_second: Optional[float]
    samples_per_second: Optional[float]
    warnings: list[str]
    def to_dict(self) -> dict[str, Any]: ...

def design(*, max_range: float = 3.0, max_error: float = 0.01, width: int = 2320, height: int = 1728,
           pixel_size: float = 7e-6, magnification: float = 0.75, rays: int = 2048, fan_deg: float = 270.0,
           frame_rate: Optional[float] = None, depth_of_field: Optional[float] = None) -> Design: ...

point_dtype: np.dtype[Any]
"""x, y, z, intensity (float32), ray (int32), frame (uint32), range_sigma (float32, m)."""
peak_dtype: np.dtype[Any]
"""ray, radius [px], intensity, width [px], sum, sigma [px], saturated, ambiguous."""
frame_dtype: np.dtype[Any]
"""index (uint64), timestamp_ns (int64), world_base (4 x 4 float64, T_world_base), points (uint64)."""

class Frame:
    image: npt.NDArray[Any]
    index: int
    device_timestamp_ns: int
    host_timestamp_ns: int
    exposure_us: float
    gain_db: float
    bit_depth: int
    info: dict[str, Any]

class Source:
    sensor: SensorConfig
    def start(self) -> None: ...
    def stop(self) -> None: ...
    def next(self, timeout: float = 1.0) -> Optional[Frame]: ...
    def counters(self) -> dict[str, int]: ...
    exposure_limits: Optional[dict[str, float]]
    def set_exposure(self, exposure_us: float, gain_db: float = 0.0) -> tuple[float, float]: ...
    def __enter__(self) -> "Source": ...
    def __exit__(self, *args: Any) -> None: ...
    def __iter__(self) -> "Source": ...
    def __next__(self) -> Frame: ...

def open(uri: str, options: dict[str, str] = ...) -> Source: ...
open_source = open

class Instrument:
    source: str
    sensor: SensorConfig
    def __init__(self, source: str, *, lasers: list[str] = ..., odometry: Optional[str] = None,
                 sensor: Optional[str | os.PathLike[str]] = None, options: dict[str, str] = ...,
                 odometry_latency_ms: int = 100) -> None: ...
    def capture(self, output: str | os.PathLike[str], *, frames: int = 0, duration: float = 0.0,
                cloud: Optional[str | os.PathLike[str]] = None, overwrite: bool = False, format: str = "raw",
                extract: bool = True, lost_timeout: float = 30.0, exposure: str = "off",
                exposure_target: Optional[float] = None, exposure_range: Optional[tuple[float, float]] = None,
                progress: Optional[Callable[[dict[str, Any]], None]] = None) -> dict[str, Any]: ...
    def stop(self) -> None: ...

class DatasetReader(Source):
    def __init__(self, path: str | os.PathLike[str], sensor: Optional[str | os.PathLike[str] | SensorConfig] = None,
                 odometry: Optional[npt.ArrayLike] = None) -> None: ...
    def __len__(self) -> int: ...
    path: str
    odometry: npt.NDArray[np.float64]
    odometry_records: npt.NDArray[Any]
    def timestamp_ns(self, k: int) -> int: ...
    def read(self, k: int) -> npt.NDArray[Any]: ...

class DatasetWriter:
    def __init__(self, path: str | os.PathLike[str], sensor: SensorConfig, format: str = "png",
                 overwrite: bool = False) -> None: ...
    def write_frame(self, image: npt.NDArray[Any], index: int, timestamp_ns: int, bit_depth: int = 0) -> None: ...
    def write_odometry(self, rows: npt.ArrayLike) -> None: ...
    def close(self) -> None: ...
    frames_written: int
    def __enter__(self) -> "DatasetWriter": ...
    def __exit__(self, *args: Any) -> None: ...

def read_odometry(path: str | os.PathLike[str]) -> npt.NDArray[np.float64]: ...
odometry_dtype: np.dtype[Any]
def process(dataset: str | os.PathLike[str], outputs: list[str | os.PathLike[str]],
            sensor: Optional[str | os.PathLike[str]] = None, max_range_sigma: Optional[float] = None,
            threads: int = 0, organized: bool = False, color: str = "none", crs: str = "",
            refine: bool = False, trajectory: Optional[str | os.PathLike[str]] = None,
            refiner: Optional[RefinerOptions] = None) -> dict[str, Any]: ...
def process_frames(reader: DatasetReader, begin: int, end: int, max_range_sigma: Optional[float] = None,
                   threads: int = 1) -> tuple[npt.NDArray[Any], npt.NDArray[Any], dict[str, Any]]: ...
def process_frames_refined(reader: DatasetReader, max_range_sigma: Optional[float] = None, threads: int = 1,
                           refiner: Optional["RefinerOptions"] = None
                           ) -> tuple[npt.NDArray[Any], npt.NDArray[Any], dict[str, Any], npt.NDArray[Any]]: ...
def split_frames(frames: int, frames_per_task: int) -> list[tuple[int, int]]: ...

class RefinerOptions:
    window_frames: int
    knot_spacing: int
    neighbour_frames: int
    passes: int
    rounds: int
    max_iterations: int
    search_radius: float
    planarity: float
    max_distance: float
    point_sigma: float
    loss_scale: float
    jitter_position: float
    jitter_rotation_deg: float
    drift_position: float
    drift_rotation_deg: float
    lever: float
    degeneracy_ratio: float
    knot_degeneracy_ratio: float
    significance: float
    straight_walls: bool
    threads: int
    def __init__(self, **fields: Any) -> None: ...

class TrajectoryRefiner:
    def __init__(self, base_sensor: npt.ArrayLike, options: RefinerOptions = ...) -> None: ...
    def refine(self, world_base: list[npt.ArrayLike], points: list[npt.ArrayLike],
               timestamps_ns: list[int]) -> tuple[list[npt.NDArray[np.float64]], dict[str, Any]]: ...
class MountCalibrationOptions:
    min_gap: int
    query_stride: int
    search_radius: float
    planarity: float
    max_distance: float
    point_sigma: float
    loss_scale: float
    max_rounds: int
    tolerance: float
    lever: float
    degeneracy_ratio: float
    threads: int
    def __init__(self, **fields: Any) -> None: ...

class MountCalibrator:
    def __init__(self, options: MountCalibrationOptions = ...) -> None: ...
    def calibrate(self, world_base: list[npt.ArrayLike], points: list[npt.ArrayLike],
                  timestamps_ns: list[int], start: npt.ArrayLike) -> dict[str, Any]: ...
def calibrate_mount(dataset: str | os.PathLike[str], output: Optional[str | os.PathLike[str]] = None,
                    sensor: Optional[str | os.PathLike[str]] = None,
                    frames: Optional[tuple[int, int]] = None, point_stride: int = 8, threads: int = 0,
                    options: Optional[MountCalibrationOptions] = None) -> dict[str, Any]: ...
def write_odometry(path: str | os.PathLike[str], rows: npt.ArrayLike) -> None: ...
def pose_at(odometry: npt.ArrayLike, timestamp_ns: int) -> Optional[npt.NDArray[np.float64]]: ...

class Profile:
    peaks: npt.NDArray[Any]
    index: int
    timestamp_ns: int
    exposure_us: float
    gain_db: float
    rays_total: int
    rays_in_fan: int
    rays_with_peak: int
    rays_without_peak: int
    saturated: int
    ambiguous: int
    def __len__(self) -> int: ...

class Reconstructor:
    def __init__(self, sensor: SensorConfig, max_range_sigma: float = ...) -> None: ...
    def to_sensor(self, profile: Profile) -> npt.NDArray[Any]: ...
    def to_world(self, profile: Profile, world_base: npt.ArrayLike = ...) -> npt.NDArray[Any]: ...

class CloudWriter:
    def write(self, points: npt.NDArray[Any]) -> None: ...
    def write_frames(self, points: npt.NDArray[Any], frames: npt.NDArray[Any]) -> None: ...
    def commit(self) -> None: ...
    def discard(self) -> None: ...
    points: int
    def __enter__(self) -> "CloudWriter": ...
    def __exit__(self, *args: Any) -> None: ...

def open_cloud_writer(path: str | os.PathLike[str], sensor: Optional[SensorConfig] = None, organized: bool = False,
                      color: str = "none", crs: str = "") -> CloudWriter: ...
def write_cloud(path: str | os.PathLike[str], points: npt.NDArray[Any]) -> None: ...
def read_cloud(path: str | os.PathLike[str]) -> npt.NDArray[Any]: ...

class ExtractorOptions:
    selection: str
    max_width: int
    noise_sigma: float
    min_separation: int
    background_samples: int
    def __init__(self, **fields: Any) -> None: ...

class Extractor:
    """Radial laser-peak extractor; see help(omniprof.Extractor) for units."""
    def __init__(self, sensor: SensorConfig, options: Optional[ExtractorOptions] = None) -> None: ...
    sensor: SensorConfig
    fan_rays: npt.NDArray[np.int32]
    def extract(self, image: npt.NDArray[Any], index: int = 0, timestamp_ns: int = 0,
                bit_depth: int = 0) -> Profile: ...
    def extract_frame(self, frame: Frame) -> Profile: ...

def design_sweep(*, max_range: float = 3.0, max_error: float = 0.01, width: int = 2320, height: int = 1728,
                 pixel_size: float = 7e-6, magnification: float = 0.75, curvature_steps: int = 361,
                 baseline_steps: int = 331) -> dict[str, Any]: ...

scenes: list[str]

class VirtualSensor:
    def __init__(self, scene: str = "corridor", frames: int = 0, seed: int = 1,
                 config: Optional[dict[str, Any] | str] = None) -> None: ...
    def __len__(self) -> int: ...
    sensor: SensorConfig
    true_sensor: SensorConfig
    bit_depth: int
    def render(self, k: int) -> npt.NDArray[Any]: ...
    def timestamp_ns(self, k: int) -> int: ...
    def base_pose(self, k: int) -> npt.NDArray[np.float64]: ...
    def ray_truth(self, k: int) -> dict[str, npt.NDArray[Any]]: ...
    def odometry(self) -> npt.NDArray[np.float64]: ...
    def truth(self) -> dict[str, Any]: ...
    def scene_truth(self) -> "SceneTruth": ...

def simulate(scene: str = "corridor", frames: int = 0, seed: int = 1,
             config: Optional[dict[str, Any] | str] = None) -> dict[str, Any]: ...

class SceneTruth:
    @staticmethod
    def load(path: str | os.PathLike[str]) -> "SceneTruth": ...
    @staticmethod
    def parse(text: str, source: str = ...) -> "SceneTruth": ...
    scene_type: str
    sensor: SensorConfig
    nominal_sensor: SensorConfig
    def distance(self, points: npt.ArrayLike, frame: Optional[int] = None) -> npt.NDArray[np.float64]: ...

# --- calibration (docs/calibration.md) -------------------------------------------------

class Ellipse:
    """An ellipse in pixels: centre (u, v), full axes, major-axis angle in degrees."""
    center: npt.NDArray[np.float64]
    major: float
    minor: float
    angle_deg: float
    def __init__(self, center: npt.ArrayLike = ..., major: float = 0.0, minor: float = 0.0,
                 angle_deg: float = 0.0) -> None: ...
    @property
    def eccentricity(self) -> float: ...
    def point_at(self, t: float) -> npt.NDArray[np.float64]: ...
    def major_axis_ends(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def distance(self, p: npt.ArrayLike) -> float: ...
    def to_dict(self) -> dict[str, Any]: ...

class EllipseFit:
    ellipse: Ellipse
    rms_residual: float

def fit_ellipse(points: npt.ArrayLike) -> EllipseFit: ...

class MirrorFitSettings:
    threshold: float
    min_boundary: int
    min_axis_fraction: float
    max_rms_residual: float
    border_margin: int
    subpixel: bool
    edge_window: float
    def __init__(self, **fields: Any) -> None: ...

class MirrorFrameFit:
    status: str
    ok: bool
    reason: str
    ellipse: Ellipse
    rms_residual: float
    boundary_points: int

def fit_mirror(image: npt.NDArray[Any], settings: Optional[MirrorFitSettings] = None,
               bit_depth: int = 0) -> MirrorFrameFit: ...

class MirrorCalibration:
    ellipse: Ellipse
    eccentricity: float
    center_std: npt.NDArray[np.float64]
    major_std: float
    minor_std: float
    angle_std_deg: float
    eccentricity_std: float
    rms_residual: float
    frames_used: int
    rejected: list[dict[str, Any]]

class MirrorCalibrator:
    def __init__(self, settings: Optional[MirrorFitSettings] = None) -> None: ...
    def add(self, image: npt.NDArray[Any], index: int, bit_depth: int = 0) -> MirrorFrameFit: ...
    def reject(self, index: int, reason: str) -> None: ...
    def result(self) -> MirrorCalibration: ...

class AlignmentAdvice:
    offset: npt.NDArray[np.float64]
    eccentricity: float
    tilt_deg: float
    tilt_axis_deg: float
    centred: bool
    square: bool
    text: str

def write_mirror_overlay(image: npt.NDArray[Any], rim: Ellipse, png: str | os.PathLike[str],
                         bit_depth: int = 0) -> None: ...
def alignment_advice(ellipse: Ellipse, width: int, height: int, center_px: float = 0.5,
                     eccentricity: float = 0.02) -> AlignmentAdvice: ...

class EdgeSettings:
    method: str
    threshold: float
    roi: tuple[int, int, int, int]
    dilation: int
    min_length: float
    max_width: float
    step: float
    half_width: float
    fan_margin_deg: float
    border_margin: int
    def __init__(self, **fields: Any) -> None: ...

class SegmentObservation:
    frame: int
    ends: npt.NDArray[np.float64]
    sigma: tuple[float, float]
    length: float
    def __init__(self, frame: int, ends: npt.ArrayLike, length: float,
                 sigma: tuple[float, float] = (0.1, 0.1)) -> None: ...

class SegmentEnds:
    ends: npt.NDArray[np.float64]
    sigma: tuple[float, float]
    phi: tuple[float, float]
    plateau: float
    length_px: float
    def observation(self, frame: int, length: float) -> SegmentObservation: ...

class TargetFrameResult:
    segments: list[SegmentEnds]
    rejected: list[str]
    reason: str
    def __len__(self) -> int: ...

class TargetEdgeFinder:
    def __init__(self, sensor: SensorConfig, settings: Optional[EdgeSettings] = None) -> None: ...
    sensor: SensorConfig
    settings: EdgeSettings
    def find(self, image: npt.NDArray[Any], bit_depth: int = 0) -> TargetFrameResult: ...

def find_target_segments(image: npt.NDArray[Any], sensor: SensorConfig, settings: Optional[EdgeSettings] = None,
                         bit_depth: int = 0) -> TargetFrameResult: ...

class TargetObservations:
    segments: list[SegmentObservation]
    rejected: list[dict[str, Any]]
    frames: int
    def __len__(self) -> int: ...

@overload
def observe_target(reader: DatasetReader, finder: TargetEdgeFinder, length: float) -> TargetObservations: ...
@overload
def observe_target(dataset: str | os.PathLike[str], finder: TargetEdgeFinder, length: float) -> TargetObservations: ...

class ParamEstimationSettings:
    estimate_center: bool
    loss_scale: float
    outlier_sigma: float
    min_segments: int
    min_range_ratio: float
    max_relative_sigma: float
    max_iterations: int
    def __init__(self, **fields: Any) -> None: ...

class ParamEstimate:
    """The fields of `omniprof calibrate params --json`; SI units."""
    sensor: SensorConfig
    focal_length: float
    baseline: float
    curvature: float
    focal_length_sigma: float
    baseline_sigma: float
    correlation: float
    center: npt.NDArray[np.float64]
    center_sigma: npt.NDArray[np.float64]
    residual: float
    cost: float
    iterations: int
    frames: int
    frames_used: int
    segments_used: int
    rejected: int
    rejections: list[dict[str, Any]]
    range_min: float
    range_max: float
    start: dict[str, float]
    old_errors: list[dict[str, float]]
    def to_dict(self) -> dict[str, Any]: ...

@overload
def estimate_parameters(initial: SensorConfig, observations: TargetObservations,
                        settings: Optional[ParamEstimationSettings] = None) -> ParamEstimate: ...
@overload
def estimate_parameters(initial: SensorConfig, segments: Iterable[SegmentObservation],
                        settings: Optional[ParamEstimationSettings] = None) -> ParamEstimate: ...
def predicted_length_sigma(sensor: SensorConfig, segment: SegmentObservation) -> float: ...
def range_error(truth: SensorConfig, other: SensorConfig, rho: float) -> float: ...

board_sample_dtype: np.dtype[Any]
"""frame (uint64), side, sigma, distance (m), direction_deg."""

class BoardMeasurement:
    """The fields of `omniprof measure board --json`; SI units."""
    nominal: float
    frames: int
    measured: int
    mean: float
    std: float
    mean_error: float
    samples: npt.NDArray[Any]
    directions: list[dict[str, Any]]
    rejected: int
    rejections: list[dict[str, Any]]

@overload
def measure_board(sensor: SensorConfig, observations: TargetObservations, nominal: float = 0.31,
                  direction_tolerance: float = 3.0) -> BoardMeasurement: ...
@overload
def measure_board(sensor: SensorConfig, segments: Iterable[SegmentObservation], nominal: float = 0.31,
                  direction_tolerance: float = 3.0) -> BoardMeasurement: ...
