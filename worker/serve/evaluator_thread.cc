// The simulation thread and its handoff queue.
#include "worker/serve/evaluator_thread.h"

#include <atomic>

#include "common/net/envelope.h"
#include "worker/evaluate_job.h"

namespace ribo {
namespace {
std::string UniqueInprocAddress() {
  static std::atomic<int> counter{0};
  return "inproc://ribo-evaluator-" + std::to_string(counter++);
}
}  // namespace

EvaluatorThread::EvaluatorThread(zmq::context_t& context)
    : context_(context), results_(context, zmq::socket_type::pair) {
  const std::string address = UniqueInprocAddress();
  results_.set(zmq::sockopt::linger, 0);
  results_.bind(address);
  thread_ = std::thread([this, address] { Loop(address); });
}

EvaluatorThread::~EvaluatorThread() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  thread_.join();
}

void EvaluatorThread::Push(::ribo::v1::EvaluationJob job) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(job));
  }
  wake_.notify_one();
}

std::size_t EvaluatorThread::ClearQueue() {
  std::lock_guard lock(mutex_);
  const std::size_t dropped = queue_.size();
  queue_.clear();
  return dropped;
}

void EvaluatorThread::Loop(const std::string& address) {
  zmq::socket_t out(context_, zmq::socket_type::pair);
  out.set(zmq::sockopt::linger, 0);
  out.connect(address);
  for (;;) {
    ::ribo::v1::EvaluationJob job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    ::ribo::v1::Envelope envelope;
    *envelope.mutable_result() = EvaluateJob(job);
    const std::string bytes = EncodeEnvelope(std::move(envelope));
    out.send(zmq::buffer(bytes), zmq::send_flags::none);
  }
}

}  // namespace ribo
