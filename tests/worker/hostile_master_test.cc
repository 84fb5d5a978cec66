// A real ribo-worker against a fake master that misbehaves: oversized frames, garbage, more jobs
// than the credit, jobs no experiment would ask for, and SIGTERM in the middle of a long
// evaluation. The worker never crashes, answers what it can, and ends within a second.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <optional>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "common/net/envelope.h"
#include "tests/support/subprocess.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using std::chrono::milliseconds;
using std::chrono::seconds;

const std::string kWorker = testing::BinaryPath("worker/ribo-worker");

// The master's side of the protocol, scripted by the test.
class FakeMaster {
 public:
  FakeMaster() : socket_(context_, zmq::socket_type::router) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.bind("tcp://127.0.0.1:*");
    endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
  }
  const std::string& endpoint() const { return endpoint_; }

  // The next message of a worker within `timeout`, remembering who sent it.
  std::optional<pb::Envelope> Receive(milliseconds timeout = milliseconds(5000)) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, milliseconds(50));
      zmq::message_t id;
      zmq::message_t body;
      if (!socket_.recv(id, zmq::recv_flags::dontwait)) continue;
      (void)socket_.recv(body, zmq::recv_flags::none);
      peer_ = id.to_string();
      Result<pb::Envelope> envelope = DecodeEnvelope(body.to_string_view());
      if (envelope && !envelope->has_heartbeat()) return *envelope;
    }
    return std::nullopt;
  }
  void SendRaw(const std::string& bytes) {
    socket_.send(zmq::buffer(peer_), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(bytes), zmq::send_flags::none);
  }
  void Send(pb::Envelope envelope) { SendRaw(EncodeEnvelope(std::move(envelope))); }
  void Welcome() {
    pb::Envelope welcome;
    welcome.mutable_welcome()->set_sweep_id("fake");
    welcome.mutable_welcome()->set_epoch(1);
    welcome.mutable_welcome()->set_heartbeat_interval_s(0.5);
    Send(welcome);
  }
  // A job of a 60-segment ribbon with `steps` steps.
  void SendJob(std::uint32_t individual, std::uint32_t steps) {
    pb::Envelope envelope;
    pb::EvaluationJob& job = *envelope.mutable_job();
    job.set_sweep_id("fake");
    job.set_epoch(1);
    job.mutable_key()->set_individual(individual);
    job.set_fold_pattern("...U...D.......L.........U.......R...........D..............");
    job.mutable_ribbon()->set_segments(60);
    job.mutable_ribbon()->set_motor_spacing(10);
    job.mutable_simulation()->set_steps(steps);
    Send(envelope);
  }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
  std::string endpoint_;
  std::string peer_;
};

TEST(HostileMaster, TheWorkerSurvivesGarbageOversizedFramesAndImpossibleJobs) {
  FakeMaster master;
  testing::TempDir dir;
  testing::ChildProcess worker({kWorker, "--connect", master.endpoint()}, dir.path() + "/log");
  auto hello = master.Receive();
  ASSERT_TRUE(hello && hello->has_hello());
  master.Welcome();
  master.SendRaw("not a protocol message");
  // A frame over the limit: libzmq drops the connection and the worker connects again.
  master.SendRaw(std::string(kMaxMessageBytes + 16, 'x'));
  std::optional<pb::Envelope> again = master.Receive(seconds(10));
  EXPECT_TRUE(worker.running());
  if (again && again->has_hello()) master.Welcome();
  // Steps far beyond any experiment: invalid input, answered at once.
  master.SendJob(1, 4294967295U);
  std::optional<pb::Envelope> result;
  for (int i = 0; i < 5 && !(result && result->has_result()); ++i) {
    result = master.Receive(seconds(5));
    if (result && result->has_hello()) master.Welcome(), master.SendJob(1, 4294967295U);
  }
  ASSERT_TRUE(result && result->has_result()) << testing::ReadWholeFile(dir.path() + "/log");
  EXPECT_EQ(result->result().status(), pb::INVALID_INPUT);
  EXPECT_NE(result->result().reason().find("steps must be in"), std::string::npos)
      << result->result().reason();
  // A fault notice for a result is logged, not fatal.
  pb::Envelope fault;
  fault.mutable_fault()->set_reason(std::string(100000, 'r'));
  master.Send(fault);
  // More jobs than its credit of 2: the extra are dropped, the rest answered. Each job takes the
  // worker a while (5,000 steps), so all six arrive while the first ones still hold its credit,
  // however fast the machine; and however slow it is, the answers are awaited for three times
  // as long as the first one took.
  const auto sent = std::chrono::steady_clock::now();
  for (std::uint32_t i = 10; i < 16; ++i) master.SendJob(i, 5000);
  int answered = 0;
  if (auto first = master.Receive(seconds(120))) answered += first->has_result();
  const auto one_job =
      std::chrono::duration_cast<milliseconds>(std::chrono::steady_clock::now() - sent);
  const milliseconds wait = std::max<milliseconds>(seconds(3), 3 * one_job);
  while (auto message = master.Receive(wait)) answered += message->has_result();
  EXPECT_GE(answered, 2);
  EXPECT_LE(answered, 3);  // One running, two queued at the most.
  EXPECT_TRUE(worker.running());
  const std::string log = testing::ReadWholeFile(dir.path() + "/log");
  EXPECT_NE(log.find("beyond this worker's credit"), std::string::npos) << log;
  EXPECT_EQ(log.find(std::string(300, 'r')), std::string::npos) << "the fault reason is bounded";
  worker.Kill(SIGTERM);
  EXPECT_EQ(worker.Wait(seconds(5)), 143);  // Stopped by SIGTERM.
}

TEST(HostileMaster, SigtermEndsTheWorkerWithinASecondEvenMidEvaluation) {
  FakeMaster master;
  testing::TempDir dir;
  testing::ChildProcess worker({kWorker, "--connect", master.endpoint()}, dir.path() + "/log");
  auto hello = master.Receive();
  ASSERT_TRUE(hello && hello->has_hello());
  master.Welcome();
  master.SendJob(0, 1000000);  // Minutes of simulation.
  std::this_thread::sleep_for(milliseconds(500));
  const auto signalled = std::chrono::steady_clock::now();
  worker.Kill(SIGTERM);
  EXPECT_EQ(worker.Wait(seconds(5)), 143) << testing::ReadWholeFile(dir.path() + "/log");
  EXPECT_LT(std::chrono::steady_clock::now() - signalled, seconds(1));
}

}  // namespace
}  // namespace ribo
