// SPDX-License-Identifier: BSD-3-Clause
// Datasets (docs/formats.md), odometry and pose interpolation.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <span>
#include <string>

#include "bindings.hpp"
#include "numpy_util.hpp"
#include "odometry_records.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/dataset_writer.hpp"
#include "omniprof/io/odometry.hpp"

namespace omniprof::python {
namespace {

// sensor: None (DATASET/sensor.json), a path or a SensorConfig; odometry: None (odometry.csv) or given.
DatasetReaderOptions reader_options(const py::object& sensor, const py::object& odometry) {
  DatasetReaderOptions o;
  if (py::isinstance<SensorConfig>(sensor)) {
    o.sensor_config = sensor.cast<SensorConfig>();
  } else if (!sensor.is_none()) {
    o.sensor = sensor.cast<std::filesystem::path>();
  }
  if (!odometry.is_none()) o.odometry = odometry_from(odometry);
  return o;
}

}  // namespace

void bind_dataset(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(OdometryRecord, timestamp_ns, x, y, z, qw, qx, qy, qz);
  m.attr("odometry_dtype") = py::dtype::of<OdometryRecord>();

  py::class_<DatasetReader, FrameSource, SourceHolder<DatasetReader>>(
      m, "DatasetReader", R"(A recorded dataset: random access and replay.

len(reader) frames; reader.read(k) decodes frame k into a new numpy array;
iterating gives zero-copy Frames in order. sensor: a sensor file or a SensorConfig
instead of DATASET/sensor.json; odometry: odometry_dtype records or (N, 8) rows instead
of DATASET/odometry.csv.)")
      .def(py::init(
               [](const std::filesystem::path& dir, const py::object& sensor, const py::object& odometry) {
                 return SourceHolder<DatasetReader>(new DatasetReader(dir, reader_options(sensor, odometry)));
               }),
           py::arg("path"), py::arg("sensor") = py::none(), py::arg("odometry") = py::none())
      .def("__len__", &DatasetReader::size)
      .def_property_readonly("path", &DatasetReader::path, "the dataset folder")
      .def_property_readonly(
          "odometry", [](const DatasetReader& r) { return odometry_rows(r.odometry()); },
          "(N, 8) array: timestamp_ns, x, y, z, qw, qx, qy, qz")
      .def_property_readonly(
          "odometry_records", [](const DatasetReader& r) { return odometry_records(r.odometry()); },
          "the same samples as odometry_dtype records: int64 timestamps, exact")
      .def(
          "timestamp_ns",
          [](const DatasetReader& r, std::size_t k) {
            if (k >= r.size()) throw py::index_error("frame index out of range");
            return r.info(k).device_timestamp_ns;
          },
          py::arg("k"), "Device timestamp of frame k, nanoseconds.")
      .def(
          "read",
          [](const DatasetReader& r, std::size_t k) {
            if (k >= r.size()) throw py::index_error("frame index out of range");
            DecodeBuffer buffer;
            FrameView view;
            {
              py::gil_scoped_release release;
              view = r.read(k, buffer);
            }
            // No base object: numpy copies the pixels out of the scratch buffer.
            const py::dtype dtype = view.format == PixelFormat::Mono8 ? py::dtype::of<std::uint8_t>()
                                                                      : py::dtype::of<std::uint16_t>();
            return py::array(
                dtype, {view.height, view.width},
                {static_cast<py::ssize_t>(view.stride), static_cast<py::ssize_t>(view.bytes_per_pixel())},
                view.data);
          },
          py::arg("k"), "Decodes frame k (a copy the caller owns).");

  py::class_<DatasetWriter>(m, "DatasetWriter", R"(Writes a dataset folder (docs/formats.md).

format: "png", "pgm", "tiff" or "raw" (the fast frames.raw container). Use as a
context manager or call close(); every file is consistent after each frame.)")
      .def(py::init([](const std::filesystem::path& dir, const SensorConfig& sensor,
                       const std::string& format, bool overwrite) {
             DatasetWriterOptions o;
             o.format = parse_image_format(format);
             o.overwrite = overwrite;
             return std::make_unique<DatasetWriter>(dir, sensor, o);
           }),
           py::arg("path"), py::arg("sensor"), py::arg("format") = "png", py::arg("overwrite") = false)
      .def(
          "write_frame",
          [](DatasetWriter& w, const py::array& image, std::uint64_t index, std::int64_t timestamp_ns,
             int bit_depth) {
            py::array scratch;
            const FrameView view =
                image_view(image, bit_depth ? bit_depth : w.sensor().camera.bit_depth, scratch);
            FrameInfo info;
            info.index = index;
            info.device_timestamp_ns = timestamp_ns;
            info.host_timestamp_ns = timestamp_ns;
            py::gil_scoped_release release;
            w.write_frame(view, info);
          },
          py::arg("image"), py::arg("index"), py::arg("timestamp_ns"), py::arg("bit_depth") = 0,
          "Appends a 2-D uint8/uint16 image (any row stride) with its index and timestamp (ns); bit_depth "
          "defaults to the sensor's camera.bit_depth. The GIL is released while encoding.")
      .def(
          "write_odometry",
          [](DatasetWriter& w, const py::object& rows) { w.write_odometry(samples_from(rows)); },
          py::arg("rows"), "(N, 8) array: timestamp_ns, x, y, z, qw, qx, qy, qz")
      .def("close", &DatasetWriter::close, "Flushes and closes every file; further writes are errors.")
      .def_property_readonly("frames_written", &DatasetWriter::frames_written, "frames appended so far")
      .def(
          "__enter__", [](DatasetWriter& w) -> DatasetWriter& { return w; },
          py::return_value_policy::reference)
      .def("__exit__", [](DatasetWriter& w, const py::object& type, const py::args&) {
        if (type.is_none()) w.close();  // on an exception the destructor still closes what was written
      });

  m.def(
      "read_odometry", [](const std::filesystem::path& p) { return odometry_rows(read_odometry_csv(p)); },
      py::arg("path"), "odometry.csv -> (N, 8) array; FormatError names file and line.");
  m.def(
      "write_odometry",
      [](const std::filesystem::path& p, const py::object& rows) {
        write_odometry_csv(p, odometry_from(rows));
      },
      py::arg("path"), py::arg("rows"),
      "Writes odometry.csv atomically from (N, 8) rows (timestamp_ns, x, y, z in m, qw..qz) or "
      "odometry_dtype records (exact).");
  m.def(
      "pose_at",
      [](const py::object& rows, std::int64_t t_ns) -> std::optional<Eigen::Matrix4d> {
        const auto samples = samples_from(rows);
        const auto pose = omniprof::pose_at(samples, t_ns);
        if (!pose) return std::nullopt;
        return pose->matrix();
      },
      py::arg("odometry"), py::arg("timestamp_ns"),
      "T_world_base (4 x 4) at a time, linear in position and slerp in rotation; None outside the span.");
}

}  // namespace omniprof::python
