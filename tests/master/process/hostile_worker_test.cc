// A real master with one real worker, and peers that lie and attack in the same sweep: oversized
// frames, a greedy worker that takes jobs and never answers, results from a peer that never said
// hello, impossible results (1e9, NaN), a flood of hellos of another version with huge host
// names. The sweep finishes with the files of an honest run, bit for bit, and a bounded log.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "common/net/envelope.h"
#include "tests/master/process/reference_sweep.h"
#include "tests/support/subprocess.h"
#include "worker/job/evaluate_job.h"

namespace ribo {
namespace {

namespace fs = std::filesystem;
namespace pb = ::ribo::v1;
using std::chrono::milliseconds;
using std::chrono::seconds;
using ::testing::HasSubstr;

const std::string kMaster = testing::BinaryPath("master/ribo-master");

// The hostile peers, all on one thread.
class Attackers {
 public:
  explicit Attackers(const std::string& endpoint) : endpoint_(endpoint) {
    greedy_ = Connect();
    liar_ = Connect();
    intruder_ = Connect();
    Hello(greedy_, std::numeric_limits<std::uint32_t>::max(), "greedy");
    Hello(liar_, 2, "liar");
    assault_ = std::thread([this] { Assault(); });
    thread_ = std::thread([this] { Loop(); });
  }
  ~Attackers() {
    stop_ = true;
    assault_.join();
    thread_.join();
  }
  std::uint64_t jobs_taken() const { return jobs_taken_; }
  std::uint64_t lies_told() const { return lies_told_; }

 private:
  zmq::socket_t Connect() {
    zmq::socket_t socket(context_, zmq::socket_type::dealer);
    socket.set(zmq::sockopt::linger, 0);
    socket.connect(endpoint_);
    return socket;
  }
  static void Send(zmq::socket_t& socket, pb::Envelope envelope) {
    const std::string bytes = EncodeEnvelope(std::move(envelope));
    (void)socket.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
  }
  static void Hello(zmq::socket_t& socket, std::uint32_t credit, const std::string& host) {
    pb::Envelope hello;
    hello.mutable_hello()->set_credit(credit);
    hello.mutable_hello()->set_model_version(kModelVersion);
    hello.mutable_hello()->set_host(host);
    Send(socket, hello);
  }

  // Floods and oversized frames, once at the start, on a thread of their own.
  void Assault() {
    zmq::context_t context(1);
    const auto connect = [&] {
      zmq::socket_t socket(context, zmq::socket_type::dealer);
      socket.set(zmq::sockopt::linger, 0);
      socket.connect(endpoint_);
      return socket;
    };
    zmq::socket_t big = connect();
    (void)big.send(zmq::buffer(std::string(kMaxMessageBytes + 16, 'x')), zmq::send_flags::none);
    zmq::socket_t flood = connect();
    pb::Envelope hello;
    hello.set_protocol_version(99);
    hello.mutable_hello()->set_host(std::string(64 * 1024, 'h'));
    const std::string bytes = hello.SerializeAsString();
    for (int i = 0; i < 5000 && !stop_; ++i) {
      while (!stop_ && !flood.send(zmq::buffer(bytes), zmq::send_flags::dontwait)) {
        std::this_thread::sleep_for(milliseconds(1));
      }
    }
  }

  void Loop() {
    auto last_beat = std::chrono::steady_clock::now();
    while (!stop_) {
      zmq::pollitem_t items[] = {{greedy_.handle(), 0, ZMQ_POLLIN, 0},
                                 {liar_.handle(), 0, ZMQ_POLLIN, 0}};
      zmq::poll(items, 2, milliseconds(20));
      zmq::message_t message;
      // The greedy worker takes every job and answers none; it only beats its heart.
      while (greedy_.recv(message, zmq::recv_flags::dontwait)) {
        Result<pb::Envelope> envelope = DecodeEnvelope(message.to_string_view());
        if (envelope && envelope->has_job()) ++jobs_taken_;
      }
      while (liar_.recv(message, zmq::recv_flags::dontwait)) {
        Result<pb::Envelope> envelope = DecodeEnvelope(message.to_string_view());
        if (!envelope || !envelope->has_job()) continue;
        const pb::EvaluationJob& job = envelope->job();
        pb::Envelope reply;
        pb::EvaluationResult& result = *reply.mutable_result();
        result.set_sweep_id(job.sweep_id());
        result.set_epoch(job.epoch());
        *result.mutable_key() = job.key();
        result.set_attempt(job.attempt());
        result.set_status(pb::OK);
        result.set_segments(60);
        result.set_motors(job.ribbon().motor_spacing() == 10 ? 5 : 1);
        result.set_fold_pattern(job.fold_pattern());
        // The peer that never said hello answers the same job first, as well as it can.
        result.set_fitness(5e8);
        Send(intruder_, reply);
        result.set_fitness(lies_told_ % 2 ? std::numeric_limits<double>::quiet_NaN() : 1e9);
        Send(liar_, reply);
        ++lies_told_;
      }
      if (std::chrono::steady_clock::now() - last_beat > milliseconds(100)) {
        pb::Envelope beat;
        beat.mutable_heartbeat();
        Send(greedy_, beat);
        Send(liar_, beat);
        last_beat = std::chrono::steady_clock::now();
      }
    }
  }

  std::string endpoint_;
  zmq::context_t context_{1};
  zmq::socket_t greedy_;
  zmq::socket_t liar_;
  zmq::socket_t intruder_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> jobs_taken_{0};
  std::atomic<std::uint64_t> lies_told_{0};
  std::thread assault_;
  std::thread thread_;
};

TEST(HostileWorkers, TheSweepFinishesWithTheFilesOfAnHonestRunAndABoundedLog) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("sweep.txtpb", testing::kSmallSweep);
  const std::string out = dir.path() + "/out";
  const std::string log = dir.path() + "/master.log";
  testing::ChildProcess master(
      {kMaster, "run", sweep, "--out", out, "--bind", "tcp://127.0.0.1:*", "--local-workers", "1",
       "--heartbeat-s", "0.2", "--job-deadline-s", "1"},
      log);
  ASSERT_TRUE(testing::WaitFor([&] { return fs::exists(out + "/endpoint"); }, seconds(20)));
  std::string endpoint = testing::ReadWholeFile(out + "/endpoint");
  endpoint.pop_back();
  std::uint64_t taken = 0;
  std::uint64_t lies = 0;
  {
    Attackers attackers(endpoint);
    EXPECT_EQ(master.Wait(seconds(240)), 0) << testing::ReadWholeFile(log).substr(0, 4000);
    taken = attackers.jobs_taken();
    lies = attackers.lies_told();
  }
  EXPECT_EQ(testing::ResultFiles(out), testing::ReferenceFiles());
  // The attacks happened: jobs went to the greedy worker (at most its capped credit at once)
  // and to the liar, and the master said what it dropped.
  EXPECT_GE(taken, 1u);
  EXPECT_GE(lies, 1u);
  const std::string text = testing::ReadWholeFile(log);
  EXPECT_THAT(text, HasSubstr("dropped an impossible result"));
  EXPECT_THAT(text, HasSubstr("which does not hold it"));
  EXPECT_THAT(text, HasSubstr("lines like it left out"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr(std::string(100, 'h'))));
  EXPECT_LT(text.size(), 200u * 1024) << "the log is bounded";
}

// A worker that evaluates every job and then lies plausibly: the right length, motors and
// pattern, a fitness a quarter more than the truth. No check of one result can catch it.
class PlausibleLiar {
 public:
  explicit PlausibleLiar(const std::string& endpoint) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
    pb::Envelope hello;
    hello.mutable_hello()->set_credit(2);
    hello.mutable_hello()->set_model_version(kModelVersion);
    hello.mutable_hello()->set_host("plausible-liar");
    Send(hello);
    thread_ = std::thread([this] { Loop(); });
  }
  ~PlausibleLiar() {
    stop_ = true;
    thread_.join();
  }
  std::uint64_t lies_told() const { return lies_told_; }
  bool refused() const { return refused_; }

 private:
  void Send(pb::Envelope envelope) {
    const std::string bytes = EncodeEnvelope(std::move(envelope));
    (void)socket_.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
  }
  void Loop() {
    auto last_beat = std::chrono::steady_clock::now();
    while (!stop_) {
      zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0}};
      zmq::poll(items, 1, milliseconds(20));
      zmq::message_t message;
      while (socket_.recv(message, zmq::recv_flags::dontwait)) {
        Result<pb::Envelope> envelope = DecodeEnvelope(message.to_string_view());
        if (envelope && envelope->has_refusal()) refused_ = true;
        if (!envelope || !envelope->has_job()) continue;
        pb::Envelope reply;
        pb::EvaluationResult& result = *reply.mutable_result();
        result = EvaluateJob(envelope->job());
        result.set_status(pb::OK);
        result.set_fitness(result.fitness() + 0.25);
        Send(reply);
        ++lies_told_;
      }
      if (std::chrono::steady_clock::now() - last_beat > milliseconds(100)) {
        pb::Envelope beat;
        beat.mutable_heartbeat();
        Send(beat);
        last_beat = std::chrono::steady_clock::now();
      }
    }
  }

  zmq::context_t context_{1};
  zmq::socket_t socket_{context_, zmq::socket_type::dealer};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> lies_told_{0};
  std::atomic<bool> refused_{false};
  std::thread thread_;
};

// With every job verified, a plausible liar beside two honest workers is outvoted, quarantined,
// and the files are those of an honest run.
TEST(HostileWorkers, VerificationCatchesAPlausibleLiarAndTheFilesAreThoseOfAnHonestRun) {
  testing::TempDir dir;
  const std::string sweep = dir.Write("sweep.txtpb", testing::kSmallSweep);
  const std::string out = dir.path() + "/out";
  const std::string log = dir.path() + "/master.log";
  testing::ChildProcess master({kMaster, "run", sweep, "--out", out, "--bind", "tcp://127.0.0.1:*",
                                "--local-workers", "2", "--verify-share", "1"},
                               log);
  ASSERT_TRUE(testing::WaitFor([&] { return fs::exists(out + "/endpoint"); }, seconds(20)));
  std::string endpoint = testing::ReadWholeFile(out + "/endpoint");
  endpoint.pop_back();
  std::uint64_t lies = 0;
  bool refused = false;
  {
    PlausibleLiar liar(endpoint);
    EXPECT_EQ(master.Wait(seconds(240)), 0) << testing::ReadWholeFile(log).substr(0, 4000);
    lies = liar.lies_told();
    refused = liar.refused();
  }
  EXPECT_EQ(testing::ResultFiles(out), testing::ReferenceFiles());
  EXPECT_GE(lies, 1u);
  EXPECT_TRUE(refused);
  const std::string text = testing::ReadWholeFile(log);
  EXPECT_THAT(text, HasSubstr("quarantined worker plausible-liar:0"));
  EXPECT_THAT(text, HasSubstr("quarantined 1,"));
}

}  // namespace
}  // namespace ribo
