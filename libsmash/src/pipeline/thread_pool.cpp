#include "pipeline/thread_pool.h"

#include <chrono>
#include <utility>

namespace smash::detail {

ThreadPool::ThreadPool(uint32_t threads) {
  for (uint32_t w = 1; w < threads; ++w) workers_.emplace_back([this, w] { work(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::run_items(uint32_t worker) {
  while (true) {
    uint32_t item;
    {
      std::lock_guard lock(mutex_);
      if (next_ >= items_ || error_) return;
      item = next_++;
    }
    try {
      (*job_)(item, worker);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void ThreadPool::work(uint32_t worker) {
  uint64_t seen = 0;
  while (true) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      ++busy_;
    }
    run_items(worker);
    {
      std::lock_guard lock(mutex_);
      --busy_;
    }
    done_.notify_all();
  }
}

void ThreadPool::parallel_for(uint32_t items, const std::function<void(uint32_t, uint32_t)>& f,
                              const std::function<void()>& poll) {
  if (workers_.empty() || items <= 1) {
    for (uint32_t i = 0; i < items; ++i) f(i, 0);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    job_ = &f;
    items_ = items;
    next_ = 0;
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  run_items(0);
  std::unique_lock lock(mutex_);
  const auto finished = [&] { return busy_ == 0 && (next_ >= items_ || error_); };
  if (poll) {
    while (!done_.wait_for(lock, std::chrono::milliseconds(20), finished)) {
      lock.unlock();
      poll();
      lock.lock();
    }
  }
  done_.wait(lock, finished);
  // A worker that has not woken yet for this generation finds no items left.
  job_ = nullptr;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

}  // namespace smash::detail
