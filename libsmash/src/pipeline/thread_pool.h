// A fixed pool of worker threads running parallel_for (internal). Work items
// are claimed dynamically; the caller gets no ordering guarantee, so stages
// write results into per-item slots and merge them in item order.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace smash::detail {

class ThreadPool {
 public:
  explicit ThreadPool(uint32_t threads);  // threads >= 1; 1 runs inline
  ~ThreadPool();
  uint32_t size() const { return uint32_t(workers_.size()) + 1; }
  // Runs f(item, worker) for item in [0, items); worker in [0, size()).
  // Rethrows the first exception a work item threw, after all have stopped.
  // The calling thread is worker 0; when it has no item left to run but
  // others still run, it calls `poll` (when given) about every 20 ms while
  // it waits for them. `poll` must not throw.
  void parallel_for(uint32_t items, const std::function<void(uint32_t, uint32_t)>& f,
                    const std::function<void()>& poll = {});

 private:
  void work(uint32_t worker);
  void run_items(uint32_t worker);
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(uint32_t, uint32_t)>* job_ = nullptr;
  uint32_t items_ = 0, next_ = 0, busy_ = 0;
  uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace smash::detail
