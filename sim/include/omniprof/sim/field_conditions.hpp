// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Field conditions of the virtual sensor (docs/simulation.md, "Field conditions"): what a
// real camera behind the mirror sees in tunnels, pipes and corridors. Every one is off by
// default; the `field` preset (apply_conditions_preset, `--conditions field`) turns them
// all on together.
// Levels are on the 8-bit scale, like the rest of RenderSettings.
namespace omniprof {

/// Multiplicative grain along the line, correlated over `correlation` pixels of arc.
struct SpeckleSettings {
  double contrast = 0;     ///< standard deviation of the grain factor (0: off)
  double correlation = 3;  ///< pixels of arc between independent grains
};

/// A daylight gradient over the mirror image and soft lamp patches that move with the drive.
struct AmbientLightSettings {
  double gradient = 0;             ///< grey levels added across the mirror's diameter (0: off)
  double gradient_angle_deg = 30;  ///< direction in which it rises
  double lamp_level = 0;           ///< lamp patch brightness above the background (0: no lamps)
  double lamp_radius = 60;         ///< pixels
  double lamp_edge = 20;           ///< 1-sigma softness of the patch's edge, pixels
  double lamp_spacing = 2.0;       ///< metres between lamps along the drive
  double lamp_phi_deg = 90;        ///< image direction in which the lamps pass
};

/// Multipath off shiny walls: a weaker copy of the line offset radially over part of the
/// fan, and short specular glints near the line.
struct ReflectionSettings {
  double ghost_level = 0;       ///< copy's peak as a fraction of line_peak (0: off)
  double ghost_offset = 24;     ///< pixels, radially outwards
  double ghost_start_deg = 40;  ///< fan angles phi it spans
  double ghost_end_deg = 120;
  int glints = 0;            ///< per frame
  double glint_level = 230;  ///< peak grey level of a glint
};

/// Dark (weak line) and white (saturating) stretches of wall passing along the drive.
struct ReflectivitySettings {
  double dark = 1;      ///< line factor on a dark stretch (1: off)
  double bright = 1;    ///< line factor on a white stretch (1: off)
  double period = 1.0;  ///< metres of drive from one dark stretch to the next
  double length = 0.2;  ///< metres each stretch lasts
};

/// Pixels stuck bright (hot) or dark (dead), the same in every frame of a seed.
struct DefectSettings {
  double hot_fraction = 0;
  double dead_fraction = 0;
};

struct FieldConditions {
  SpeckleSettings speckle;
  AmbientLightSettings ambient_light;
  ReflectionSettings reflections;
  ReflectivitySettings reflectivity;
  double motion_blur = 0;  ///< pixels of arc the line moves during one exposure (0: off)
  DefectSettings defects;
};

}  // namespace omniprof
