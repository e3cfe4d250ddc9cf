// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Everything that defines a simulated acquisition: the scene and its parameters,
// the true and the nominal sensor, the photometry of the rendered frames.
// Grey levels are given on the 8-bit scale and scaled to the output bit depth.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "omniprof/core/sensor_config.hpp"
#include "omniprof/sim/exposure_response.hpp"
#include "omniprof/sim/field_conditions.hpp"

namespace omniprof {

/// How frames look. Levels in grey levels of an 8-bit image (scaled by (2^bits - 1) / 255).
struct RenderSettings {
  int bit_depth = 8;         ///< 8, 12 or 16
  double line_sigma = 1.5;   ///< radial 1-sigma of the laser line at best focus, pixels
  double line_peak = 200;    ///< line peak above the background
  double ambient = 6;        ///< background inside the mirror
  double outside_level = 2;  ///< beyond the mirror rim
  double read_noise = 0.8;   ///< 1-sigma Gaussian read noise
  double lens_radius = 40;   ///< lens self-reflection disk at the centre, pixels (0: none)
  double lens_level = 30;    ///< its grey level
  double rim_radius = 0;     ///< mirror rim, pixels from the centre; 0: the sensor's extraction.r_max
  double edge_blur = 0.7;    ///< 1-sigma blur of the rim and lens edges, pixels
  double focus_radius = 0;   ///< image radius of best focus, pixels (with defocus_rate)
  double defocus_rate = 0;   ///< extra line sigma per pixel of |r - focus_radius| (0: no defocus)
  /// Hide laser points whose line of sight to the mirror is blocked by another surface.
  /// Off by default: an object on a wall then hides 2-3 % of the rays of the frames
  /// just before the laser reaches it.
  bool occlusion = false;
  FieldConditions conditions;  ///< all off by default (docs/simulation.md)
};

/// The robot's drive through corridor and pipe: along +x at constant speed with a
/// sinusoidal lateral wander whose tangent sets the yaw.
struct DriveSettings {
  double speed = 0.4;              ///< m/s
  double frame_spacing = 0.005;    ///< metres between frames (paper Section 3.4)
  double wander_amplitude = 0.04;  ///< lateral, metres
  double wander_wavelength = 4.0;  ///< metres
  double odometry_rate = 100;      ///< odometry samples per second
  double start_x = 0;              ///< base x at the first frame
  double sensor_height = 1.0;      ///< mirror vertex above the floor, metres
  double sensor_forward = 0.8;     ///< mirror vertex ahead of the base origin, metres
};

struct CorridorSettings {
  double width = 2.0;   ///< metres, walls at y = +-width/2
  double height = 2.5;  ///< metres, floor z = 0, ceiling z = height
  bool objects = true;  ///< two boxes and a pipe on the walls (paper Figure 14)
};

/// The L-shaped corridor: a first leg along +x, a quarter turn to the left and a
/// second leg along +y, with pillars standing on the walls (structure along the track).
struct LCorridorSettings {
  double width = 2.0;           ///< metres
  double height = 2.5;          ///< metres
  double first_leg = 6.0;       ///< start of the drive to the corner (centre lines' crossing), metres
  double second_leg = 6.0;      ///< corner to the end of the drive, metres
  double turn_radius = 1.0;     ///< of the base's path through the corner, metres
  double pillar_spacing = 2.0;  ///< along each wall, metres (0: no pillars)
  double pillar_width = 0.3;    ///< along the wall, metres
  double pillar_depth = 0.1;    ///< standing off the wall, metres
};

/// How odometry.csv departs from the true trajectory (all zero: exact odometry).
/// Dead reckoning of the true increments with a scale error, a heading-rate bias, a
/// heading random walk and occasional slips, plus white jitter on each sample.
struct OdometryErrorSettings {
  double scale = 0;                   ///< relative error of the distance travelled (0.01: 1 %)
  double heading_bias_deg_per_m = 0;  ///< yaw drift per metre travelled
  double heading_walk_deg = 0;        ///< yaw random walk, degrees per sqrt(metre)
  double jitter_position = 0;         ///< per-sample 1-sigma on x, y, z of the base, metres
  double jitter_rotation_deg = 0;     ///< per-sample 1-sigma on roll, pitch, yaw, degrees
  double slip_rate = 0;               ///< slips per metre travelled (Poisson)
  double slip_length = 0.02;          ///< distance a slip adds to the odometry, metres
  std::uint64_t seed = 1;

  bool active() const {
    return scale != 0 || heading_bias_deg_per_m != 0 || heading_walk_deg != 0 || jitter_position != 0 ||
           jitter_rotation_deg != 0 || slip_rate != 0;
  }
};

struct PipeSettings {
  double radius = 0.5;                       ///< metres
  Eigen::Vector2d axis_offset{0.03, -0.02};  ///< pipe axis (y, z) relative to the sensor's path
};

/// Paper Section 3.3: a square board moved along directions alpha in the laser plane.
struct BoardSettings {
  double side = 0.310;
  std::vector<double> distances;   ///< from the laser origin to the board centre, metres
  std::vector<double> alphas_deg;  ///< directions (phi) in the laser plane
  double tilt_deg = 0;             ///< board normal turned from the direction, in the laser plane
  double offset = 0;               ///< board centre off the laser plane (along sensor Z), metres
};

struct Lath {
  double distance = 1.0;  ///< laser origin to the lath's front face, metres
  double phi_deg = 0;     ///< direction in the laser plane
};

/// Paper Section 3.2: laths of known thickness across the laser plane.
struct StripsSettings {
  double thickness = 0.045;  ///< the lit face's width, metres
  double depth = 0.020;      ///< lath depth (radially), metres
  double length = 0.8;       ///< along sensor Z, metres
  std::vector<Lath> laths;
  int positions = 5;  ///< frame k moves the structure by (k % positions) * step
  double step = 0.1;  ///< metres, radially
};

/// An ambient-lit mirror seen by the camera (no laser), for mirror-centre calibration.
struct MirrorSettings {
  Eigen::Vector2d center_offset{3.7, -2.3};  ///< rim ellipse centre from the sensor's centre, pixels
  double radius = 840;                       ///< rim semi-major axis, pixels
  double tilt_deg = 1.5;                     ///< minor axis = radius * cos(tilt)
  double angle_deg = 30;                     ///< major-axis direction, degrees from +u towards +v
  double level = 120;                        ///< mirror brightness (8-bit scale)
};

struct SimulationConfig {
  std::string scene = "corridor";  ///< corridor, lcorridor, pipe, board, strips, mirror
  std::uint64_t seed = 1;
  int frames = 0;         ///< 0: the scene's own count
  double frame_rate = 0;  ///< frames/s of the timestamps; 0: drive speed / spacing, else 25
  SensorConfig sensor;    ///< nominal: written to sensor.json
  SensorConfig truth;     ///< true: used for rendering, written to truth.json
  RenderSettings render;
  DriveSettings drive;
  OdometryErrorSettings odometry_error;
  CorridorSettings corridor;
  LCorridorSettings lcorridor;
  PipeSettings pipe;
  BoardSettings board;
  StripsSettings strips;
  MirrorSettings mirror;
  ExposureResponse exposure;
};

/// The scene names the simulator knows.
const std::vector<std::string>& simulation_scenes();

/// Defaults of a scene (ConfigError "scene" for an unknown one). Board and strips
/// render with the paper's calibrated F = 5.166 mm, b = 702.12 mm (Table 5) while
/// their sensor.json carries the design values (Table 4), as in the paper's calibration;
/// the other scenes render with their nominal sensor.
SimulationConfig default_simulation_config(const std::string& scene);

/// Overrides `config` with the keys of a JSON document (docs/simulation.md);
/// `source` names it in errors. A "scene" key restarts from that scene's defaults.
void apply_simulation_json(SimulationConfig& config, const std::string& json_text, const std::string& source);

/// The same from a JSON or YAML scene file (size and depth capped).
void apply_simulation_file(SimulationConfig& config, const std::string& json_path);

/// Loads a JSON scene file onto the defaults of the scene it names (or `scene`).
SimulationConfig load_simulation_config(const std::string& scene, const std::string& json_path);

/// Applies a conditions preset: "clean" (leaves `config` as it is) or "field" (every field
/// condition on, with the read noise and defocus of a field camera); ConfigError
/// "conditions" otherwise.
void apply_conditions_preset(SimulationConfig& config, const std::string& name);

/// Validates; throws ConfigError naming the key.
void validate(const SimulationConfig& config);

/// The frame count after defaults.
int simulation_frame_count(const SimulationConfig& config);

}  // namespace omniprof
