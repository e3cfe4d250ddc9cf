// SPDX-License-Identifier: BSD-3-Clause
#pragma once
#include <string>

#include "omniprof/sim/virtual_sensor.hpp"

namespace omniprof::sim {

/// Serialises the truth of every frame of a simulation (the truth.json format).
std::string truth_document(const VirtualSensor& sensor);

}  // namespace omniprof::sim
