// The dispatcher's socket shell in one process over inproc sockets, with scripted workers:
// messages reach the core and its messages reach the workers, misframed and oversized messages
// are dropped, a worker that cannot be reached is lost, and a goodbye reaches everyone. The
// protocol's rules are tested on the core itself (dispatcher_core_test.cc), with the time set by
// hand; here every wait ends on what it waits for.
#include "master/cluster/dispatcher.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <memory>

#include "common/net/envelope.h"
#include "tests/master/cluster/counting_source.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using std::chrono::milliseconds;
using testing::CountingSource;

// A worker whose every move the test makes.
class ScriptedWorker {
 public:
  ScriptedWorker(zmq::context_t& context, const std::string& endpoint)
      : socket_(context, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
  }
  void SendRaw(const std::string& bytes) {
    socket_.send(zmq::buffer(bytes), zmq::send_flags::none);
  }
  void Send(pb::Envelope envelope) { SendRaw(EncodeEnvelope(std::move(envelope))); }
  void Hello(std::uint32_t credit) {
    pb::Envelope hello;
    hello.mutable_hello()->set_credit(credit);
    hello.mutable_hello()->set_model_version(kModelVersion);
    hello.mutable_hello()->set_host("test");
    Send(hello);
  }
  // The next message, if one arrives while `dispatcher` is polled for up to `timeout`. A
  // beating worker sends a heartbeat every 20 ms meanwhile.
  std::optional<pb::Envelope> Receive(Dispatcher& dispatcher, JobSource& source,
                                      milliseconds timeout = milliseconds(5000)) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (std::chrono::steady_clock::now() - last_beat_ > milliseconds(20)) {
        pb::Envelope beat;
        beat.mutable_heartbeat();
        Send(beat);
        last_beat_ = std::chrono::steady_clock::now();
      }
      dispatcher.Poll(milliseconds(5), source);
      zmq::message_t message;
      if (socket_.recv(message, zmq::recv_flags::dontwait)) {
        Result<pb::Envelope> envelope = DecodeEnvelope(message.to_string_view());
        if (envelope) return *envelope;
      }
    }
    return std::nullopt;
  }
  // The next message with this body, skipping welcomes, heartbeats and the rest.
  std::optional<pb::Envelope> ReceiveBody(pb::Envelope::BodyCase body, Dispatcher& dispatcher,
                                          JobSource& source) {
    const auto until = std::chrono::steady_clock::now() + milliseconds(5000);
    while (std::chrono::steady_clock::now() < until) {
      auto envelope = Receive(dispatcher, source, milliseconds(50));
      if (envelope && envelope->body_case() == body) return envelope;
    }
    return std::nullopt;
  }
  std::optional<pb::EvaluationJob> NextJob(Dispatcher& dispatcher, JobSource& source) {
    auto envelope = ReceiveBody(pb::Envelope::kJob, dispatcher, source);
    return envelope ? std::optional(envelope->job()) : std::nullopt;
  }
  void Answer(const pb::EvaluationJob& job) {
    pb::Envelope envelope;
    pb::EvaluationResult& result = *envelope.mutable_result();
    result.set_sweep_id(job.sweep_id());
    result.set_epoch(job.epoch());
    *result.mutable_key() = job.key();
    result.set_attempt(job.attempt());
    result.set_status(pb::OK);
    result.set_fitness(1.0 + job.key().individual());
    Send(envelope);
  }

 private:
  zmq::socket_t socket_;
  std::chrono::steady_clock::time_point last_beat_;
};

class DispatcherTest : public ::testing::Test {
 protected:
  DispatcherConfig Config() {
    DispatcherConfig config;
    config.sweep_id = "sweep";
    config.epoch = 4;
    return config;
  }
  // Polls until `done` holds; false if it did not within 5 s.
  bool PollUntil(Dispatcher& dispatcher, JobSource& source, const std::function<bool()>& done) {
    const auto until = std::chrono::steady_clock::now() + milliseconds(5000);
    while (!done()) {
      if (std::chrono::steady_clock::now() > until) return false;
      dispatcher.Poll(milliseconds(5), source);
    }
    return true;
  }
  std::string Endpoint() {
    static std::atomic<int> n{0};
    return "inproc://dispatcher-test-" + std::to_string(n++);
  }
  zmq::context_t context_{1};
};

TEST_F(DispatcherTest, AWorkerIsWelcomedGivenJobsToItsCreditAndItsResultsReachTheSourceOnce) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(3);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  worker.Hello(2);
  auto welcome = worker.Receive(dispatcher, source);
  ASSERT_TRUE(welcome && welcome->has_welcome());
  EXPECT_EQ(welcome->welcome().sweep_id(), "sweep");
  EXPECT_EQ(welcome->welcome().epoch(), 4u);
  auto first = worker.NextJob(dispatcher, source);
  auto second = worker.NextJob(dispatcher, source);
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->sweep_id(), "sweep");
  EXPECT_EQ(first->epoch(), 4u);
  EXPECT_EQ(dispatcher.jobs_in_flight(), 2u);
  worker.Answer(*first);
  worker.Answer(*first);  // Twice: the worker no longer holds it the second time.
  auto third = worker.NextJob(dispatcher, source);
  ASSERT_TRUE(third);
  worker.Answer(*second);
  worker.Answer(*third);
  ASSERT_TRUE(PollUntil(dispatcher, source, [&] { return source.accepted.size() == 3; }));
  EXPECT_EQ(dispatcher.counters().unsolicited, 1u);
  EXPECT_EQ(dispatcher.counters().results, 3u);
  EXPECT_EQ(dispatcher.jobs_in_flight(), 0u);
  EXPECT_EQ(dispatcher.workers(), 1u);
}

TEST_F(DispatcherTest, AWorkerOfAnotherProtocolVersionIsRefused) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  pb::Envelope hello;
  hello.set_protocol_version(kProtocolVersion + 1);
  hello.mutable_hello()->set_credit(1);
  hello.mutable_hello()->set_model_version(kModelVersion);
  worker.SendRaw(hello.SerializeAsString());
  auto answer = worker.Receive(dispatcher, source);
  ASSERT_TRUE(answer);
  ASSERT_TRUE(answer->has_refusal());
  EXPECT_NE(answer->refusal().reason().find("protocol version 2"), std::string::npos)
      << answer->refusal().reason();
  EXPECT_EQ(dispatcher.workers(), 0u);
  EXPECT_EQ(dispatcher.counters().refused, 1u);
}

TEST_F(DispatcherTest, AnUnknownWorkerIsAskedToSayHello) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(0);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  auto answer = worker.Receive(dispatcher, source);  // It beats its heart first.
  ASSERT_TRUE(answer);
  EXPECT_TRUE(answer->has_reset());
}

TEST_F(DispatcherTest, AMessageOfMoreThanOneFrameIsDroppedAndWorkGoesOn) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  zmq::socket_t raw(context_, zmq::socket_type::dealer);
  raw.set(zmq::sockopt::linger, 0);
  raw.connect(dispatcher.endpoint());
  raw.send(zmq::str_buffer("one"), zmq::send_flags::sndmore);
  raw.send(zmq::str_buffer("two"), zmq::send_flags::none);
  ASSERT_TRUE(PollUntil(dispatcher, source, [&] { return dispatcher.counters().malformed == 1; }));
  ScriptedWorker worker(context_, dispatcher.endpoint());
  worker.Hello(1);
  auto job = worker.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  worker.Answer(*job);
  ASSERT_TRUE(PollUntil(dispatcher, source, [&] { return source.accepted.size() == 1; }));
  EXPECT_EQ(dispatcher.counters().malformed, 1u);
}

TEST_F(DispatcherTest, MessagesOverTheSizeLimitNeverReachTheParser) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  worker.SendRaw(std::string(kMaxMessageBytes + 1, 'x'));
  worker.Hello(1);
  EXPECT_TRUE(worker.NextJob(dispatcher, source).has_value());
  EXPECT_LE(dispatcher.counters().malformed, 1u);
}

// A worker whose socket is gone is lost the first time a message to it cannot be sent (here a
// heartbeat), long before its silence would tell, and its job goes to another worker.
TEST_F(DispatcherTest, AWorkerThatCannotBeReachedIsLostAndItsJobGoesToAnother) {
  DispatcherConfig config = Config();
  config.heartbeat_interval_s = 0.02;
  config.missed_beats = 1000;  // Silence alone would take 20 s.
  Dispatcher dispatcher(context_, Endpoint(), config);
  CountingSource source(1);
  auto vanishing = std::make_unique<ScriptedWorker>(context_, dispatcher.endpoint());
  vanishing->Hello(1);
  auto job = vanishing->NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  ScriptedWorker staying(context_, dispatcher.endpoint());
  staying.Hello(1);
  ASSERT_TRUE(staying.ReceiveBody(pb::Envelope::kWelcome, dispatcher, source));
  vanishing.reset();
  auto again = staying.NextJob(dispatcher, source);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->key().individual(), job->key().individual());
  EXPECT_EQ(again->attempt(), 1u);
  EXPECT_EQ(dispatcher.workers(), 1u);
  EXPECT_EQ(dispatcher.counters().workers_lost, 1u);
  staying.Answer(*again);
  ASSERT_TRUE(PollUntil(dispatcher, source, [&] { return source.accepted.size() == 1; }));
}

TEST_F(DispatcherTest, AGoodbyeReachesEveryWorker) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(0);
  ScriptedWorker first(context_, dispatcher.endpoint());
  ScriptedWorker second(context_, dispatcher.endpoint());
  first.Hello(1);
  second.Hello(1);
  ASSERT_TRUE(first.ReceiveBody(pb::Envelope::kWelcome, dispatcher, source));
  ASSERT_TRUE(second.ReceiveBody(pb::Envelope::kWelcome, dispatcher, source));
  dispatcher.SayGoodbye();
  EXPECT_TRUE(first.ReceiveBody(pb::Envelope::kGoodbye, dispatcher, source));
  EXPECT_TRUE(second.ReceiveBody(pb::Envelope::kGoodbye, dispatcher, source));
}

}  // namespace
}  // namespace ribo
