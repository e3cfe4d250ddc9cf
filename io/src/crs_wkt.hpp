// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Private: a coordinate reference system's OGC WKT (version 1, as LAS 1.4 wants it) from
// its name, through PROJ's EPSG database.
#include <string>

namespace omniprof::detail {

/// "EPSG:25832" (or any CRS name PROJ knows) to WKT 1; throws ConfigError (key "crs") for
/// a name PROJ does not know or that is not a CRS.
std::string crs_wkt(const std::string& crs);

}  // namespace omniprof::detail
