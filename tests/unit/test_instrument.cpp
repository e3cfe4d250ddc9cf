// SPDX-License-Identifier: BSD-3-Clause
// The Instrument with the virtual sensor and our own LaserSwitch / PoseFeed test doubles:
// the lasers on exactly while acquiring and every switch in lasers.json, every frame's pose
// in frame_poses.csv, the source's own odometry in odometry.csv, and each way a capture ends.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "omniprof/acquisition/instrument.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/odometry.hpp"
#include "omniprof/sim/sim_source.hpp"

namespace omniprof {
namespace {

namespace fs = std::filesystem;

const bool kSchemesRegistered = (register_sim_source(), true);

/// Lasers that only remember: on between start() and stop(), as a real group is.
class FakeLaserSwitch final : public LaserSwitch {
 public:
  bool refuse_on = false;
  bool fail_off = false;
  bool emitting = false;
  int starts = 0;
  int stops = 0;
  int emergencies = 0;

  const std::vector<LaserDevice>& devices() const override { return devices_; }
  void start() override {
    ++starts;
    if (refuse_on) throw DeviceError("fake laser: interlock open");
    emitting = true;
  }
  bool stop() noexcept override {
    ++stops;
    emitting = fail_off;
    return !fail_off;
  }
  bool emergency_off() noexcept override {
    ++emergencies;
    emitting = false;
    return true;
  }
  LaserSwitchStatus status() noexcept override { return {1, emitting ? 1U : 0U, 0, 0, {}}; }
  std::string error() const override { return fail_off ? "fake laser: no reply to off" : ""; }

 private:
  std::vector<LaserDevice> devices_{{"fake:0", "fake laser", "FAKE-1", "S123", "1.0"}};
};

/// Odometry that places frame k at x = k cm; every third frame has no pose (not yet).
class FakePoseFeed final : public PoseFeed {
 public:
  std::string describe() const override { return "fake:odometry"; }
  bool wait_ready(std::chrono::milliseconds) override { return ready; }
  FramePose pose_for(const FrameInfo& frame) override {
    FramePose p;
    if (frame.index % 3 == 2) {
      p.match.status = MatchStatus::NotYet;
      p.match.before_ns = 5;
    } else {
      p.match.status = MatchStatus::Matched;
      p.match.pose =
          Eigen::Translation3d(0.01 * static_cast<double>(frame.index), 0, 0) * Eigen::Isometry3d::Identity();
      p.encoder_ticks = 10.0 * static_cast<double>(frame.index);
      ++matched;
    }
    return p;
  }
  PoseFeedHealth health() const override {
    PoseFeedHealth h;
    h.connected = true;
    h.matched = matched;
    h.sync_threshold_ns = 40'000'000;
    return h;
  }
  bool ready = true;
  std::uint64_t matched = 0;
};

class InstrumentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omniprof_instrument_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  InstrumentOptions options(std::uint64_t frames) const {
    InstrumentOptions o;
    o.capture.output = dir_ / "d";
    o.capture.max_frames = frames;
    return o;
  }
  nlohmann::json lasers_json() const {
    std::ifstream in(dir_ / "d" / "lasers.json");
    return nlohmann::json::parse(in);
  }
  std::vector<std::string> frame_pose_rows() const {
    std::ifstream in(dir_ / "d" / "frame_poses.csv");
    std::vector<std::string> rows;
    for (std::string line; std::getline(in, line);) rows.push_back(line);
    return rows;
  }

  fs::path dir_;
};

TEST_F(InstrumentTest, LasersOnOnlyWhileAcquiringAndEverySwitchInLasersJson) {
  auto lasers = std::make_unique<FakeLaserSwitch>();
  FakeLaserSwitch* fake = lasers.get();
  Instrument instrument(open_source("sim:board?frames=4"), std::move(lasers));
  InstrumentOptions o = options(0);
  o.capture.progress_interval_s = 0;  // a report every turn of the recording loop
  std::size_t reports = 0;
  std::size_t reports_on = 0;
  o.progress = [&](const InstrumentHealth& p) {
    ++reports;
    reports_on += p.laser && p.laser->on && p.laser->status.emitting == 1;
  };
  const InstrumentHealth h = instrument.capture(o);
  EXPECT_GT(reports, 0U);
  EXPECT_EQ(reports_on, reports);  // on while acquiring, and reported so
  EXPECT_EQ(h.capture.frames, 4U);
  EXPECT_EQ(fake->starts, 1);
  EXPECT_EQ(fake->stops, 1);
  EXPECT_FALSE(fake->emitting);
  ASSERT_TRUE(h.laser.has_value());
  EXPECT_FALSE(h.laser->on);
  EXPECT_EQ(h.laser->events, 2U);
  EXPECT_TRUE(h.laser->off_confirmed);

  const nlohmann::json doc = lasers_json();
  ASSERT_EQ(doc["lasers"].size(), 1U);
  EXPECT_EQ(doc["lasers"][0]["model"], "FAKE-1");
  EXPECT_EQ(doc["lasers"][0]["serial"], "S123");
  EXPECT_EQ(doc["lasers"][0]["uri"], "fake:0");
  ASSERT_EQ(doc["events"].size(), 2U);
  EXPECT_EQ(doc["events"][0]["state"], "on");
  EXPECT_EQ(doc["events"][0]["cause"], "acquisition start");
  EXPECT_EQ(doc["events"][1]["state"], "off");
  EXPECT_EQ(doc["events"][1]["cause"], "acquisition end");
  EXPECT_TRUE(doc["events"][1]["confirmed"].get<bool>());
  EXPECT_LE(doc["events"][0]["host_timestamp_ns"].get<std::int64_t>(),
            doc["events"][1]["host_timestamp_ns"].get<std::int64_t>());
  EXPECT_TRUE(doc["off_confirmed"].get<bool>());
  EXPECT_FALSE(doc.contains("on"));
  // The frames were taken between the two switches.
  DatasetReader reader(dir_ / "d");
  ASSERT_EQ(reader.size(), 4U);
  EXPECT_GE(reader.info(0).host_timestamp_ns, doc["events"][0]["host_timestamp_ns"].get<std::int64_t>());
  EXPECT_LE(reader.info(3).host_timestamp_ns, doc["events"][1]["host_timestamp_ns"].get<std::int64_t>());
}

TEST_F(InstrumentTest, EveryFramesPoseInFramePosesCsvAndTheMatchedOnesInOdometryCsv) {
  auto feed = std::make_unique<FakePoseFeed>();
  Instrument instrument(open_source("sim:board?frames=6"), nullptr, std::move(feed));
  const InstrumentHealth h = instrument.capture(options(0));
  EXPECT_EQ(h.capture.frames, 6U);
  EXPECT_EQ(h.capture.unposed, 2U);  // frames 2 and 5: kept out of the cloud
  ASSERT_TRUE(h.odometry.has_value());
  EXPECT_EQ(h.odometry->source, "fake:odometry");
  EXPECT_EQ(h.odometry->feed.matched, 4U);

  const std::vector<std::string> rows = frame_pose_rows();
  ASSERT_EQ(rows.size(), 7U);
  EXPECT_EQ(
      rows[0],
      "index,timestamp_ns,host_timestamp_ns,odometry,before_ns,after_ns,x,y,z,qw,qx,qy,qz,encoder_ticks");
  DatasetReader reader(dir_ / "d");
  for (std::size_t k = 0; k < 6; ++k) {
    const FrameInfo& info = reader.info(k);
    const std::string start =
        fmt::format("{},{},{},", info.index, info.device_timestamp_ns, info.host_timestamp_ns);
    EXPECT_EQ(rows[k + 1].rfind(start, 0), 0U) << rows[k + 1];
    if (info.index % 3 == 2) {
      EXPECT_EQ(rows[k + 1], start + "not_yet,5,-1,,,,,,,,");
    } else {
      EXPECT_EQ(rows[k + 1], start + fmt::format("matched,-1,-1,{:.9g},0,0,1,0,0,0,{:.2f}",
                                                 0.01 * static_cast<double>(info.index),
                                                 10.0 * static_cast<double>(info.index)));
    }
  }
  // odometry.csv: the poses the matched frames got, at their device timestamps.
  const std::vector<PoseSample> used = read_odometry_csv(dir_ / "d" / "odometry.csv");
  ASSERT_EQ(used.size(), 4U);
  EXPECT_EQ(used[0].timestamp_ns, reader.info(0).device_timestamp_ns);
  EXPECT_NEAR(used[3].position.x(), 0.04, 1e-12);  // frame 4
}

TEST_F(InstrumentTest, WithoutLiveOdometryTheSourcesOwnGoesIntoTheDataset) {
  auto source = open_source("sim:corridor?frames=3");
  const std::vector<PoseSample> own(source->odometry().begin(), source->odometry().end());
  ASSERT_FALSE(own.empty());
  Instrument instrument(std::move(source));
  const InstrumentHealth h = instrument.capture(options(0));
  EXPECT_EQ(h.capture.frames, 3U);
  EXPECT_FALSE(h.laser.has_value());
  EXPECT_FALSE(h.odometry.has_value());
  const std::vector<PoseSample> written = read_odometry_csv(dir_ / "d" / "odometry.csv");
  ASSERT_EQ(written.size(), own.size());
  EXPECT_EQ(written.back().timestamp_ns, own.back().timestamp_ns);
  EXPECT_FALSE(fs::exists(dir_ / "d" / "lasers.json"));
  EXPECT_FALSE(fs::exists(dir_ / "d" / "frame_poses.csv"));
  // The health report is the object `capture --json` prints.
  const nlohmann::json report = nlohmann::json::parse(health_json(h));
  EXPECT_EQ(report["frames"], 3);
  EXPECT_EQ(report["source"], h.source);
  EXPECT_EQ(report["output"], (dir_ / "d").string());
  EXPECT_FALSE(report.contains("laser"));
}

TEST_F(InstrumentTest, AStopRequestedBeforeCaptureEndsItAtOnceLasersNeverOn) {
  auto lasers = std::make_unique<FakeLaserSwitch>();
  FakeLaserSwitch* fake = lasers.get();
  Instrument instrument(open_source("sim:board?frames=50"), std::move(lasers));
  instrument.request_stop("SIGTERM");
  const InstrumentHealth h = instrument.capture(options(0));
  EXPECT_TRUE(h.capture.stopped);
  EXPECT_EQ(h.capture.frames, 0U);
  EXPECT_EQ(fake->starts, 0);
  EXPECT_EQ(fake->emergencies, 1);
  const nlohmann::json doc = lasers_json();
  ASSERT_EQ(doc["events"].size(), 1U);
  EXPECT_EQ(doc["events"][0]["state"], "off");
  EXPECT_EQ(doc["events"][0]["cause"], "SIGTERM");
  // The request ended that capture only: the next one runs.
  EXPECT_EQ(instrument
                .capture([&] {
                  InstrumentOptions o = options(2);
                  o.capture.overwrite = true;
                  return o;
                }())
                .capture.frames,
            2U);
}

TEST_F(InstrumentTest, LasersThatDoNotConfirmOffAreAnErrorInTheReportAndTheDataset) {
  auto lasers = std::make_unique<FakeLaserSwitch>();
  lasers->fail_off = true;
  Instrument instrument(open_source("sim:board?frames=2"), std::move(lasers));
  const InstrumentHealth h = instrument.capture(options(0));
  EXPECT_EQ(h.capture.frames, 2U);
  EXPECT_EQ(h.capture.error, "fake laser: no reply to off");
  EXPECT_FALSE(h.laser->off_confirmed);
  const nlohmann::json doc = lasers_json();
  EXPECT_FALSE(doc["off_confirmed"].get<bool>());
  EXPECT_EQ(doc["error"], "fake laser: no reply to off");
  EXPECT_FALSE(doc["events"].back()["confirmed"].get<bool>());
}

TEST_F(InstrumentTest, ALaserRefusingOnEndsTheCaptureWithItsErrorAndLasersJson) {
  auto lasers = std::make_unique<FakeLaserSwitch>();
  lasers->refuse_on = true;
  FakeLaserSwitch* fake = lasers.get();
  Instrument instrument(open_source("sim:board?frames=2"), std::move(lasers));
  EXPECT_THROW(instrument.capture(options(0)), DeviceError);
  EXPECT_FALSE(fake->emitting);
  EXPECT_TRUE(lasers_json()["events"].empty());
}

TEST_F(InstrumentTest, OdometryNotReadyIsAWarningAndOptionsOfItsPartsAreRefused) {
  auto feed = std::make_unique<FakePoseFeed>();
  feed->ready = false;
  Instrument instrument(open_source("sim:board?frames=1"), nullptr, std::move(feed));
  InstrumentOptions o = options(0);
  std::vector<std::string> warnings;
  o.warning = [&](const std::string& w) { warnings.push_back(w); };
  instrument.capture(o);
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_NE(warnings[0].find("fake:odometry"), std::string::npos);

  InstrumentOptions bad = options(1);
  bad.capture.pose_for_frame = [](const FrameInfo&) { return std::optional<Eigen::Isometry3d>(); };
  try {
    instrument.capture(bad);
    FAIL() << "pose_for_frame accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "pose_for_frame");
  }
  InstrumentOptions no_extract = options(1);
  no_extract.capture.extract = false;
  EXPECT_THROW(instrument.capture(no_extract), ConfigError);
}

}  // namespace
}  // namespace omniprof
