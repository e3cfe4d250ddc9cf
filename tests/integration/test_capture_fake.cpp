// SPDX-License-Identifier: BSD-3-Clause
// End to end over the real GigE Vision path: the virtual sensor's frames shown by Aravis's
// fake camera on 127.0.0.1, captured by the Aravis driver into a dataset with live
// extraction and a cloud, checked against the virtual sensor's ground truth. Runs in its
// own network namespace (support/netns_run.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "fake_gv_camera.hpp"
#include "omniprof/acquisition/capture_session.hpp"
#include "omniprof/aravis/aravis_source.hpp"
#include "omniprof/core/extractor.hpp"
#include "omniprof/core/reconstruction.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/sensor_file.hpp"
#include "omniprof/sim/sim_source.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

using namespace omniprof;
namespace fs = std::filesystem;

TEST(CaptureFake, VirtualSensorFramesThroughGigEGiveTheTrueCloud) {
  VirtualSensor sim(simulation_config_from_options("board", {{"frames", "1"}}));
  const SensorConfig& sensor = sim.sensor();
  test::FakeCameraSetup setup{OMNIPROF_TEST_DATA "/omniprof-fake-camera.xml", sensor.camera.width,
                              sensor.camera.height};
  setup.images.emplace_back(sim.frame_bytes());
  const FrameView truth_view = sim.render(0, setup.images.back().data(), sensor.camera.width);
  test::FakeGvCamera camera(setup);

  const fs::path dir = fs::temp_directory_path() / ("omniprof_capture_fake_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path sensor_file = dir / "sensor.json";
  save_sensor_config(sim.true_sensor(), sensor_file);  // the sensor the frames were rendered with

  AravisConfig c;
  c.device = test::kFakeAddress;
  c.packet_socket = false;
  c.width = sensor.camera.width;
  c.height = sensor.camera.height;
  c.frame_rate = 5;  // 4 MB frames: leave the loaded loopback time to deliver them whole
  c.packet_size = test::kLoopbackPacketSize;
  c.sensor_file = sensor_file;
  AravisSource source(c);

  CaptureOptions o;
  o.output = dir / "run";
  o.max_frames = 8;
  o.cloud = dir / "cloud.ply";
  const CaptureStats s = run_capture(source, o);
  ASSERT_TRUE(s.error.empty()) << s.error;
  EXPECT_EQ(s.frames, 8u);
  EXPECT_EQ(s.profiles, 8u);

  // The same frame processed directly: the camera path must not change a single point.
  const Extractor extractor(sim.true_sensor());
  const Reconstructor reconstructor(sim.true_sensor());
  std::vector<CloudPoint> direct;
  reconstructor.to_world(extractor.extract(truth_view), Eigen::Isometry3d::Identity(), direct);
  ASSERT_GT(direct.size(), 100u);

  const std::vector<CloudPoint> cloud = read_cloud(*o.cloud);
  DatasetReader recorded(o.output);
  ASSERT_EQ(recorded.size(), 8u);
  EXPECT_EQ(cloud.size(), s.points);
  // Every complete frame contributes exactly the direct cloud (incomplete ones may differ).
  std::size_t complete = 0;
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    if (recorded.info(k).status != FrameStatus::Ok) continue;
    ++complete;
    std::vector<CloudPoint> mine;
    for (const CloudPoint& p : cloud)
      if (p.frame == static_cast<std::uint32_t>(recorded.info(k).index)) mine.push_back(p);
    ASSERT_EQ(mine.size(), direct.size()) << "frame " << recorded.info(k).index;
    for (std::size_t i = 0; i < mine.size(); ++i) {
      EXPECT_EQ(mine[i].ray, direct[i].ray);
      EXPECT_FLOAT_EQ(mine[i].x, direct[i].x);
      EXPECT_FLOAT_EQ(mine[i].y, direct[i].y);
      EXPECT_FLOAT_EQ(mine[i].z, direct[i].z);
    }
  }
  EXPECT_GE(complete, 1u);

  // And the cloud is where the virtual sensor put the board: ranges against the truth.
  const auto truth = sim.ray_truth(0);
  const Eigen::Isometry3d sensor_from_world = sim.true_sensor().mount.inverse();
  double sum = 0;
  double worst = 0;
  int n = 0;
  for (const CloudPoint& p : direct) {
    const auto& t = truth[static_cast<std::size_t>(p.ray)];
    if (!t.hit) continue;
    const Eigen::Vector3d q = sensor_from_world * Eigen::Vector3d(p.x, p.y, p.z);
    const double err = std::hypot(q.x(), q.y()) - t.range;
    sum += err;
    worst = std::max(worst, std::abs(err));
    ++n;
  }
  ASSERT_GT(n, 100);
  EXPECT_LT(std::abs(sum / n), 0.002) << "mean range error, m";
  EXPECT_LT(worst, 0.02) << "worst range error, m";
  fs::remove_all(dir);
}
