// SPDX-License-Identifier: BSD-3-Clause
// Calibration (paper Section 3.2): the mirror centre, target segment ends, F and b by
// Ceres, and the board measurement. The long calls run with the GIL released.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <set>

#include "bindings.hpp"
#include "keyword_init.hpp"
#include "numpy_util.hpp"
#include "omniprof/calibration/board_measurement.hpp"
#include "omniprof/calibration/calibration_report.hpp"
#include "omniprof/calibration/ellipse.hpp"
#include "omniprof/calibration/mirror_center.hpp"
#include "omniprof/calibration/overlay.hpp"
#include "omniprof/calibration/param_estimation.hpp"
#include "omniprof/calibration/target_edges.hpp"
#include "omniprof/calibration/target_observations.hpp"

namespace omniprof::python {
namespace {

py::list rejections_list(const std::vector<FrameRejection>& rejected) {
  py::list out;
  for (const auto& r : rejected)
    out.append(py::dict(py::arg("frame") = r.frame, py::arg("reason") = r.reason));
  return out;
}

// The shared JSON reports (calibration_report.hpp) as Python objects.
py::object json_object(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

const char* status_name(MirrorFitStatus s) {
  switch (s) {
    case MirrorFitStatus::Ok:
      return "ok";
    case MirrorFitStatus::NoMirror:
      return "no_mirror";
    case MirrorFitStatus::BoundaryTooShort:
      return "boundary_too_short";
    case MirrorFitStatus::TouchesBorder:
      return "touches_border";
    case MirrorFitStatus::PoorFit:
      return "poor_fit";
    case MirrorFitStatus::TooSmall:
      return "too_small";
  }
  return "unknown";
}

// Two rows of (u, v): the (2, 2) form of a segment's ends.
py::array_t<double> ends_array(const Eigen::Vector2d (&ends)[2]) {
  py::array_t<double> out({2, 2});
  auto w = out.mutable_unchecked<2>();
  for (py::ssize_t e = 0; e < 2; ++e) {
    w(e, 0) = ends[e].x();
    w(e, 1) = ends[e].y();
  }
  return out;
}

void set_ends(Eigen::Vector2d (&ends)[2], const py::object& value) {
  const DoubleArray a = require_rows(value, 2, "ends");
  if (a.shape(0) != 2) throw py::value_error("ends: expected shape (2, 2), two rows of (u, v) pixels");
  auto r = a.unchecked<2>();
  for (py::ssize_t e = 0; e < 2; ++e) ends[e] = {r(e, 0), r(e, 1)};
}

// No settings: the defaults with the sensor file's threshold, as the CLI's target options.
EdgeSettings edge_settings_for(const SensorConfig& sensor, const std::optional<EdgeSettings>& settings) {
  if (settings) return *settings;
  EdgeSettings s;
  s.threshold = sensor.extraction.threshold;
  return s;
}

std::vector<SegmentObservation> segments_from(const py::iterable& segments) {
  std::vector<SegmentObservation> out;
  for (const auto& s : segments) {
    if (!py::isinstance<SegmentObservation>(s)) {
      throw py::type_error("segments: expected SegmentObservation items, got " +
                           py::str(py::type::of(s).attr("__name__")).cast<std::string>());
    }
    out.push_back(s.cast<SegmentObservation>());
  }
  return out;
}

CalibrationReport calibrate(const SensorConfig& initial, const std::vector<SegmentObservation>& segments,
                            std::size_t frames, std::vector<FrameRejection> rejected,
                            const ParamEstimationSettings& s) {
  py::gil_scoped_release release;
  return calibrate_parameters(initial, segments, frames, std::move(rejected), s);
}

py::list old_errors_list(const ParamEstimate& e) {
  py::list out;
  for (const auto& r : e.old_errors)
    out.append(py::dict(py::arg("range") = r.range, py::arg("error") = r.error));
  return out;
}

/// measure_board() with the frames looked at and every rejection, as `omniprof measure board` reports it.
struct Board {
  BoardMeasurement m;
  std::size_t frames = 0;
  std::vector<FrameRejection> rejected;
};

Board measure(const SensorConfig& sensor, const std::vector<SegmentObservation>& segments, std::size_t frames,
              std::vector<FrameRejection> rejected, double nominal, double direction_tolerance) {
  BoardMeasurementSettings s;
  s.nominal = nominal;
  s.direction_tolerance = direction_tolerance;
  Board b;
  {
    py::gil_scoped_release release;
    b.m = measure_board(sensor, segments, s);
  }
  b.frames = frames;
  b.rejected = std::move(rejected);
  b.rejected.insert(b.rejected.end(), b.m.rejected.begin(), b.m.rejected.end());
  return b;
}

std::size_t distinct_frames(const std::vector<SegmentObservation>& segments) {
  std::set<std::uint64_t> frames;
  for (const auto& s : segments) frames.insert(s.frame);
  return frames.size();
}

// Ellipse, EllipseFit and fit_ellipse().
void bind_ellipse(py::module_& m) {
  py::class_<Ellipse>(m, "Ellipse", R"(An ellipse in image coordinates (pixels).

center (u, v); major and minor are the full axis lengths; angle_deg is the major axis'
direction from +u towards +v, in [0, 180).)")
      .def(py::init([](const Eigen::Vector2d& center, double major, double minor, double angle_deg) {
             return Ellipse{center, major, minor, angle_deg};
           }),
           py::arg("center") = Eigen::Vector2d(0, 0), py::arg("major") = 0.0, py::arg("minor") = 0.0,
           py::arg("angle_deg") = 0.0)
      .def_readwrite("center", &Ellipse::center, "(u, v), pixels")
      .def_readwrite("major", &Ellipse::major, "full major axis, pixels")
      .def_readwrite("minor", &Ellipse::minor, "full minor axis, pixels")
      .def_readwrite("angle_deg", &Ellipse::angle_deg, "major axis direction, degrees from +u towards +v")
      .def_property_readonly("eccentricity", &Ellipse::eccentricity,
                             "sqrt(1 - (minor/major)^2): the sine of the rim's tilt against the image plane")
      .def("point_at", &Ellipse::point_at, py::arg("t"), "The point (u, v) at parameter t (radians).")
      .def("major_axis_ends", &Ellipse::major_axis_ends, "The two ends of the major axis, (u, v) each.")
      .def("distance", &Ellipse::distance, py::arg("p"),
           "Signed first-order distance (pixels) of (u, v) from the curve; negative inside.")
      .def(
          "to_dict", [](const Ellipse& e) { return json_object(ellipse_json(e)); },
          "{center, axes, angle_deg, eccentricity}, as `omniprof calibrate mirror --json`.")
      .def("__repr__", [](const Ellipse& e) {
        return py::str("<Ellipse centre ({:.3f}, {:.3f}) axes {:.3f} x {:.3f} px at {:.2f} deg>")
            .format(e.center.x(), e.center.y(), e.major, e.minor, e.angle_deg);
      });

  py::class_<EllipseFit>(m, "EllipseFit", "Result of fit_ellipse().")
      .def_readonly("ellipse", &EllipseFit::ellipse)
      .def_readonly("rms_residual", &EllipseFit::rms_residual,
                    "RMS distance of the points from the curve, pixels");
  m.def(
      "fit_ellipse",
      [](const py::object& points) {
        const DoubleArray a = require_rows(points, 2, "points");
        std::vector<Eigen::Vector2d> pts(static_cast<std::size_t>(a.shape(0)));
        auto r = a.unchecked<2>();
        for (py::ssize_t i = 0; i < a.shape(0); ++i) pts[static_cast<std::size_t>(i)] = {r(i, 0), r(i, 1)};
        return fit_ellipse(pts);
      },
      py::arg("points"),
      "Direct least-squares ellipse (Fitzgibbon) through (N, 2) points (pixels); CalibrationError with fewer "
      "than 6 points or a degenerate set.");
}

// One frame's rim fit.
void bind_mirror_fit(py::module_& m) {
  py::class_<MirrorFitSettings>(m, "MirrorFitSettings", R"(How fit_mirror() finds the lit mirror's rim.

MirrorFitSettings(**fields), e.g. MirrorFitSettings(threshold=30).)")
      .def(py::init(&from_kwargs<MirrorFitSettings>))
      .def_readwrite("threshold", &MirrorFitSettings::threshold,
                     "grey levels of the image's bit depth: the lit mirror is brighter")
      .def_readwrite("min_boundary", &MirrorFitSettings::min_boundary,
                     "pixels: a longest boundary shorter than this is not the rim")
      .def_readwrite("min_axis_fraction", &MirrorFitSettings::min_axis_fraction,
                     "a major axis below this fraction of the frame's shorter side is not the rim")
      .def_readwrite("max_rms_residual", &MirrorFitSettings::max_rms_residual,
                     "pixels: a rim that fits worse is rejected (occluded, dirty)")
      .def_readwrite("border_margin", &MirrorFitSettings::border_margin,
                     "pixels: a rim this close to the image edge is cut off")
      .def_readwrite("subpixel", &MirrorFitSettings::subpixel,
                     "refine the boundary to the 50 % grey-level crossing")
      .def_readwrite("edge_window", &MirrorFitSettings::edge_window,
                     "pixels either side of the boundary sampled by the refinement");

  py::class_<MirrorFrameFit>(m, "MirrorFrameFit", R"(One frame's rim fit.

status: "ok", "no_mirror", "boundary_too_short", "touches_border", "poor_fit" or
"too_small"; reason says why a frame was rejected and what to change.)")
      .def_property_readonly("status", [](const MirrorFrameFit& f) { return status_name(f.status); })
      .def_property_readonly("ok", [](const MirrorFrameFit& f) { return f.status == MirrorFitStatus::Ok; })
      .def_readonly("reason", &MirrorFrameFit::reason)
      .def_readonly("ellipse", &MirrorFrameFit::ellipse)
      .def_readonly("rms_residual", &MirrorFrameFit::rms_residual, "pixels")
      .def_readonly("boundary_points", &MirrorFrameFit::boundary_points);

  m.def(
      "fit_mirror",
      [](const py::array& image, std::optional<MirrorFitSettings> settings, int bit_depth) {
        py::array scratch;
        const FrameView view = image_view(image, bit_depth, scratch);
        py::gil_scoped_release release;
        return fit_mirror(view, settings.value_or(MirrorFitSettings{}));
      },
      py::arg("image"), py::arg("settings") = py::none(), py::arg("bit_depth") = 0,
      R"(Fits the rim of the lit mirror in one 2-D uint8/uint16 image (paper Section 3.2, Figure 8).

Bad image content is a status, never an exception. bit_depth: significant bits of a
uint16 image (default 16); the threshold is in grey levels of that depth.)");
}

// The rim over many frames.
void bind_mirror_calibrator(py::module_& m) {
  py::class_<MirrorCalibration>(m, "MirrorCalibration", R"(Mean rim and its spread over the accepted frames.

Spreads are sample standard deviations: center_std (pixels), major_std, minor_std
(pixels), angle_std_deg, eccentricity_std.)")
      .def_readonly("ellipse", &MirrorCalibration::ellipse)
      .def_readonly("eccentricity", &MirrorCalibration::eccentricity, "mean of the per-frame eccentricities")
      .def_readonly("center_std", &MirrorCalibration::center_std)
      .def_readonly("major_std", &MirrorCalibration::major_std)
      .def_readonly("minor_std", &MirrorCalibration::minor_std)
      .def_readonly("angle_std_deg", &MirrorCalibration::angle_std_deg)
      .def_readonly("eccentricity_std", &MirrorCalibration::eccentricity_std)
      .def_readonly("rms_residual", &MirrorCalibration::rms_residual, "mean per-frame fit residual, pixels")
      .def_readonly("frames_used", &MirrorCalibration::frames_used)
      .def_property_readonly(
          "rejected", [](const MirrorCalibration& c) { return rejections_list(c.rejected); },
          "[{frame, reason}] of the frames not used");

  py::class_<MirrorCalibrator>(m, "MirrorCalibrator", R"(Accumulates rim fits over frames of the lit mirror.

add(image, index) fits one frame (the GIL released) and keeps or rejects it;
result() gives the MirrorCalibration, or raises CalibrationError naming why no frame
was usable. Set the sensor file's mirror.center to result().ellipse.center.)")
      .def(py::init([](std::optional<MirrorFitSettings> s) {
             return std::make_unique<MirrorCalibrator>(s.value_or(MirrorFitSettings{}));
           }),
           py::arg("settings") = py::none())
      .def(
          "add",
          [](MirrorCalibrator& c, const py::array& image, std::uint64_t index, int bit_depth) {
            py::array scratch;
            const FrameView view = image_view(image, bit_depth, scratch);
            py::gil_scoped_release release;
            return c.add(view, index);
          },
          py::arg("image"), py::arg("index"), py::arg("bit_depth") = 0,
          "Fits frame `index` and keeps or rejects it; returns its MirrorFrameFit.")
      .def("reject", &MirrorCalibrator::reject, py::arg("index"), py::arg("reason"),
           "Records a frame that could not be read at all.")
      .def("result", &MirrorCalibrator::result,
           "The mean rim over the kept frames; CalibrationError if none.");
}

// What to do with the stages, and the overlay.
void bind_alignment(py::module_& m) {
  py::class_<AlignmentAdvice>(m, "AlignmentAdvice", "What to do with the micrometric stages, in image terms.")
      .def_readonly("offset", &AlignmentAdvice::offset, "mirror centre minus image centre, pixels")
      .def_readonly("eccentricity", &AlignmentAdvice::eccentricity)
      .def_readonly("tilt_deg", &AlignmentAdvice::tilt_deg, "asin(eccentricity): the rim's tilt, degrees")
      .def_readonly("tilt_axis_deg", &AlignmentAdvice::tilt_axis_deg,
                    "the tilt is about this direction, degrees")
      .def_readonly("centred", &AlignmentAdvice::centred)
      .def_readonly("square", &AlignmentAdvice::square)
      .def_readonly("text", &AlignmentAdvice::text, "one line for the operator");
  m.def(
      "alignment_advice",
      [](const Ellipse& e, int width, int height, double center_px, double eccentricity) {
        return alignment_advice(e, width, height, AlignmentTolerance{center_px, eccentricity});
      },
      py::arg("ellipse"), py::arg("width"), py::arg("height"), py::arg("center_px") = 0.5,
      py::arg("eccentricity") = 0.02,
      "Offset from the image centre ((width-1)/2, (height-1)/2), tilt and the advice line; centred within "
      "center_px pixels, square below `eccentricity`.");

  m.def(
      "write_mirror_overlay",
      [](const py::array& image, const Ellipse& rim, const std::filesystem::path& png, int bit_depth) {
        py::array scratch;
        const FrameView view = image_view(image, bit_depth, scratch);
        py::gil_scoped_release release;
        write_mirror_overlay(view, rim, png);
      },
      py::arg("image"), py::arg("rim"), py::arg("png"), py::arg("bit_depth") = 0,
      "Writes the image with the fitted rim (green), its centre (red cross) and the image centre (blue "
      "cross) "
      "as a PNG, atomically; IoError when it cannot.");
}

// How the target's segment ends are found.
void bind_edge_settings(py::module_& m) {
  py::class_<EdgeSettings>(m, "EdgeSettings",
                           R"(How the target's segment ends are found (docs/calibration.md).

EdgeSettings(**fields). method: "polar" (along the line's profile, default) or
"ellipse" (the paper's region ellipse). roi: (u0, v0, u1, v1) pixels, (0, 0, 0, 0) =
the whole image. Lengths are pixels, threshold grey levels.)")
      .def(py::init(&from_kwargs<EdgeSettings>))
      .def_property(
          "method",
          [](const EdgeSettings& s) { return s.method == EdgeMethod::PolarProfile ? "polar" : "ellipse"; },
          [](EdgeSettings& s, const std::string& v) {
            if (v != "polar" && v != "ellipse")
              throw ConfigError("method", "'" + v + "': use polar or ellipse");
            s.method = v == "polar" ? EdgeMethod::PolarProfile : EdgeMethod::RegionEllipse;
          })
      .def_readwrite("threshold", &EdgeSettings::threshold, "grey levels above which a pixel is laser light")
      .def_property(
          "roi", [](const EdgeSettings& s) { return py::make_tuple(s.roi.u0, s.roi.v0, s.roi.u1, s.roi.v1); },
          [](EdgeSettings& s, const std::array<int, 4>& r) {
            s.roi = {r[0], r[1], r[2], r[3]};
          },
          "(u0, v0, u1, v1) pixels, u1 and v1 exclusive")
      .def_readwrite("dilation", &EdgeSettings::dilation, "pixels: joins a line broken by speckle")
      .def_readwrite("min_length", &EdgeSettings::min_length, "pixels along the line")
      .def_readwrite("max_width", &EdgeSettings::max_width, "pixels across (area / length)")
      .def_readwrite("step", &EdgeSettings::step, "pixels along the line between profile samples")
      .def_readwrite("half_width", &EdgeSettings::half_width,
                     "pixels either side of the line summed across it")
      .def_readwrite("fan_margin_deg", &EdgeSettings::fan_margin_deg,
                     "degrees: an end this close to the fan is cut")
      .def_readwrite("border_margin", &EdgeSettings::border_margin,
                     "pixels: an end this close to the ROI, image or r_min/r_max is cut");
}

// The segment ends of one frame.
void bind_target_edges(py::module_& m) {
  py::class_<SegmentEnds>(m, "SegmentEnds", "One complete target segment in a frame.")
      .def_property_readonly(
          "ends", [](const SegmentEnds& s) { return ends_array(s.ends); },
          "(2, 2): the two ends (u, v), pixels")
      .def_property_readonly(
          "sigma", [](const SegmentEnds& s) { return py::make_tuple(s.sigma[0], s.sigma[1]); },
          "1-sigma position of each end, pixels")
      .def_property_readonly(
          "phi", [](const SegmentEnds& s) { return py::make_tuple(s.phi[0], s.phi[1]); },
          "ray angle of each end, radians")
      .def_readonly("plateau", &SegmentEnds::plateau, "intensity integrated across the line, mid-segment")
      .def_readonly("length_px", &SegmentEnds::length_px, "along the line, pixels")
      .def("observation", &observation_of, py::arg("frame"), py::arg("length"),
           "This segment as a SegmentObservation of a target `length` metres wide.");

  py::class_<TargetFrameResult>(m, "TargetFrameResult", R"(The segments of one frame.

segments: complete ones, by angle; rejected: why other lit regions were not used;
reason: what is wrong with the frame when there is no segment (else empty).)")
      .def_readonly("segments", &TargetFrameResult::segments)
      .def_readonly("rejected", &TargetFrameResult::rejected)
      .def_readonly("reason", &TargetFrameResult::reason)
      .def("__len__", [](const TargetFrameResult& r) { return r.segments.size(); });

  py::class_<TargetEdgeFinder>(m, "TargetEdgeFinder",
                               R"(Finds the ends of the target's laser segments, frame after frame.

TargetEdgeFinder(sensor, settings=None): the sensor gives the mirror centre, the fan
and the r_min/r_max annulus. Without settings the threshold is the sensor file's
extraction.threshold, as in `omniprof calibrate params`. find(image) takes a 2-D
uint8/uint16 image of the sensor's size and releases the GIL; one finder is used by
one thread at a time (it keeps scratch images). The ends are (u, v) pixels with their
1-sigma in pixels; SegmentEnds.observation(frame, length) turns one into a
SegmentObservation for estimate_parameters().)")
      .def(py::init([](const SensorConfig& sensor, std::optional<EdgeSettings> settings) {
             return std::make_unique<TargetEdgeFinder>(sensor, edge_settings_for(sensor, settings));
           }),
           py::arg("sensor"), py::arg("settings") = py::none())
      .def_property_readonly(
          "sensor", [](const TargetEdgeFinder& f) { return f.sensor(); }, "a copy")
      .def_property_readonly(
          "settings", [](const TargetEdgeFinder& f) { return f.settings(); }, "a copy")
      .def(
          "find",
          [](TargetEdgeFinder& f, const py::array& image, int bit_depth) {
            py::array scratch;
            const FrameView view =
                image_view(image, bit_depth ? bit_depth : f.sensor().camera.bit_depth, scratch);
            py::gil_scoped_release release;
            return f.find(view);
          },
          py::arg("image"), py::arg("bit_depth") = 0,
          "The complete segments of one image; bit_depth of a uint16 image defaults to the sensor's.");

  m.def(
      "find_target_segments",
      [](const py::array& image, const SensorConfig& sensor, std::optional<EdgeSettings> settings,
         int bit_depth) {
        const EdgeSettings s = edge_settings_for(sensor, settings);
        py::array scratch;
        const FrameView view = image_view(image, bit_depth ? bit_depth : sensor.camera.bit_depth, scratch);
        py::gil_scoped_release release;
        return find_target_segments(view, sensor, s);
      },
      py::arg("image"), py::arg("sensor"), py::arg("settings") = py::none(), py::arg("bit_depth") = 0,
      "One frame's segments without keeping a TargetEdgeFinder (same defaults).");
}

// The segments of a dataset, for estimation.
void bind_target_observations(py::module_& m) {
  py::class_<SegmentObservation>(m, "SegmentObservation",
                                 R"(One target segment seen in one frame, for estimation.

SegmentObservation(frame, ends, length, sigma=(0.1, 0.1)): ends (2, 2) rows of (u, v)
pixels, sigma their 1-sigma in pixels, length the true length in metres.)")
      .def(py::init(
               [](std::uint64_t frame, const py::object& ends, double length, std::array<double, 2> sigma) {
                 SegmentObservation o;
                 o.frame = frame;
                 set_ends(o.ends, ends);
                 o.length = length;
                 o.sigma[0] = sigma[0];
                 o.sigma[1] = sigma[1];
                 return o;
               }),
           py::arg("frame"), py::arg("ends"), py::arg("length"),
           py::arg("sigma") = std::array<double, 2>{0.1, 0.1})
      .def_readwrite("frame", &SegmentObservation::frame)
      .def_property(
          "ends", [](const SegmentObservation& s) { return ends_array(s.ends); },
          [](SegmentObservation& s, const py::object& v) { set_ends(s.ends, v); }, "(2, 2): (u, v) pixels")
      .def_property(
          "sigma", [](const SegmentObservation& s) { return py::make_tuple(s.sigma[0], s.sigma[1]); },
          [](SegmentObservation& s, std::array<double, 2> v) {
            s.sigma[0] = v[0];
            s.sigma[1] = v[1];
          },
          "pixels")
      .def_readwrite("length", &SegmentObservation::length, "metres");

  py::class_<TargetObservations>(m, "TargetObservations", R"(Every segment of a target dataset.

segments: SegmentObservation list, labelled with frame indices; rejected:
[{frame, reason}] of frames without one; frames: frames read.)")
      .def_readonly("segments", &TargetObservations::segments)
      .def_property_readonly("rejected",
                             [](const TargetObservations& o) { return rejections_list(o.rejected); })
      .def_readonly("frames", &TargetObservations::frames)
      .def("__len__", [](const TargetObservations& o) { return o.segments.size(); });

  m.def(
      "observe_target",
      [](const DatasetReader& reader, TargetEdgeFinder& finder, double length) {
        py::gil_scoped_release release;
        return observe_target(reader, finder, length);
      },
      py::arg("reader"), py::arg("finder"), py::arg("length"),
      "Finds the segments in every frame of a DatasetReader; each gets `length` (metres). A corrupt frame is "
      "a rejection, not an error.");
  m.def(
      "observe_target",
      [](const std::filesystem::path& dataset, TargetEdgeFinder& finder, double length) {
        const DatasetReader reader(dataset);
        py::gil_scoped_release release;
        return observe_target(reader, finder, length);
      },
      py::arg("dataset"), py::arg("finder"), py::arg("length"));
}

// F and b: the settings and the result.
void bind_param_estimate(py::module_& m) {
  py::class_<ParamEstimationSettings>(m, "ParamEstimationSettings",
                                      "Settings of estimate_parameters(); **fields.")
      .def(py::init(&from_kwargs<ParamEstimationSettings>))
      .def_readwrite("estimate_center", &ParamEstimationSettings::estimate_center,
                     "also refine (cx, cy); needs segments in many directions")
      .def_readwrite("loss_scale", &ParamEstimationSettings::loss_scale, "Huber knee, predicted sigmas")
      .def_readwrite("outlier_sigma", &ParamEstimationSettings::outlier_sigma,
                     "residuals beyond this many robust sigmas are dropped after the robust fit")
      .def_readwrite("min_segments", &ParamEstimationSettings::min_segments)
      .def_readwrite("min_range_ratio", &ParamEstimationSettings::min_range_ratio,
                     "farthest / nearest segment range needed to separate F from b")
      .def_readwrite("max_relative_sigma", &ParamEstimationSettings::max_relative_sigma,
                     "sigma(F)/F or sigma(b)/b above this is an error")
      .def_readwrite("max_iterations", &ParamEstimationSettings::max_iterations);

  py::class_<CalibrationReport>(m, "ParamEstimate", R"(F and b estimated from target segments.

The attributes are the fields of `omniprof calibrate params --json` (to_dict() gives
them as that object, without "output"): focal_length, baseline (m), curvature (1/m),
their sigmas (m), correlation, center (pixels), residual (RMS of measured - true
length, m), cost, iterations, frames (read), frames_used, segments_used, rejected
(count), rejections ([{frame, reason}]), range_min, range_max (m), start ({focal_length,
baseline}), old_errors ([{range, error}] in m: the starting values' range error at
1, 2, 3 m). sensor is the starting sensor with the estimates written in.)")
      .def_property_readonly("sensor", [](const CalibrationReport& c) { return c.estimate.sensor; })
      .def_property_readonly("focal_length",
                             [](const CalibrationReport& c) { return c.estimate.focal_length; })
      .def_property_readonly("baseline", [](const CalibrationReport& c) { return c.estimate.baseline; })
      .def_property_readonly("curvature",
                             [](const CalibrationReport& c) { return 1.0 / (4.0 * c.estimate.focal_length); })
      .def_property_readonly("focal_length_sigma",
                             [](const CalibrationReport& c) { return c.estimate.focal_length_sigma; })
      .def_property_readonly("baseline_sigma",
                             [](const CalibrationReport& c) { return c.estimate.baseline_sigma; })
      .def_property_readonly("correlation", [](const CalibrationReport& c) { return c.estimate.correlation; })
      .def_property_readonly("center", [](const CalibrationReport& c) { return c.estimate.center; })
      .def_property_readonly(
          "center_sigma", [](const CalibrationReport& c) { return c.estimate.center_sigma; },
          "pixels; zero unless estimate_center")
      .def_property_readonly("residual", [](const CalibrationReport& c) { return c.estimate.residual; })
      .def_property_readonly("cost", [](const CalibrationReport& c) { return c.estimate.cost; })
      .def_property_readonly("iterations", [](const CalibrationReport& c) { return c.estimate.iterations; })
      .def_readonly("frames", &CalibrationReport::frames)
      .def_property_readonly("frames_used", [](const CalibrationReport& c) { return c.estimate.frames_used; })
      .def_property_readonly("segments_used",
                             [](const CalibrationReport& c) { return c.estimate.segments_used; })
      .def_property_readonly("rejected", [](const CalibrationReport& c) { return c.rejected.size(); })
      .def_property_readonly("rejections",
                             [](const CalibrationReport& c) { return rejections_list(c.rejected); })
      .def_property_readonly("range_min", [](const CalibrationReport& c) { return c.estimate.range_min; })
      .def_property_readonly("range_max", [](const CalibrationReport& c) { return c.estimate.range_max; })
      .def_property_readonly("start",
                             [](const CalibrationReport& c) {
                               return py::dict(py::arg("focal_length") = c.start.focal_length,
                                               py::arg("baseline") = c.start.baseline);
                             })
      .def_property_readonly("old_errors",
                             [](const CalibrationReport& c) { return old_errors_list(c.estimate); })
      .def(
          "to_dict", [](const CalibrationReport& c) { return json_object(calibration_report_json(c)); },
          "The `omniprof calibrate params --json` object, without \"output\".")
      .def("__repr__", [](const CalibrationReport& c) {
        return py::str("<ParamEstimate F={:.5f} mm b={:.3f} mm from {} segments in {} frames>")
            .format(c.estimate.focal_length * 1e3, c.estimate.baseline * 1e3, c.estimate.segments_used,
                    c.estimate.frames_used);
      });
}

// F and b: the calls.
void bind_estimate_parameters(py::module_& m) {
  m.def(
      "estimate_parameters",
      [](const SensorConfig& initial, const TargetObservations& obs,
         std::optional<ParamEstimationSettings> s) {
        return calibrate(initial, obs.segments, obs.frames, obs.rejected,
                         s.value_or(ParamEstimationSettings{}));
      },
      py::arg("initial"), py::arg("observations"), py::arg("settings") = py::none(),
      R"(F and b (optionally the mirror centre) by robust least squares in Ceres (paper Section 3.2).

initial: the starting sensor (the design values). observations: observe_target()'s
result (then frames and rejections count its frames too, as `omniprof calibrate
params` does) or a list of SegmentObservation. Runs with the GIL released. Raises
CalibrationError saying what to capture instead when the segments cannot determine
F and b (too few, one distance, no convergence, poorly conditioned).)");
  m.def(
      "estimate_parameters",
      [](const SensorConfig& initial, const py::iterable& segments,
         std::optional<ParamEstimationSettings> s) {
        const auto segs = segments_from(segments);
        return calibrate(initial, segs, distinct_frames(segs), {}, s.value_or(ParamEstimationSettings{}));
      },
      py::arg("initial"), py::arg("segments"), py::arg("settings") = py::none());

  m.def("predicted_length_sigma", &predicted_length_sigma, py::arg("sensor"), py::arg("segment"),
        "1-sigma (m) of the segment's measured length from its ends' pixel sigmas; 0 when an end cannot be "
        "triangulated.");
  m.def("range_error", &range_error, py::arg("truth"), py::arg("other"), py::arg("rho"),
        "What `other` measures at true range rho (m) when `truth` is right, minus rho (m).");
}

// The board measurement (paper Section 3.3).
void bind_board(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(BoardSample, frame, side, sigma, distance, direction_deg);
  m.attr("board_sample_dtype") = py::dtype::of<BoardSample>();
  py::class_<Board>(m, "BoardMeasurement",
                    R"(The board's side from every segment (paper Section 3.3, Table 6).

Fields as `omniprof measure board --json`: nominal (m), frames, measured, mean, std,
mean_error (m, over every sample), directions ([{direction_deg, count, mean, std,
mean_error, distance_min, distance_max, samples}] by direction; samples index into
`samples`, by distance), samples (structured array board_sample_dtype: frame, side,
sigma, distance (m), direction_deg), rejected (count), rejections.)")
      .def_property_readonly("nominal", [](const Board& b) { return b.m.nominal; })
      .def_readonly("frames", &Board::frames)
      .def_property_readonly("measured", [](const Board& b) { return b.m.samples.size(); })
      .def_property_readonly("mean", [](const Board& b) { return b.m.mean; })
      .def_property_readonly("std", [](const Board& b) { return b.m.std; })
      .def_property_readonly("mean_error", [](const Board& b) { return b.m.mean_error; })
      .def_property_readonly("samples",
                             [](const Board& b) {
                               py::array_t<BoardSample> out(static_cast<py::ssize_t>(b.m.samples.size()));
                               std::copy(b.m.samples.begin(), b.m.samples.end(), out.mutable_data());
                               return out;
                             })
      .def_property_readonly(
          "directions",
          [](const Board& b) {
            py::list out;
            for (const auto& d : b.m.directions) {
              out.append(py::dict(py::arg("direction_deg") = d.direction_deg, py::arg("count") = d.count,
                                  py::arg("mean") = d.mean, py::arg("std") = d.std,
                                  py::arg("mean_error") = d.mean_error,
                                  py::arg("distance_min") = d.distance_min,
                                  py::arg("distance_max") = d.distance_max, py::arg("samples") = d.samples));
            }
            return out;
          })
      .def_property_readonly("rejected", [](const Board& b) { return b.rejected.size(); })
      .def_property_readonly("rejections", [](const Board& b) { return rejections_list(b.rejected); });

  m.def(
      "measure_board",
      [](const SensorConfig& sensor, const TargetObservations& obs, double nominal, double tolerance) {
        return measure(sensor, obs.segments, obs.frames, obs.rejected, nominal, tolerance);
      },
      py::arg("sensor"), py::arg("observations"), py::arg("nominal") = BoardMeasurementSettings{}.nominal,
      py::arg("direction_tolerance") = BoardMeasurementSettings{}.direction_tolerance,
      R"(Measures every segment with `sensor` (the calibrated one) and summarises per direction.

observations: observe_target()'s result or a list of SegmentObservation. nominal: the
board's side (m); direction_tolerance (degrees) groups samples. GIL released.
CalibrationError when no segment can be measured.)");
  m.def(
      "measure_board",
      [](const SensorConfig& sensor, const py::iterable& segments, double nominal, double tolerance) {
        const auto segs = segments_from(segments);
        return measure(sensor, segs, distinct_frames(segs), {}, nominal, tolerance);
      },
      py::arg("sensor"), py::arg("segments"), py::arg("nominal") = BoardMeasurementSettings{}.nominal,
      py::arg("direction_tolerance") = BoardMeasurementSettings{}.direction_tolerance);
}

}  // namespace

void bind_calibration(py::module_& m) {
  bind_ellipse(m);
  bind_mirror_fit(m);
  bind_mirror_calibrator(m);
  bind_alignment(m);
  bind_edge_settings(m);
  bind_target_edges(m);
  bind_target_observations(m);
  bind_param_estimate(m);
  bind_estimate_parameters(m);
  bind_board(m);
}

}  // namespace omniprof::python
