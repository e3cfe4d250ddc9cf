// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// PNG overlays that show the operator what calibration found on a frame.
#include <filesystem>

#include "omniprof/calibration/ellipse.hpp"
#include "omniprof/core/frame.hpp"

namespace omniprof {

/// The frame with the fitted rim (green), its centre (red cross) and the image centre
/// (blue cross); written atomically. Throws IoError.
void write_mirror_overlay(const FrameView& frame, const Ellipse& rim, const std::filesystem::path& png);

}  // namespace omniprof
