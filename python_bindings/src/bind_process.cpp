// SPDX-License-Identifier: BSD-3-Clause
// The `omniprof process` pipeline, whole or a frame range at a time (omniprof.distributed).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <optional>

#include "bindings.hpp"
#include "frame_record.hpp"
#include "interruptible.hpp"
#include "odometry_records.hpp"
#include "omniprof/calibration/refined_process.hpp"
#include "omniprof/core/cloud_point.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/frame_range.hpp"
#include "omniprof/io/cloud_writer.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/process.hpp"

namespace omniprof::python {
namespace {

// Collects a range's points and frames for the caller, in the order the pipeline writes them.
class VectorWriter final : public CloudWriter {
 public:
  void begin_frame(const CloudFrame& frame) override { frames_.push_back(frame_record(frame)); }
  void write(std::span<const CloudPoint> points) override {
    points_.insert(points_.end(), points.begin(), points.end());
    frames_.back().points += points.size();  // the pipeline begins every frame it writes
    CloudWriter::points_ += points.size();
  }
  void commit() override {}
  std::vector<CloudPoint> take_points() { return std::move(points_); }
  std::vector<FrameRecord> take_frames() { return std::move(frames_); }

 private:
  std::vector<CloudPoint> points_;
  std::vector<FrameRecord> frames_;
};

// The vector becomes the array's memory: a range's results are not copied again.
template <typename T>
py::array_t<T> adopt(std::vector<T> items) {
  auto* owned = new std::vector<T>(std::move(items));
  const py::capsule free(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(static_cast<py::ssize_t>(owned->size()), owned->data(), free);
}

// The keys of `omniprof process --json` (docs/cli.md).
py::dict summary_dict(const ProcessSummary& s) {
  py::dict d;
  d["frames"] = s.frames;
  d["points"] = s.points;
  d["skipped_frames"] = s.skipped_frames;
  d["processed_frames"] = s.processed_frames;
  d["incomplete_frames"] = s.incomplete_frames;
  d["filtered_points"] = s.filtered_points;
  d["invalid_points"] = s.invalid_points;
  d["rays_in_fan"] = s.rays_in_fan;
  d["rays_with_peak"] = s.rays_with_peak;
  d["min_frame_coverage"] = s.min_frame_coverage;
  d["ignored_tail"] = s.ignored_tail;
  d["threads"] = s.threads;
  d["seconds"] = s.seconds;
  d["fps"] = s.fps;
  return d;
}

ProcessOptions pipeline_options(std::optional<double> max_range_sigma, int threads) {
  ProcessOptions o;
  if (max_range_sigma) o.reconstruction.max_range_sigma = *max_range_sigma;
  o.threads = threads;
  return o;
}

/// Runs the pipeline with the GIL released; Ctrl-C raises KeyboardInterrupt within a frame
/// (or a correspondence search of the refinement) instead of after the whole dataset.
template <class Run>
ProcessSummary run_process(ProcessOptions& o, Run&& run) {
  std::atomic<bool> stop{false};
  o.stop = &stop;
  return run_interruptible(stop, [&] { return run(o); });
}

// process(refine=True): the summary with the `refinement` object of `process --refine --json`.
py::dict process_refined_dict(ProcessOptions& o, RefinedProcessOptions refined) {
  RefinedProcessResult result;
  const ProcessSummary s = run_process(o, [&](const ProcessOptions& run) {
    result = process_refined(run, refined);
    return result.summary;
  });
  py::dict d = summary_dict(s);
  d["refinement"] = py::module_::import("json").attr("loads")(refiner_report_json(result.report));
  return d;
}

}  // namespace

void bind_process(py::module_& m) {
  m.def(
      "process",
      [](const std::filesystem::path& dataset, const std::vector<std::filesystem::path>& outputs,
         std::optional<std::filesystem::path> sensor, std::optional<double> max_range_sigma, int threads,
         bool organized, const std::string& color, const std::string& crs, bool refine,
         std::optional<std::filesystem::path> trajectory, std::optional<RefinerOptions> refiner) {
        ProcessOptions o = pipeline_options(max_range_sigma, threads);
        o.dataset = dataset;
        o.outputs = outputs;
        o.sensor = std::move(sensor);
        o.cloud.organized = organized;
        o.cloud.color = parse_cloud_color(color);
        o.cloud.crs = crs;
        if (refine) {
          RefinedProcessOptions r;
          if (refiner) r.refiner = *refiner;
          if (trajectory) r.trajectory = *trajectory;
          return process_refined_dict(o, r);
        }
        if (trajectory || refiner)
          throw ConfigError(trajectory ? "trajectory" : "refiner", "needs refine=True");
        return summary_dict(run_process(o, [](const ProcessOptions& run) { return process_dataset(run); }));
      },
      py::arg("dataset"), py::arg("outputs"), py::arg("sensor") = py::none(),
      py::arg("max_range_sigma") = py::none(), py::arg("threads") = 0, py::arg("organized") = false,
      py::arg("color") = "none", py::arg("crs") = "", py::arg("refine") = false,
      py::arg("trajectory") = py::none(), py::arg("refiner") = py::none(),
      "`omniprof process`: a dataset to clouds (.obj, .ply, .pcd, .las, .mcap by extension), committed "
      "atomically, with its --organized, --color and --crs; returns the summary of `process --json`. "
      "refine=True corrects the odometry first (RefinerOptions `refiner`; the refined trajectory written to "
      "`trajectory` if given) and adds its `refinement` report. The GIL "
      "is released; Ctrl-C raises KeyboardInterrupt within a frame and leaves no output.");
  m.def(
      "process_frames",
      [](const DatasetReader& reader, std::size_t begin, std::size_t end,
         std::optional<double> max_range_sigma, int threads) {
        ProcessOptions o = pipeline_options(max_range_sigma, threads);
        o.frames = FrameRange{begin, end};
        VectorWriter sink;
        CloudWriter* const sinks[] = {&sink};
        const ProcessSummary s =
            run_process(o, [&](const ProcessOptions& run) { return process_frames(reader, run, sinks); });
        return py::make_tuple(adopt(sink.take_points()), adopt(sink.take_frames()), summary_dict(s));
      },
      py::arg("reader"), py::arg("begin"), py::arg("end"), py::arg("max_range_sigma") = py::none(),
      py::arg("threads") = 1,
      "Frames [begin, end) of a DatasetReader through the process pipeline -> (point_dtype array, "
      "frame_dtype "
      "array, summary): exactly the points `process` writes for those frames, in its order, and the frames "
      "it "
      "begins (index, timestamp_ns, world_base, points: skipped frames have none). The GIL is released.");
  m.def(
      "process_frames_refined",
      [](const DatasetReader& reader, std::optional<double> max_range_sigma, int threads,
         std::optional<RefinerOptions> refiner) {
        ProcessOptions o = pipeline_options(max_range_sigma, threads);
        RefinedProcessOptions r;
        if (refiner) r.refiner = *refiner;
        r.refiner.threads = std::max(1, threads);
        VectorWriter sink;
        CloudWriter* const sinks[] = {&sink};
        RefinedProcessResult result;
        run_process(o, [&](const ProcessOptions& run) {
          result = process_frames_refined(reader, run, r, sinks);
          return result.summary;
        });
        py::dict summary = summary_dict(result.summary);
        summary["refinement"] = py::module_::import("json").attr("loads")(refiner_report_json(result.report));
        return py::make_tuple(adopt(sink.take_points()), adopt(sink.take_frames()), summary,
                              odometry_records(result.trajectory));
      },
      py::arg("reader"), py::arg("max_range_sigma") = py::none(), py::arg("threads") = 1,
      py::arg("refiner") = py::none(),
      "A whole DatasetReader through `process --refine` -> (point_dtype array, frame_dtype array, summary "
      "with its `refinement` report, trajectory as odometry_dtype records): the points and refined "
      "trajectory `process --refine` writes, for the caller to write. The GIL is released; Ctrl-C raises "
      "KeyboardInterrupt within a frame or a correspondence search.");
  m.def(
      "split_frames",
      [](std::size_t frames, std::size_t frames_per_task) {
        std::vector<std::pair<std::size_t, std::size_t>> out;
        for (const FrameRange& r : split_frames(frames, frames_per_task)) out.emplace_back(r.begin, r.end);
        return out;
      },
      py::arg("frames"), py::arg("frames_per_task"),
      "[(begin, end), ...] covering frames 0..frames-1 in order, frames_per_task each (the last shorter); a "
      "frame is one frames.raw record or one image file.");
}

}  // namespace omniprof::python
