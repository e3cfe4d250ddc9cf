// SPDX-License-Identifier: BSD-3-Clause
// Outputs of failed, replaced and interrupted runs (issue 15, "data lost" and "debris"):
// nothing of an old dataset survives its replacement, nothing half written or temporary
// stays after a failure, and what a killed run left is cleaned by the next one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/dataset_writer.hpp"
#include "omniprof/io/process.hpp"
#include "omniprof/io/staged_folder.hpp"
#include "ring_dataset.hpp"

namespace fs = std::filesystem;
using namespace omniprof;
using ::testing::HasSubstr;

namespace {

class BadOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omniprof-bad-outputs-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void touch(const fs::path& file) { std::ofstream(file) << "old\n"; }
  /// The names in `folder`, hidden ones included.
  static std::set<std::string> names(const fs::path& folder) {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(folder)) out.insert(e.path().filename().string());
    return out;
  }
  /// A PID no process has: a child that has exited and been reaped.
  static pid_t dead_pid() {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    return child;
  }
  fs::path dir_;
};

TEST_F(BadOutputs, OverwriteReplacesTheWholeDataset) {
  const test::RingDatasetSpec spec{.frames = 2};
  const fs::path d = dir_ / "d";
  test::write_ring_dataset(d, spec);
  for (const char* stale : {"frame_poses.csv", "truth.json", "odometry.csv", "gaps.csv", "cloud.ply"})
    touch(d / stale);
  {
    DatasetWriterOptions o;
    o.overwrite = true;
    const SensorConfig sensor = test::ring_sensor(spec);
    DatasetWriter writer(d, sensor, o);
    EXPECT_TRUE(fs::exists(d / "sensor.json"));
    EXPECT_EQ(names(dir_).size(), 2u) << "the old dataset does not wait beside the new one";
    const std::vector<std::uint8_t> pixels(static_cast<std::size_t>(sensor.camera.width) *
                                           sensor.camera.height);
    writer.write_frame({pixels.data(), sensor.camera.width, sensor.camera.height, sensor.camera.width,
                        PixelFormat::Mono8, 8},
                       {});
    writer.close();
  }
  EXPECT_EQ(names(d), (std::set<std::string>{"frames", "frames.csv", "sensor.json"}));
  EXPECT_EQ(names(dir_), (std::set<std::string>{"d"})) << "the old dataset was left beside the new one";
}

TEST_F(BadOutputs, AnOverwriteThatRecordsNothingStillReplacesTheOldDataset) {
  // What the caller writes after close() (lasers.json, frame_poses.csv) must not land in
  // the old dataset.
  const test::RingDatasetSpec spec{.frames = 2};
  const fs::path d = dir_ / "d";
  test::write_ring_dataset(d, spec);
  touch(d / "truth.json");
  {
    DatasetWriterOptions o;
    o.overwrite = true;
    o.format = ImageFormat::Raw;
    DatasetWriter writer(d, test::ring_sensor(spec), o);
    EXPECT_EQ(names(dir_).size(), 2u) << "the old dataset does not wait beside the new one";
  }
  EXPECT_EQ(names(d), (std::set<std::string>{"frames.raw", "frames.csv", "sensor.json"}));
  EXPECT_EQ(names(dir_), (std::set<std::string>{"d"}));
}

TEST_F(BadOutputs, WithoutOverwriteAnExistingDatasetIsRefusedAndKept) {
  const test::RingDatasetSpec spec{.frames = 2};
  test::write_ring_dataset(dir_ / "d", spec);
  touch(dir_ / "d" / "truth.json");
  const auto before = names(dir_ / "d");
  EXPECT_THROW(DatasetWriter(dir_ / "d", test::ring_sensor(spec)), IoError);
  EXPECT_THROW(StagedFolder(dir_ / "d", false), IoError);
  EXPECT_EQ(names(dir_ / "d"), before);
  EXPECT_EQ(names(dir_), (std::set<std::string>{"d"}));
}

TEST_F(BadOutputs, AStagedFolderAppearsWholeOrNotAtAll) {
  {
    StagedFolder folder(dir_ / "new", false);
    touch(folder.path() / "half");
    // Not committed: a failed run.
  }
  EXPECT_TRUE(names(dir_).empty()) << "a failed run left " << *names(dir_).begin();
  test::write_ring_dataset(dir_ / "old", {.frames = 1});
  {
    StagedFolder folder(dir_ / "old", true);
    touch(folder.path() / "whole");
    EXPECT_TRUE(fs::exists(dir_ / "old" / "frames.csv"))
        << "the old one must stay until the new one is whole";
    folder.commit();
  }
  EXPECT_EQ(names(dir_ / "old"), (std::set<std::string>{"whole"}));
  EXPECT_EQ(names(dir_), (std::set<std::string>{"old"}));
  // A folder without a dataset keeps what it holds and receives the staged files.
  fs::create_directory(dir_ / "mine");
  touch(dir_ / "mine" / "notes.txt");
  {
    StagedFolder folder(dir_ / "mine", false);
    touch(folder.path() / "whole");
    folder.commit();
  }
  EXPECT_EQ(names(dir_ / "mine"), (std::set<std::string>{"notes.txt", "whole"}));
  EXPECT_EQ(names(dir_), (std::set<std::string>{"mine", "old"}));
}

TEST_F(BadOutputs, WhatAKilledRunLeftIsRemovedByTheNextOne) {
  const std::string dead = std::to_string(dead_pid());
  const std::string alive = std::to_string(::getppid());
  for (const std::string& name :
       {".cloud.ply.tmp-" + dead + "-0", ".cloud.ply.tmp-" + alive + "-0", ".other.ply.tmp-" + dead + "-0"})
    touch(dir_ / name);
  fs::create_directory(dir_ / (".set.tmp-" + dead + "-0"));
  touch(dir_ / (".set.tmp-" + dead + "-0") / "frame");
  remove_stale_temporaries(dir_ / "cloud.ply");
  StagedFolder folder(dir_ / "set", false);
  EXPECT_EQ(names(dir_),
            (std::set<std::string>{".cloud.ply.tmp-" + alive + "-0", ".other.ply.tmp-" + dead + "-0",
                                   folder.path().filename().string()}));
}

TEST_F(BadOutputs, OutputFoldersAreCheckedBeforeAnyWork) {
  try {
    check_output_folder(dir_ / "no" / "such" / "o.png");
    ADD_FAILURE() << "a missing folder passed";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("o.png"));
    EXPECT_THAT(e.what(), HasSubstr("does not exist"));
  }
  EXPECT_NO_THROW(check_output_folder(dir_ / "o.png"));
  EXPECT_NO_THROW(check_output_folder("relative.png"));
}

class BadProcessRuns : public BadOutputs {
 protected:
  ProcessOptions options() {
    test::write_ring_dataset(dir_ / "d", {.frames = 6});
    fs::create_directory(dir_ / "out");
    ProcessOptions o;
    o.dataset = dir_ / "d";
    o.outputs = {dir_ / "out" / "c.ply", dir_ / "out" / "c.pcd"};
    o.threads = 2;
    return o;
  }
};

TEST_F(BadProcessRuns, ThreadsAreBounded) {
  ProcessOptions o = options();
  for (const int threads : {-1, kMaxProcessThreads + 1, 100'000}) {
    o.threads = threads;
    try {
      process_dataset(o);
      ADD_FAILURE() << threads << " threads accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "threads");
      EXPECT_THAT(e.what(), HasSubstr("between 0 (one per core) and 256"));
    }
    EXPECT_TRUE(names(dir_ / "out").empty()) << threads << " threads left a file";
  }
  o.threads = kMaxProcessThreads;  // the documented maximum works
  EXPECT_EQ(process_dataset(o).threads, kMaxProcessThreads);
}

TEST_F(BadProcessRuns, AStopRequestEndsTheRunAndLeavesNothing) {
  ProcessOptions o = options();
  std::atomic<bool> stop{false};
  o.stop = &stop;
  o.progress = [&stop](const ProcessProgress& p) {
    if (p.frames_done == 2) stop.store(true);  // as the signal watcher would, mid-run
  };
  try {
    process_dataset(o);
    ADD_FAILURE() << "the run went on past the stop";
  } catch (const Interrupted& e) {
    EXPECT_THAT(e.what(), HasSubstr("interrupted after 2 of 6 frames"));
  }
  EXPECT_TRUE(names(dir_ / "out").empty()) << "left " << *names(dir_ / "out").begin();
}

}  // namespace
