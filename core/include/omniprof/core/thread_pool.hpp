// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A fixed set of worker threads for data-parallel loops (batch extraction, reconstruction).
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace omniprof {

class ThreadPool {
 public:
  /// `threads` workers in all, counting the caller of parallel_for; 0 means one per core.
  explicit ThreadPool(int threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Threads that run a parallel_for, the caller included.
  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs fn(i) for every i in [0, count) on the workers and the calling thread and
  /// returns when all are done. The first exception thrown by fn is rethrown here (the
  /// remaining indices are skipped). One parallel_for at a time per pool.
  void parallel_for(std::size_t count, const std::function<void(std::size_t)>& fn);

 private:
  void work_loop();
  void run_items();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t)>* fn_ = nullptr;
  std::size_t count_ = 0;
  std::size_t next_ = 0;        // guarded by mutex_
  std::size_t generation_ = 0;  // bumped per parallel_for
  int busy_ = 0;                // workers still inside the current job
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace omniprof
