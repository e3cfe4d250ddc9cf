// SPDX-License-Identifier: BSD-3-Clause
// Profiles, reconstruction and point-cloud files as numpy structured arrays.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "frame_record.hpp"
#include "numpy_util.hpp"
#include "omniprof/core/profile.hpp"
#include "omniprof/core/reconstruction.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/cloud_writer.hpp"

namespace omniprof::python {

py::array_t<Peak> peaks_array(const Profile& p) {
  py::array_t<Peak> out(static_cast<py::ssize_t>(p.peaks.size()));
  std::copy(p.peaks.begin(), p.peaks.end(), out.mutable_data());
  return out;
}

namespace {

py::array_t<CloudPoint> points_array(const std::vector<CloudPoint>& points) {
  py::array_t<CloudPoint> out(static_cast<py::ssize_t>(points.size()));
  std::copy(points.begin(), points.end(), out.mutable_data());
  return out;
}

// A structured CloudPoint array, or an (N, 3) array of coordinates with the other fields zero.
std::vector<CloudPoint> points_from(const py::array& a) {
  // The same fields, not the identical dtype: points that crossed a process boundary carry an
  // unpickled dtype, and numpy's concatenate packs the padding before time_ns away.
  const py::dtype point = py::dtype::of<CloudPoint>();
  if (!a.dtype().attr("names").is_none() && a.dtype().attr("names").equal(point.attr("names"))) {
    const auto typed = py::array_t<CloudPoint, py::array::c_style | py::array::forcecast>::ensure(a);
    return {typed.data(), typed.data() + typed.size()};
  }
  const DoubleArray xyz = require_rows(a, 3, "points");
  std::vector<CloudPoint> out(static_cast<std::size_t>(xyz.shape(0)));
  auto r = xyz.unchecked<2>();
  for (py::ssize_t i = 0; i < xyz.shape(0); ++i) {
    auto& p = out[static_cast<std::size_t>(i)];
    p.x = static_cast<float>(r(i, 0));
    p.y = static_cast<float>(r(i, 1));
    p.z = static_cast<float>(r(i, 2));
  }
  return out;
}

std::vector<FrameRecord> frames_from(const py::array& a) {
  const py::dtype frame = py::dtype::of<FrameRecord>();
  if (a.dtype().attr("names").is_none() || !a.dtype().attr("names").equal(frame.attr("names")))
    throw py::value_error("frames: a frame_dtype structured array is needed");
  const auto typed = py::array_t<FrameRecord, py::array::c_style | py::array::forcecast>::ensure(a);
  return {typed.data(), typed.data() + typed.size()};
}

// Each frame begun before its points, as `process` writes them: per-frame formats need it.
void write_frames(CloudWriter& w, std::span<const CloudPoint> points, std::span<const FrameRecord> frames) {
  std::size_t at = 0;
  for (const FrameRecord& f : frames) {
    w.begin_frame(cloud_frame(f));
    w.write(points.subspan(at, f.points));
    at += f.points;
  }
}

// The options `process` opens its writers with: rays and mount from the sensor.
CloudWriterOptions writer_options(const py::object& sensor, bool organized, const std::string& color,
                                  const std::string& crs) {
  CloudWriterOptions o;
  if (!sensor.is_none()) {
    const auto& config = sensor.cast<const SensorConfig&>();
    o.rays = config.extraction.rays;
    o.base_sensor = config.mount;
  }
  o.organized = organized;
  o.color = parse_cloud_color(color);
  o.crs = crs;
  return o;
}

// Lets Python end a writer (commit or discard) before the object is collected.
struct WriterHandle {
  std::unique_ptr<CloudWriter> writer;
  CloudWriter& get() {
    if (!writer) throw py::value_error("the cloud writer is already committed or discarded");
    return *writer;
  }
};

}  // namespace

void bind_cloud(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(CloudPoint, x, y, z, intensity, ray, frame, range_sigma, time_ns);
  PYBIND11_NUMPY_DTYPE(Peak, ray, radius, intensity, width, sum, sigma, saturated, ambiguous);
  m.attr("point_dtype") = py::dtype::of<CloudPoint>();
  m.attr("peak_dtype") = py::dtype::of<Peak>();
  PYBIND11_NUMPY_DTYPE(FrameRecord, index, timestamp_ns, world_base, points);
  m.attr("frame_dtype") = py::dtype::of<FrameRecord>();

  py::class_<Profile>(m, "Profile", R"(One frame's peaks, at most one per ray.

`peaks` is a structured array (ray, radius [px], intensity, width [px], sum, sigma [px],
saturated, ambiguous).)")
      .def(py::init<>())
      .def_property_readonly("peaks", &peaks_array)
      .def_property_readonly("index", [](const Profile& p) { return p.frame.index; })
      .def_property_readonly("timestamp_ns", [](const Profile& p) { return p.frame.device_timestamp_ns; })
      .def_property_readonly(
          "exposure_us", [](const Profile& p) { return p.frame.exposure_us; },
          "exposure of the source frame, microseconds (0: unknown)")
      .def_property_readonly(
          "gain_db", [](const Profile& p) { return p.frame.gain_db; }, "gain of the source frame, dB")
      .def_readonly("rays_total", &Profile::rays_total,
                    "rays over 360 degrees (the sensor's extraction.rays)")
      .def_readonly("rays_in_fan", &Profile::rays_in_fan, "rays inside the laser fan")
      .def_readonly("rays_with_peak", &Profile::rays_with_peak,
                    "in-fan rays that found a peak (len(profile))")
      .def_readonly("rays_without_peak", &Profile::rays_without_peak, "in-fan rays without one")
      .def_readonly("saturated", &Profile::saturated, "peaks with a saturated pixel")
      .def_readonly("ambiguous", &Profile::ambiguous,
                    "rays with more than one peak (one reported, by selection)")
      .def("__len__", [](const Profile& p) { return p.peaks.size(); });

  py::class_<Reconstructor>(m, "Reconstructor",
                            R"(Profile -> points (eq. 6, then T_world_base * T_base_sensor).

max_range_sigma (m) drops points whose predicted range uncertainty exceeds it.)")
      .def(py::init([](const SensorConfig& sensor, double max_range_sigma) {
             return std::make_unique<Reconstructor>(sensor, ReconstructionOptions{max_range_sigma});
           }),
           py::arg("sensor"), py::arg("max_range_sigma") = std::numeric_limits<double>::infinity())
      .def(
          "to_sensor",
          [](const Reconstructor& r, const Profile& p) {
            std::vector<CloudPoint> out;
            r.to_sensor(p, out);
            return points_array(out);
          },
          py::arg("profile"), "Sensor-frame points of a profile (structured point_dtype array).")
      .def(
          "to_world",
          [](const Reconstructor& r, const Profile& p, const Eigen::Matrix4d& world_base) {
            std::vector<CloudPoint> out;
            Eigen::Isometry3d t;
            t.matrix() = world_base;
            r.to_world(p, t, out);
            return points_array(out);
          },
          py::arg("profile"), py::arg("world_base") = Eigen::Matrix4d::Identity(),
          "World points through T_world_base (4 x 4) and the sensor's mount.");

  py::class_<WriterHandle>(m, "CloudWriter", R"(Streaming OBJ/PLY/PCD/LAS/MCAP writer chosen by extension.

Nothing appears under the requested name until commit() (or a clean exit of the
`with` block); an exception in the block, or discard(), removes the temporary file.)")
      .def(
          "write",
          [](WriterHandle& h, const py::array& points) {
            const auto pts = points_from(points);
            CloudWriter& w = h.get();
            py::gil_scoped_release release;
            w.write(pts);
          },
          py::arg("points"),
          "Appends a point_dtype structured array or (N, 3) coordinates (m); GIL released.")
      .def(
          "write_frames",
          [](WriterHandle& h, const py::array& points, const py::array& frames) {
            const auto pts = points_from(points);
            const auto records = frames_from(frames);
            std::uint64_t total = 0;
            for (const auto& f : records) total += f.points;
            if (total != pts.size())
              throw py::value_error("frames hold " + std::to_string(total) + " points, points has " +
                                    std::to_string(pts.size()));
            CloudWriter& w = h.get();
            py::gil_scoped_release release;
            write_frames(w, pts, records);
          },
          py::arg("points"), py::arg("frames"),
          "Appends frames (a frame_dtype array, as process_frames returns) and their points, each frame "
          "begun "
          "before its points as `process` does (MCAP messages, organised PCD rows); GIL released.")
      .def(
          "commit",
          [](WriterHandle& h) {
            h.get().commit();
            h.writer.reset();
          },
          "Finishes the file and gives it its name (atomic rename); the writer is then closed.")
      .def(
          "discard", [](WriterHandle& h) { h.writer.reset(); },
          "Removes the temporary file; nothing is written.")
      .def_property_readonly(
          "points", [](WriterHandle& h) { return h.get().points(); }, "points written so far")
      .def(
          "__enter__", [](WriterHandle& h) -> WriterHandle& { return h; }, py::return_value_policy::reference)
      .def("__exit__", [](WriterHandle& h, const py::object& type, const py::args&) {
        if (type.is_none() && h.writer) h.writer->commit();
        h.writer.reset();
      });
  m.def(
      "open_cloud_writer",
      [](const std::filesystem::path& p, const py::object& sensor, bool organized, const std::string& color,
         const std::string& crs) {
        return WriterHandle{open_cloud_writer(p, writer_options(sensor, organized, color, crs))};
      },
      py::arg("path"), py::arg("sensor") = py::none(), py::arg("organized") = false,
      py::arg("color") = "none", py::arg("crs") = "",
      "A streaming CloudWriter for path (.obj, .ply, .pcd, .las, .mcap by extension). sensor: a SensorConfig "
      "whose rays (LAS scan angle, organised PCD width) and mount (MCAP /tf_static) the file takes, as "
      "`omniprof "
      "process` does; organized (PCD), color (PLY: none, height, intensity, range_sigma), crs (LAS) as its "
      "options.");
  m.def(
      "write_cloud",
      [](const std::filesystem::path& path, const py::array& points) {
        const auto pts = points_from(points);
        auto w = open_cloud_writer(path);
        w->write(pts);
        w->commit();
      },
      py::arg("path"), py::arg("points"), "Writes a whole cloud (.obj, .ply, .pcd) atomically.");
  m.def(
      // py::array, so that help() shows numpy.ndarray rather than the C++ record type.
      "read_cloud", [](const std::filesystem::path& p) -> py::array { return points_array(read_cloud(p)); },
      py::arg("path"),
      "Reads an OBJ, PLY or PCD cloud (ASCII or binary, as OmniProf, PCL and Open3D write them)\n"
      "into a point_dtype structured array (time_ns: the frame's timestamp).");
}

}  // namespace omniprof::python
