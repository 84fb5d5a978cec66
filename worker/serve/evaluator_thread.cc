// The simulation thread and its handoff queue.
#include "worker/serve/evaluator_thread.h"

#include <atomic>
#include <chrono>
#include <optional>

#include "common/net/envelope.h"
#include "worker/job/evaluate_job.h"

namespace ribo {
namespace {
std::string UniqueInprocAddress() {
  static std::atomic<int> counter{0};
  return "inproc://ribo-evaluator-" + std::to_string(counter++);
}

// Between the simulation's phases, stops the evaluation if the worker is stopping.
class StopWatch : public PhaseObserver {
 public:
  explicit StopWatch(const std::atomic<bool>& stopping) : stopping_(stopping) {}
  PhaseVerdict Enter(SimulationPhase /*phase*/) override {
    return stopping_.load(std::memory_order_relaxed) ? PhaseVerdict::kStop : PhaseVerdict::kGoOn;
  }

 private:
  const std::atomic<bool>& stopping_;
};
}  // namespace

EvaluatorThread::EvaluatorThread(zmq::context_t& context, std::size_t capacity,
                                 StragglerTest straggler)
    : context_(context),
      results_(context, zmq::socket_type::pair),
      capacity_(capacity),
      straggler_(straggler) {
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

bool EvaluatorThread::Push(::ribo::v1::EvaluationJob job) {
  {
    std::lock_guard lock(mutex_);
    if (queue_.size() >= capacity_) return false;
    queue_.push_back(std::move(job));
  }
  wake_.notify_one();
  return true;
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
    StopWatch watch(stopping_);
    const auto started = std::chrono::steady_clock::now();
    std::optional<::ribo::v1::EvaluationResult> result = EvaluateJobUnlessStopped(job, watch);
    // A worker that is stopping sends nothing more; the master sends the job to another.
    if (!result || stopping_) return;
    ::ribo::v1::Envelope envelope;
    *envelope.mutable_result() = std::move(*result);
    if (straggler_.stall || straggler_.slowdown > 1.0) {
      const auto extra = (std::chrono::steady_clock::now() - started) * (straggler_.slowdown - 1.0);
      std::unique_lock lock(mutex_);
      const auto stopping = [this] { return stopping_.load(); };
      if (straggler_.stall) {
        wake_.wait(lock, stopping);
      } else {
        wake_.wait_for(lock, extra, stopping);
      }
      if (stopping_) return;
    }
    const std::string bytes = EncodeEnvelope(std::move(envelope));
    out.send(zmq::buffer(bytes), zmq::send_flags::none);
  }
}

}  // namespace ribo
