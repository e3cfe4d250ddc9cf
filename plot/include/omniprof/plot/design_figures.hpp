// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The paper's Figure 5 (error map over trial a, b) and Figure 6a (angular error
// against theta) drawn from a DesignSweep.
#include <filesystem>

#include "omniprof/core/design_sweep.hpp"
#include "omniprof/plot/plot.hpp"

namespace omniprof {

/// Figure 5: the maximum range error at d_MAX over (a, b), the specification's
/// contour, the not-visible region and the design point. An empty style.title gets
/// one describing the specification.
RgbImage render_error_map(const DesignSweep& sweep, FigureStyle style = {});

/// Figure 6a: the angular error at d_MAX against theta over 0..360 degrees.
RgbImage render_angle_error(const DesignSweep& sweep, FigureStyle style = {});

struct DesignFigureFiles {
  std::filesystem::path error_map;    ///< DIR/error_map.png
  std::filesystem::path angle_error;  ///< DIR/angle_error.png
};

/// Creates `dir` if needed and writes both PNGs atomically; throws IoError.
DesignFigureFiles write_design_figures(const DesignSweep& sweep, const std::filesystem::path& dir);

}  // namespace omniprof
