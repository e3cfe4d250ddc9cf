// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The simulator's scenes and the robot's drive, built from a SimulationConfig.
#include <Eigen/Geometry>

#include "omniprof/sim/scene.hpp"
#include "omniprof/sim/simulation_config.hpp"

namespace omniprof::sim {

/// Corridor (rectangular section) along +x, world frame, floor at z = 0. The laser
/// plane sweeps [scan_x, scan_x + scan_length]; the walls reach 5 m beyond, the objects
/// sit inside the swept stretch.
Scene corridor_scene(const SimulationConfig& config, double scan_x, double scan_length);
/// The L corridor (LCorridorSettings) in the world frame, floor at z = 0: the first leg
/// along +x from 5 m behind the start, the corner's centre-line crossing at
/// (first_leg, 0), the second leg along +y to 5 m beyond its end.
Scene lcorridor_scene(const SimulationConfig& config);
/// Pipe (circular section) along +x, as the corridor.
Scene pipe_scene(const SimulationConfig& config, double scan_x, double scan_length);
/// The board at a distance and direction, in the sensor frame.
Scene board_scene(const SimulationConfig& config, double distance, double alpha_deg);
/// The laths moved `shift` metres outwards, in the sensor frame.
Scene strips_scene(const SimulationConfig& config, double shift);

/// T_base_sensor of the drive: sensor Z along the driving direction (+x), sensor Y up,
/// so the laser plane is a cross-section and the fan's gap faces the floor.
Eigen::Isometry3d drive_mount(const DriveSettings& drive);
/// True T_world_base at `seconds` after the first frame.
Eigen::Isometry3d drive_pose(const DriveSettings& drive, double seconds);
/// True T_world_base of the L corridor's drive (no wander): straight along +x, a
/// quarter circle of `turn_radius` to the left, straight along +y.
Eigen::Isometry3d lcorridor_pose(const SimulationConfig& config, double seconds);
/// The drive of the configured scene: lcorridor_pose or drive_pose.
Eigen::Isometry3d path_pose(const SimulationConfig& config, double seconds);

}  // namespace omniprof::sim
