// The thread pool behind ParallelFor.
#include "master/sweep/parallel_for.h"

namespace ribo {

ParallelFor::ParallelFor(std::size_t threads) {
  threads_.reserve(threads);
  for (std::size_t i = 0; i < threads; ++i) threads_.emplace_back([this] { Work(); });
}

ParallelFor::~ParallelFor() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void ParallelFor::Drain(std::size_t n, const std::function<void(std::size_t)>& body) {
  for (std::size_t i = next_.fetch_add(1); i < n; i = next_.fetch_add(1)) body(i);
}

void ParallelFor::Work() {
  std::uint64_t seen = 0;
  std::unique_lock lock(mutex_);
  while (true) {
    start_.wait(lock, [&] { return stop_ || batch_ != seen; });
    if (stop_) return;
    seen = batch_;
    const std::size_t n = n_;
    const std::function<void(std::size_t)>* body = body_;
    lock.unlock();
    Drain(n, *body);
    lock.lock();
    // Run returns only when every thread is done with its batch, so none reaches the next.
    if (++finished_ == threads_.size()) done_.notify_all();
  }
}

void ParallelFor::Run(std::size_t n, const std::function<void(std::size_t)>& body) {
  if (threads_.empty() || n < 2) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    body_ = &body;
    n_ = n;
    next_ = 0;
    finished_ = 0;
    ++batch_;
  }
  start_.notify_all();
  Drain(n, body);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return finished_ == threads_.size(); });
  body_ = nullptr;
}

}  // namespace ribo
