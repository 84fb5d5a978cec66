// ParallelFor: a loop body run over [0, n) by a fixed set of threads and the caller. For pure
// work whose results go to separate slots (the master's decoding of genomes into fold patterns),
// so the outcome is the same for any number of threads.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ribo {

class ParallelFor {
 public:
  // `threads` beside the caller; 0: the caller does everything.
  explicit ParallelFor(std::size_t threads);
  ~ParallelFor();
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  // Calls body(i) once for each i in [0, n) and returns when all calls have returned. Calls for
  // different i may run at the same time.
  void Run(std::size_t n, const std::function<void(std::size_t)>& body);

  std::size_t threads() const { return threads_.size(); }

 private:
  void Work();
  // Takes indices below n until none is left.
  void Drain(std::size_t n, const std::function<void(std::size_t)>& body);

  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  const std::function<void(std::size_t)>* body_ = nullptr;
  std::size_t n_ = 0;
  std::atomic<std::size_t> next_{0};
  std::uint64_t batch_ = 0;   // Counts Run calls, so that a thread joins each once.
  std::size_t finished_ = 0;  // Threads done with the current batch.
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace ribo
