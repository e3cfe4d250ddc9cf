// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The capture config file: a sensor file (docs/formats.md, JSON or YAML) with an extra
// "acquisition" object whose entries are source options (docs/capture.md), so one file
// describes both the instrument and how to acquire from it.
#include <filesystem>
#include <memory>
#include <string>

#include "omniprof/core/frame_source.hpp"

namespace omniprof {

/// The "acquisition" object of `config` as source options (values as text); empty when the
/// file has none. IoError when unreadable, FormatError when not JSON/YAML, ConfigError
/// naming the key for a value that is not a string, number or boolean.
SourceOptions load_acquisition_options(const std::filesystem::path& config);

/// The source of a capture: `uri` opened with the "acquisition" options of `config` (none
/// when `config` is empty; an aravis: camera also takes its sensor keys from the same file),
/// `overrides` over those, and the URI's own query over both.
std::unique_ptr<FrameSource> open_capture_source(const std::string& uri, const std::filesystem::path& config,
                                                 const SourceOptions& overrides = {});

}  // namespace omniprof
