// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A folder written under a temporary name beside its target and renamed onto it at the
// end, so a failed or interrupted run (disk full, Ctrl-C) never leaves half a folder
// under the requested name, nor destroys the one that was there.
#include <filesystem>

namespace omniprof {

class StagedFolder {
 public:
  /// Refuses (IoError) a target that holds a dataset unless `overwrite`; removes what
  /// killed runs left beside it; creates the parent folders and
  /// `<parent>/.<name>.tmp-<pid>-0`.
  StagedFolder(std::filesystem::path target, bool overwrite);
  ~StagedFolder();  ///< removes the staging folder unless committed
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where to write until commit().
  const std::filesystem::path& path() const { return staging_; }
  /// Puts the staged folder under the target's name; an old dataset there is moved aside
  /// first and deleted after, a folder without one receives the staged files. Throws IoError.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace omniprof
