// The worker's simulation thread: each job's result comes out on the result channel, and
// stopping the worker abandons the job that is running instead of waiting for it.
#include "worker/serve/evaluator_thread.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "common/net/envelope.h"
#include "worker/job/evaluate_job.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using std::chrono::milliseconds;
using std::chrono::seconds;

pb::EvaluationJob PatternJob(std::uint32_t segments, std::uint32_t steps) {
  pb::EvaluationJob job;
  job.mutable_key()->set_individual(steps);
  job.set_fold_pattern(std::string(segments, '.'));
  job.mutable_ribbon()->set_segments(segments);
  job.mutable_ribbon()->set_motor_spacing(10);
  job.mutable_simulation()->set_steps(steps);
  return job;
}

// The next result the thread sends, if one comes within 10 s.
std::optional<pb::EvaluationResult> NextResult(EvaluatorThread& evaluator) {
  zmq::pollitem_t items[] = {{evaluator.results().handle(), 0, ZMQ_POLLIN, 0}};
  if (zmq::poll(items, 1, seconds(10)) == 0) return std::nullopt;
  zmq::message_t message;
  if (!evaluator.results().recv(message, zmq::recv_flags::dontwait)) return std::nullopt;
  Result<pb::Envelope> envelope = DecodeEnvelope(message.to_string_view());
  if (!envelope || !envelope->has_result()) return std::nullopt;
  return envelope->result();
}

TEST(EvaluatorThread, EachJobsResultComesOutAsEvaluateJobGivesIt) {
  zmq::context_t context(1);
  EvaluatorThread evaluator(context, 2);
  const pb::EvaluationJob job = PatternJob(60, 200);
  ASSERT_TRUE(evaluator.Push(job));
  std::optional<pb::EvaluationResult> result = NextResult(evaluator);
  ASSERT_TRUE(result.has_value());
  pb::EvaluationResult expected = EvaluateJob(job);
  result->clear_compute_time_s();
  expected.clear_compute_time_s();
  EXPECT_EQ(result->SerializeAsString(), expected.SerializeAsString());
}

// A job of a million steps runs for many seconds; the worker that stops does not wait for it.
TEST(EvaluatorThread, StoppingAbandonsTheRunningJobWithinAStep) {
  zmq::context_t context(1);
  auto evaluator = std::make_unique<EvaluatorThread>(context, 1);
  ASSERT_TRUE(evaluator->Push(PatternJob(200, 1000000)));
  // With room for one job, the queue takes another only once the thread has taken the first.
  const auto until = std::chrono::steady_clock::now() + seconds(10);
  while (!evaluator->Push(PatternJob(60, 10))) {
    ASSERT_LT(std::chrono::steady_clock::now(), until) << "the thread never took the job";
    std::this_thread::sleep_for(milliseconds(1));
  }
  const auto stopping = std::chrono::steady_clock::now();
  evaluator.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - stopping, seconds(2));
}

}  // namespace
}  // namespace ribo
