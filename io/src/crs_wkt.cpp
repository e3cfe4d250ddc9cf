// SPDX-License-Identifier: BSD-3-Clause
#include "crs_wkt.hpp"

#include <proj.h>

#include <memory>

#include "omniprof/core/errors.hpp"

namespace omniprof::detail {

std::string crs_wkt(const std::string& crs) {
  const std::unique_ptr<PJ_CONTEXT, decltype(&proj_context_destroy)> context(proj_context_create(),
                                                                             proj_context_destroy);
  if (!context) throw Error("PROJ: cannot create a context");
  proj_log_level(context.get(), PJ_LOG_NONE);  // the error is ours to report
  const std::unique_ptr<PJ, decltype(&proj_destroy)> object(proj_create(context.get(), crs.c_str()),
                                                            proj_destroy);
  if (!object || proj_is_crs(object.get()) == 0) {
    throw ConfigError("crs",
                      "'" + crs + "' is not a coordinate reference system PROJ knows (e.g. EPSG:25832)");
  }
  const char* wkt = proj_as_wkt(context.get(), object.get(), PJ_WKT1_GDAL, nullptr);
  if (wkt == nullptr) throw ConfigError("crs", "'" + crs + "' has no WKT 1 form");
  return wkt;
}

}  // namespace omniprof::detail
