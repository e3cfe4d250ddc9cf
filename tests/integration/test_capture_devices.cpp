// SPDX-License-Identifier: BSD-3-Clause
// The instrument end to end (issue: lasers and live odometry in the capture app):
// `omniprof capture` as a child process records the virtual sensor's corridor drive shown by
// Aravis's GigE fake camera, with a CUBE laser simulated on a pseudo-terminal and the robot's
// odometry streamed over TCP, all on 127.0.0.1 in this test's own network namespace
// (support/netns_run.sh). The registered cloud must meet the corridor acceptance, and the
// laser must be off at the end of every way the capture can end.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "fake_gv_camera.hpp"
#include "laser_simulator.hpp"
#include "omniprof/core/clock.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/odometry.hpp"
#include "omniprof/io/sensor_file.hpp"
#include "omniprof/sim/cloud_error.hpp"
#include "omniprof/sim/scene_truth.hpp"
#include "omniprof/sim/sim_source.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

extern char** environ;

using namespace omniprof;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr int kSceneFrames = 8;
constexpr std::uint32_t kLine2Source = 0x420 + 2 * 4;  // LineSource[Line2] in omniprof-fake-camera.xml

/// The robot's controller: a TCP server sending T_world_base lines (docs/odometry.md) at
/// 50 Hz and at once whenever the pose changes, each stamped with this host's clock when
/// it was taken, so the stream is in strictly increasing time.
class OdometryServer {
 public:
  OdometryServer() {
    listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(listener_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listener_, 2) != 0) {
      throw std::runtime_error("cannot listen on 127.0.0.1");
    }
    socklen_t len = sizeof a;
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { run(); });
  }
  ~OdometryServer() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
    ::close(listener_);
  }
  int port() const { return port_; }
  /// A stalled link: nothing is sent (and what would have been is lost) while paused.
  void pause(bool paused) {
    const std::lock_guard lock(mutex_);
    paused_ = paused;
  }
  /// The robot is at `pose` from now on (stop-and-go: it holds still between frames).
  void set_pose(const Eigen::Isometry3d& pose) {
    {
      const std::lock_guard lock(mutex_);
      pose_ = pose;
      queue_.push_back(line(monotonic_now_ns()));
    }
    changed_.notify_all();
  }

 private:
  std::string line(std::int64_t t) const {  // under mutex_
    const Eigen::Vector3d p = pose_.translation();
    const Eigen::Quaterniond q(pose_.rotation());
    char text[256];
    std::snprintf(text, sizeof text, "%lld,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
                  static_cast<long long>(t), p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
    return text;
  }
  void run() {
    for (;;) {
      {
        const std::lock_guard lock(mutex_);
        if (stop_) return;
      }
      pollfd pfd{listener_, POLLIN, 0};
      if (::poll(&pfd, 1, 100) <= 0) continue;
      const int client = ::accept(listener_, nullptr, nullptr);
      if (client < 0) continue;
      bool up = true;
      while (up) {
        std::deque<std::string> out;
        {
          std::unique_lock lock(mutex_);
          changed_.wait_for(lock, 20ms, [&] { return stop_ || !queue_.empty(); });
          if (stop_) break;
          if (queue_.empty()) queue_.push_back(line(monotonic_now_ns()));
          out.swap(queue_);
          if (paused_) out.clear();
        }
        for (const std::string& l : out) {
          if (::send(client, l.data(), l.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(l.size())) up = false;
        }
      }
      ::close(client);
    }
  }

  int listener_ = -1;
  int port_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  std::deque<std::string> queue_;
  bool stop_ = false;
  bool paused_ = false;
  std::thread thread_;
};

struct Child {
  pid_t pid = -1;
};

Child spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  Child c;
  EXPECT_EQ(posix_spawnp(&c.pid, argv[0], &actions, nullptr, argv.data(), environ), 0) << argv[0];
  posix_spawn_file_actions_destroy(&actions);
  return c;
}

/// Exit status (or 128 + signal); -1 and the child killed when it outlives `limit`.
int wait_exit(const Child& c, std::chrono::seconds limit = 90s) {
  const auto until = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (::waitpid(c.pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(20ms);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t frame_rows(const fs::path& dataset) {
  std::ifstream in(dataset / "frames.csv");
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n > 0 ? n - 1 : 0;
}

class CaptureDevices : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omniprof_capture_devices_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    sim_.emplace(simulation_config_from_options("corridor", {{"frames", std::to_string(kSceneFrames)}}));
    const SensorConfig& sensor = sim_->true_sensor();
    test::FakeCameraSetup setup{OMNIPROF_TEST_DATA "/omniprof-fake-camera.xml", sensor.camera.width,
                                sensor.camera.height};
    for (std::size_t k = 0; k < sim_->frame_count(); ++k) {
      setup.images.emplace_back(sim_->frame_bytes());
      sim_->render(k, setup.images.back().data(), sensor.camera.width);
    }
    // The fake shows image (id % n) for frame id; the robot is at that frame's pose then.
    setup.on_paint = [this](std::uint64_t id) { odometry_.set_pose(sim_->base_pose(id % kSceneFrames)); };
    odometry_.set_pose(sim_->base_pose(1));  // the fresh camera's first frame id is 1
    std::ofstream(dir_ / "truth.json") << sim_->truth_json();
    save_sensor_config(sensor, dir_ / "sensor.json");  // the sensor the frames were rendered with
    camera_.emplace(setup);
  }
  void TearDown() override {
    camera_.reset();
    fs::remove_all(dir_);
  }

  std::vector<std::string> capture_args(const std::vector<std::string>& extra) const {
    const SensorConfig& s = sim_->true_sensor();
    // A lost camera: no reconnection before --lost-timeout.
    const std::string camera =
        "aravis:127.0.0.1?packet_socket=false&packet_size=" + std::to_string(test::kLoopbackPacketSize) +
        "&width=" + std::to_string(s.camera.width) + "&height=" + std::to_string(s.camera.height) +
        "&reconnect_min_ms=5000&reconnect_max_ms=5000";
    std::vector<std::string> a = {OMNIPROF_CLI,
                                  "capture",
                                  camera,
                                  "--config",
                                  (dir_ / "sensor.json").string(),
                                  "--mode",
                                  "software",
                                  "--rate",
                                  "5",
                                  "--output",
                                  (dir_ / "d").string(),
                                  "--laser",
                                  "serial:" + laser_.slave_path() + "?protocol=cube",
                                  "--odometry",
                                  "tcp://127.0.0.1:" + std::to_string(odometry_.port()) + "?sync_ms=60",
                                  "--lost-timeout",
                                  "1",
                                  "--json"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  Child start(const std::vector<std::string>& args) {
    return spawn(args, dir_ / "out.json", dir_ / "err.txt");
  }

  /// Blocks until the child recorded `frames` frames with the laser on.
  void wait_recording(std::size_t frames) {
    const auto until = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < until &&
           !(laser_.emission() && frame_rows(dir_ / "d") >= frames)) {
      std::this_thread::sleep_for(20ms);
    }
    ASSERT_TRUE(laser_.emission()) << "the laser never came on: " << read_text(dir_ / "err.txt");
    ASSERT_GE(frame_rows(dir_ / "d"), frames) << read_text(dir_ / "err.txt");
  }

  nlohmann::json output() const {
    const std::string text = read_text(dir_ / "out.json");
    EXPECT_FALSE(text.empty()) << "no JSON on stdout; stderr: " << read_text(dir_ / "err.txt");
    return text.empty() ? nlohmann::json::object() : nlohmann::json::parse(text);
  }

  /// The laser is off now, it was switched on, and the last emission command was off.
  void expect_laser_off(const char* path, std::size_t lasers_in_group = 1) {
    SCOPED_TRACE(path);
    EXPECT_FALSE(laser_.emission());
    const std::vector<std::string> c = laser_.commands();
    EXPECT_NE(std::find(c.begin(), c.end(), "L=1"), c.end()) << "never switched on";
    const auto last =
        std::find_if(c.rbegin(), c.rend(), [](const std::string& s) { return s.starts_with("L="); });
    ASSERT_NE(last, c.rend());
    EXPECT_EQ(*last, "L=0");
    // The dataset says so too (lasers.json: the identity, and the last event off and confirmed).
    const nlohmann::json lasers = nlohmann::json::parse(read_text(dir_ / "d" / "lasers.json"));
    ASSERT_EQ(lasers["lasers"].size(), lasers_in_group);
    EXPECT_FALSE(lasers["lasers"][0]["serial"].get<std::string>().empty());
    ASSERT_FALSE(lasers["events"].empty());
    EXPECT_EQ(lasers["events"].front()["state"], "on");
    EXPECT_EQ(lasers["events"].back()["state"], "off");
    EXPECT_TRUE(lasers["events"].back()["confirmed"].get<bool>());
  }

  /// Mid-recording `signal`: exit 0, stopped, the laser switched off by the signal watcher.
  void stops_cleanly_on(int signal, const std::string& name, const std::vector<std::string>& more = {}) {
    std::vector<std::string> extra = {"--duration", "60"};
    extra.insert(extra.end(), more.begin(), more.end());
    const Child c = start(capture_args(extra));
    wait_recording(2);
    const bool line = !more.empty();
    if (line) EXPECT_EQ(camera_->read_register(kLine2Source), 1u) << "Line2 not strobing while acquiring";
    ::kill(c.pid, signal);
    ASSERT_EQ(wait_exit(c), 0) << read_text(dir_ / "err.txt");
    EXPECT_TRUE(output()["stopped"].get<bool>());
    if (line) EXPECT_EQ(camera_->read_register(kLine2Source), 0u) << "Line2 still driven after the capture";
    expect_laser_off(name.c_str(), line ? 2 : 1);
    const nlohmann::json lasers = nlohmann::json::parse(read_text(dir_ / "d/lasers.json"));
    bool by_signal = false;
    for (const auto& ev : lasers["events"]) by_signal = by_signal || ev["cause"] == name;
    EXPECT_TRUE(by_signal) << "the signal watcher did not switch the laser off";
  }

  fs::path dir_;
  std::optional<VirtualSensor> sim_;
  omniprof::testing::LaserSimulator laser_{omniprof::testing::LaserDialect::Cube};
  OdometryServer odometry_;
  std::optional<test::FakeGvCamera> camera_;
};

}  // namespace

TEST_F(CaptureDevices, RegisteredCloudMeetsTheCorridorAcceptanceAndTheLaserEndsOff) {
  const Child c = start(
      capture_args({"--frames", std::to_string(kSceneFrames), "--cloud", (dir_ / "d/cloud.ply").string()}));
  ASSERT_EQ(wait_exit(c), 0) << read_text(dir_ / "err.txt");
  const nlohmann::json out = output();
  EXPECT_EQ(out["frames"], kSceneFrames);
  EXPECT_EQ(out["profiles"], kSceneFrames);
  EXPECT_EQ(out["unposed"], 0) << "frames not matched to odometry";
  EXPECT_EQ(out["odometry"]["matched"], kSceneFrames);
  EXPECT_EQ(out["odometry"]["unmatched"], 0);
  EXPECT_GT(out["odometry"]["samples"].get<int>(), kSceneFrames);
  EXPECT_FALSE(out["laser"]["on"].get<bool>());
  EXPECT_TRUE(out["laser"]["off_confirmed"].get<bool>());
  EXPECT_NE(read_text(dir_ / "err.txt").find("laser ON 1/1"), std::string::npos)
      << "no laser state in the progress line";
  expect_laser_off("normal end");

  // Frame ids 1..n show images 1..n-1, 0: each frame of the drive once, at its true pose.
  DatasetReader recorded(dir_ / "d");
  ASSERT_EQ(recorded.size(), static_cast<std::size_t>(kSceneFrames));
  std::vector<bool> complete(kSceneFrames, false);
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    complete[recorded.info(k).index % kSceneFrames] = recorded.info(k).status == FrameStatus::Ok;
  }
  std::vector<CloudPoint> points;
  std::vector<std::size_t> per_frame(kSceneFrames, 0);
  for (CloudPoint p : read_cloud(dir_ / "d/cloud.ply")) {
    p.frame %= kSceneFrames;
    if (!complete[p.frame]) continue;
    ++per_frame[p.frame];
    points.push_back(p);
  }
  // A loaded loopback loses packets of 4 MB frames (counted, never hidden): the acceptance
  // is judged on the complete ones, and there must be some.
  ASSERT_GE(std::count(complete.begin(), complete.end(), true), 1);
  const SceneTruth truth = SceneTruth::load(dir_ / "truth.json");
  const CloudError e = evaluate_cloud(points, truth);
  EXPECT_LE(e.rms, 0.2e-3);
  EXPECT_LE(e.p99, 1e-3);
  for (int k = 0; k < kSceneFrames; ++k) {
    if (!complete[k]) continue;
    EXPECT_GE(static_cast<double>(per_frame[k]), 0.99 * truth.frames()[k].rays_visible)
        << "coverage of frame " << k;
  }

  // The odometry used: odometry.csv (one pose per matched frame, at its timestamp_ns) and
  // every frame's match in frame_poses.csv.
  const std::vector<PoseSample> used = read_odometry_csv(dir_ / "d/odometry.csv");
  ASSERT_EQ(used.size(), static_cast<std::size_t>(kSceneFrames));
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    EXPECT_EQ(used[k].timestamp_ns, recorded.info(k).device_timestamp_ns);
    const Eigen::Isometry3d expected = sim_->base_pose(recorded.info(k).index % kSceneFrames);
    EXPECT_LT((used[k].position - expected.translation()).norm(), 1e-9) << "frame " << k;
  }
  const std::string table = read_text(dir_ / "d/frame_poses.csv");
  EXPECT_EQ(table.rfind("index,timestamp_ns,host_timestamp_ns,odometry,", 0), 0u);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), kSceneFrames + 1);
  EXPECT_EQ(table.find("unsynchronised"), std::string::npos);

  // Processed again afterwards, the dataset gives the live cloud: same poses, no frame skipped.
  const Child again = spawn(
      {OMNIPROF_CLI, "process", (dir_ / "d").string(), "--output", (dir_ / "again.ply").string(), "--json"},
      dir_ / "process.json", dir_ / "process.txt");
  ASSERT_EQ(wait_exit(again), 0) << read_text(dir_ / "process.txt");
  const nlohmann::json processed = nlohmann::json::parse(read_text(dir_ / "process.json"));
  EXPECT_EQ(processed["skipped_frames"], 0);
  EXPECT_EQ(processed["points"], out["points"]);
}

// The odometry link stalls for a second mid-capture: the frames taken meanwhile are flagged
// (frame_poses.csv), counted and kept out of the cloud; the others are matched as before.
TEST_F(CaptureDevices, FramesDuringAnOdometryStallAreFlaggedNotMerged) {
  const Child c = start(capture_args({"--frames", "10", "--cloud", (dir_ / "d/cloud.ply").string()}));
  wait_recording(2);
  odometry_.pause(true);
  std::this_thread::sleep_for(1s);
  odometry_.pause(false);
  ASSERT_EQ(wait_exit(c), 0) << read_text(dir_ / "err.txt");
  const nlohmann::json out = output();
  EXPECT_GE(out["unposed"].get<int>(), 2) << out.dump();
  EXPECT_EQ(out["odometry"]["unmatched"], out["unposed"]);
  EXPECT_GE(out["odometry"]["gaps"].get<int>(), 1);
  EXPECT_GE(out["odometry"]["matched"].get<int>(), 4);

  std::set<std::uint64_t> flagged;
  std::ifstream table(dir_ / "d/frame_poses.csv");
  std::string row;
  std::getline(table, row);
  while (std::getline(table, row)) {
    const auto comma = row.find(',');
    if (row.find(",matched,") == std::string::npos) flagged.insert(std::stoull(row.substr(0, comma)));
  }
  EXPECT_EQ(flagged.size(), out["unposed"].get<std::size_t>());
  for (const CloudPoint& p : read_cloud(dir_ / "d/cloud.ply")) {
    ASSERT_EQ(flagged.count(p.frame), 0u) << "frame " << p.frame << " was flagged but is in the cloud";
  }
  expect_laser_off("normal end after a stall");
}

// A robot with only a track encoder: its counter on a serial line (here a pseudo-terminal
// fed by the test, host-stamped), each frame associated with its encoder count.
TEST_F(CaptureDevices, EncoderCountsAreRecordedPerFrame) {
  termios raw{};
  cfmakeraw(&raw);
  int master = -1;
  int slave = -1;
  std::array<char, 128> name{};
  ASSERT_EQ(::openpty(&master, &slave, name.data(), &raw, nullptr), 0);
  std::atomic<bool> done{false};
  std::thread counter([&] {  // 1000 ticks a second, a reading every 10 ms
    for (long ticks = 0; !done.load(); ticks += 10) {
      const std::string line = std::to_string(ticks) + "\n";
      if (::write(master, line.data(), line.size()) < 0) return;
      std::this_thread::sleep_for(10ms);
    }
  });
  const Child c =
      start({OMNIPROF_CLI, "capture", "sim:corridor?frames=6&rate=10", "--output", (dir_ / "d").string(),
             "--odometry", std::string("serial:") + name.data() + "?mm_per_tick=0.5&clock=host", "--json",
             "--quiet"});
  const int status = wait_exit(c);
  done.store(true);
  counter.join();
  ::close(master);
  ::close(slave);
  ASSERT_EQ(status, 0) << read_text(dir_ / "err.txt");
  EXPECT_EQ(output()["odometry"]["matched"], 6);
  std::ifstream table(dir_ / "d/frame_poses.csv");
  std::string row;
  std::getline(table, row);
  ASSERT_EQ(row.substr(row.rfind(',') + 1), "encoder_ticks");
  double previous = -1;
  int rows = 0;
  while (std::getline(table, row)) {
    ++rows;
    const std::string ticks = row.substr(row.rfind(',') + 1);
    ASSERT_FALSE(ticks.empty()) << row;
    const double t = std::stod(ticks);
    EXPECT_GT(t, previous) << "the robot only moves forward";
    previous = t;
    // The pose is the count's distance along x: 0.5 mm a tick.
    const auto x_at = [&] {
      std::size_t p = 0;
      for (int i = 0; i < 6; ++i) p = row.find(',', p) + 1;
      return std::stod(row.substr(p));
    };
    EXPECT_NEAR(x_at(), t * 0.5e-3, 3e-6) << row;  // ticks are written to 0.01
  }
  EXPECT_EQ(rows, 6);
}

TEST_F(CaptureDevices, SigintStopsCleanlyWithTheLaserOff) { stops_cleanly_on(SIGINT, "SIGINT"); }

// With a second laser on the camera's own output line: both switch as one group.
TEST_F(CaptureDevices, SigtermStopsCleanlyWithBothLasersOff) {
  stops_cleanly_on(SIGTERM, "SIGTERM", {"--laser", "camera-line:Line2"});
}

// RLIMIT_FSIZE stands in for a full disk: frames.raw (4 MB a frame) reaches 6 MB on the
// second frame; the small files that say what happened still fit.
TEST_F(CaptureDevices, DiskFullEndsWithAnErrorAndTheLaserOff) {
  std::vector<std::string> args = capture_args({"--duration", "60"});
  args.insert(args.begin(), {"prlimit", "--fsize=6000000"});
  const Child c = start(args);
  EXPECT_EQ(wait_exit(c), 1) << read_text(dir_ / "err.txt");
  const nlohmann::json out = output();
  ASSERT_TRUE(out.contains("error"));
  EXPECT_GE(out["frames"].get<int>(), 1);
  EXPECT_NE(read_text(dir_ / "err.txt").find("intact"), std::string::npos);
  expect_laser_off("disk full");
}

// The camera powered off mid-capture and never back: the capture gives up after
// --lost-timeout, with an error, and the laser off.
TEST_F(CaptureDevices, CameraLostForGoodEndsWithAnErrorAndTheLaserOff) {
  const Child c = start(capture_args({"--duration", "60"}));
  wait_recording(2);
  camera_->stop();
  EXPECT_EQ(wait_exit(c), 1) << read_text(dir_ / "err.txt");
  const nlohmann::json out = output();
  ASSERT_TRUE(out.contains("error"));
  EXPECT_NE(out["error"].get<std::string>().find("lost"), std::string::npos) << out.dump();
  EXPECT_GE(out["gaps"].size(), 1u);
  expect_laser_off("camera lost");
}
