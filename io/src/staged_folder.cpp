// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/staged_folder.hpp"

#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/dataset_writer.hpp"

namespace omniprof {
namespace fs = std::filesystem;

StagedFolder::StagedFolder(fs::path target, bool overwrite) {
  target_ = fs::absolute(target).lexically_normal();
  if (!target_.has_filename()) target_ = target_.parent_path();  // "out/" is "out"
  if (holds_dataset(target_) && !overwrite) {
    throw IoError(target_.string() + " already holds a dataset (choose another folder or overwrite it)");
  }
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);  // as a folder made in place would be
  if (ec) throw IoError("cannot create " + target_.parent_path().string() + ": " + ec.message());
  remove_stale_temporaries(target_);
  // The "-0" makes it a temporary name remove_stale_temporaries() knows.
  staging_ = sibling_path(target_, ".tmp") += "-0";
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    throw IoError("cannot create " + staging_.string() + ": " + (ec ? ec.message() : "it exists"));
  }
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedFolder::commit() {
  std::error_code ec;
  if (fs::is_directory(target_, ec) && !holds_dataset(target_)) {
    // A folder without a dataset (empty, or the user's other files): the dataset's
    // files join what is there, as if written in place.
    for (const auto& entry : fs::directory_iterator(staging_)) {
      fs::rename(entry.path(), target_ / entry.path().filename(), ec);
      if (ec)
        throw IoError("cannot move " + entry.path().string() + " into " + target_.string() + ": " +
                      ec.message());
    }
    fs::remove(staging_, ec);
    committed_ = true;
    return;
  }
  const fs::path old = sibling_path(target_, ".replaced");
  const bool replacing = fs::exists(fs::symlink_status(target_, ec));
  if (replacing) {
    fs::rename(target_, old, ec);
    if (ec) throw IoError("cannot replace " + target_.string() + ": " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code ignored;
    if (replacing) fs::rename(old, target_, ignored);
    throw IoError("cannot rename " + staging_.string() + " onto " + target_.string() + ": " + ec.message());
  }
  committed_ = true;
  if (replacing) fs::remove_all(old, ec);
}

}  // namespace omniprof
