// The dispatcher in one process over inproc sockets, with scripted workers: credit, loss,
// deadlines, stale and duplicate results, refusal of other protocol versions, garbage.
#include "master/cluster/dispatcher.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <thread>

#include "common/net/envelope.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using std::chrono::milliseconds;

// Hands out `count` jobs keyed (0, 0, i) and keeps what comes back.
class CountingSource : public JobSource {
 public:
  explicit CountingSource(std::uint32_t count) : count_(count) {}
  std::optional<OutgoingJob> NextJob() override {
    if (next_ >= count_) return std::nullopt;
    pb::EvaluationJob job;
    job.mutable_key()->set_individual(next_++);
    job.set_fold_pattern("..........");
    OutgoingJob outgoing = ToOutgoing(job);
    outgoing.verify = verify;
    return outgoing;
  }
  // A fitness that is not finite is impossible, as the sweep core says of it.
  ResultVerdict Accept(const pb::EvaluationResult& result, const ResultOrigin& origin) override {
    if (!std::isfinite(result.fitness())) return {true, "fitness is not finite"};
    accepted.push_back(result);
    origins.push_back(origin);
    return {};
  }
  void Quarantined(const std::string& worker) override { quarantined.push_back(worker); }
  bool verify = false;  // Mark every job for verification.
  std::vector<pb::EvaluationResult> accepted;
  std::vector<ResultOrigin> origins;
  std::vector<std::string> quarantined;

 private:
  std::uint32_t count_;
  std::uint32_t next_ = 0;
};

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
    hello.mutable_hello()->set_host("test");
    Send(hello);
  }
  // The next message, if one arrives while `dispatcher` is polled for up to `timeout`. A
  // beating worker sends a heartbeat every 20 ms meanwhile.
  std::optional<pb::Envelope> Receive(Dispatcher& dispatcher, JobSource& source,
                                      milliseconds timeout = milliseconds(2000)) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (beating && std::chrono::steady_clock::now() - last_beat_ > milliseconds(20)) {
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
  // The next job, skipping welcomes and heartbeats.
  std::optional<pb::EvaluationJob> NextJob(Dispatcher& dispatcher, JobSource& source,
                                           milliseconds timeout = milliseconds(2000)) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      auto envelope = Receive(dispatcher, source, milliseconds(50));
      if (envelope && envelope->has_job()) return envelope->job();
    }
    return std::nullopt;
  }
  void Answer(const pb::EvaluationJob& job, std::uint64_t epoch_offset = 0,
              std::optional<double> fitness = std::nullopt) {
    pb::Envelope envelope;
    pb::EvaluationResult& result = *envelope.mutable_result();
    result.set_sweep_id(job.sweep_id());
    result.set_epoch(job.epoch() + epoch_offset);
    *result.mutable_key() = job.key();
    result.set_attempt(job.attempt());
    result.set_status(pb::OK);
    result.set_fitness(fitness.value_or(1.0 + job.key().individual()));
    Send(envelope);
  }

  bool beating = true;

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
  void PollFor(Dispatcher& dispatcher, JobSource& source, milliseconds duration) {
    const auto until = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < until) dispatcher.Poll(milliseconds(5), source);
  }
  std::string Endpoint() {
    static std::atomic<int> n{0};
    return "inproc://dispatcher-test-" + std::to_string(n++);
  }
  zmq::context_t context_{1};
};

TEST_F(DispatcherTest, JobsGoToFreeCreditAndEachResultReachesTheSourceOnce) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(5);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  worker.Hello(2);
  auto welcome = worker.Receive(dispatcher, source);
  ASSERT_TRUE(welcome && welcome->has_welcome());
  EXPECT_EQ(welcome->welcome().epoch(), 4u);
  // With credit 2 the worker holds two jobs, no more.
  auto first = worker.NextJob(dispatcher, source);
  auto second = worker.NextJob(dispatcher, source);
  ASSERT_TRUE(first && second);
  EXPECT_FALSE(worker.NextJob(dispatcher, source, milliseconds(100)).has_value());
  EXPECT_EQ(dispatcher.jobs_in_flight(), 2u);
  EXPECT_EQ(first->sweep_id(), "sweep");
  EXPECT_EQ(first->epoch(), 4u);
  worker.Answer(*first);
  worker.Answer(*first);  // Twice: the worker no longer holds it the second time.
  for (int i = 0; i < 3; ++i) {
    auto job = worker.NextJob(dispatcher, source);
    ASSERT_TRUE(job);
    worker.Answer(*job);
  }
  worker.Answer(*second);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(source.accepted.size(), 5u);
  EXPECT_EQ(dispatcher.counters().unsolicited, 1u);
  EXPECT_EQ(dispatcher.jobs_in_flight(), 0u);
}

TEST_F(DispatcherTest, JobsOfALostWorkerGoToAnother) {
  DispatcherConfig config = Config();
  config.heartbeat_interval_s = 0.1;  // Lost after 0.3 s of silence.
  Dispatcher dispatcher(context_, Endpoint(), config);
  CountingSource source(2);
  ScriptedWorker silent(context_, dispatcher.endpoint());
  silent.beating = false;
  silent.Hello(2);
  ASSERT_TRUE(silent.NextJob(dispatcher, source));
  ASSERT_TRUE(silent.NextJob(dispatcher, source));
  ScriptedWorker healthy(context_, dispatcher.endpoint());
  healthy.Hello(1);
  // The healthy worker gets both jobs once the silent one is given up, each as attempt 1.
  for (int i = 0; i < 2; ++i) {
    auto job = healthy.NextJob(dispatcher, source);
    ASSERT_TRUE(job) << "job " << i;
    EXPECT_EQ(job->attempt(), 1u);
    healthy.Answer(*job);
  }
  PollFor(dispatcher, source, milliseconds(30));
  EXPECT_EQ(source.accepted.size(), 2u);
  EXPECT_EQ(dispatcher.counters().workers_lost, 1u);
  EXPECT_EQ(dispatcher.counters().resent, 2u);
}

TEST_F(DispatcherTest, AJobPastItsDeadlineIsSentElsewhereAndTheLateAnswerIsDropped) {
  DispatcherConfig config = Config();
  config.job_deadline_s = 0.1;
  Dispatcher dispatcher(context_, Endpoint(), config);
  CountingSource source(1);
  ScriptedWorker slow(context_, dispatcher.endpoint());
  slow.Hello(1);
  auto job = slow.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  ScriptedWorker quick(context_, dispatcher.endpoint());
  quick.Hello(1);
  auto again = quick.NextJob(dispatcher, source);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->key().individual(), job->key().individual());
  EXPECT_EQ(again->attempt(), 1u);
  quick.Answer(*again);
  slow.Answer(*job);
  PollFor(dispatcher, source, milliseconds(50));
  ASSERT_EQ(source.accepted.size(), 1u);
  EXPECT_EQ(source.accepted[0].attempt(), 1u);
  EXPECT_EQ(dispatcher.counters().duplicates, 1u);
}

// The policy reads the clock it is given: with that clock held, no deadline passes and no worker
// falls silent however long the test takes; moved on, the dispatcher acts on the next poll.
TEST_F(DispatcherTest, DeadlinesAndSilenceFollowTheGivenClock) {
  auto now = std::make_shared<std::chrono::steady_clock::time_point>(
      std::chrono::steady_clock::time_point() + std::chrono::hours(1));
  DispatcherConfig config = Config();
  config.job_deadline_s = 10;
  config.heartbeat_interval_s = 100;  // Lost after 300 s of silence.
  config.clock = [now] { return *now; };
  Dispatcher dispatcher(context_, Endpoint(), config);
  CountingSource source(1);
  ScriptedWorker first(context_, dispatcher.endpoint());
  first.beating = false;
  first.Hello(1);
  auto job = first.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  ScriptedWorker second(context_, dispatcher.endpoint());
  second.beating = false;
  second.Hello(1);
  EXPECT_FALSE(second.NextJob(dispatcher, source, milliseconds(200)).has_value());
  EXPECT_EQ(dispatcher.counters().deadlines_missed, 0u);

  *now += std::chrono::seconds(11);
  auto again = second.NextJob(dispatcher, source);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->key().individual(), job->key().individual());
  EXPECT_EQ(again->attempt(), 1u);
  EXPECT_EQ(dispatcher.counters().deadlines_missed, 1u);
  EXPECT_EQ(dispatcher.workers(), 2u);

  *now += std::chrono::seconds(301);
  PollFor(dispatcher, source, milliseconds(20));
  EXPECT_EQ(dispatcher.workers(), 0u);
  EXPECT_EQ(dispatcher.counters().workers_lost, 2u);
}

TEST_F(DispatcherTest, AVerifiedJobCountsOnlyWhenASecondWorkerGivesTheSameAnswer) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  source.verify = true;
  ScriptedWorker first(context_, dispatcher.endpoint());
  first.Hello(1);
  auto job = first.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  first.Answer(*job);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_TRUE(source.accepted.empty());
  // Alone, the first worker never gets the job again: an answer must come from another.
  EXPECT_FALSE(first.NextJob(dispatcher, source, milliseconds(200)).has_value());
  ScriptedWorker second(context_, dispatcher.endpoint());
  second.Hello(1);
  auto copy = second.NextJob(dispatcher, source);
  ASSERT_TRUE(copy);
  EXPECT_EQ(copy->key().individual(), job->key().individual());
  second.Answer(*copy);
  PollFor(dispatcher, source, milliseconds(50));
  ASSERT_EQ(source.accepted.size(), 1u);
  EXPECT_TRUE(source.origins[0].verified);
  EXPECT_EQ(dispatcher.counters().verified, 1u);
  EXPECT_EQ(dispatcher.counters().disagreements, 0u);
  EXPECT_TRUE(source.quarantined.empty());
}

TEST_F(DispatcherTest, ADisagreementIsDecidedByAThirdWorkerAndTheOddOneQuarantined) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  source.verify = true;
  ScriptedWorker liar(context_, dispatcher.endpoint());
  liar.Hello(1);
  auto job = liar.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  liar.Answer(*job, 0, 42.0);  // Plausible, and wrong.
  ScriptedWorker honest(context_, dispatcher.endpoint());
  honest.Hello(1);
  auto copy = honest.NextJob(dispatcher, source);
  ASSERT_TRUE(copy);
  honest.Answer(*copy);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_TRUE(source.accepted.empty());
  EXPECT_EQ(dispatcher.counters().disagreements, 1u);
  ScriptedWorker judge(context_, dispatcher.endpoint());
  judge.Hello(1);
  auto third = judge.NextJob(dispatcher, source);
  ASSERT_TRUE(third);
  judge.Answer(*third);
  PollFor(dispatcher, source, milliseconds(50));
  ASSERT_EQ(source.accepted.size(), 1u);
  EXPECT_EQ(source.accepted[0].fitness(), 1.0 + job->key().individual());  // The honest answer.
  EXPECT_TRUE(source.origins[0].verified);
  ASSERT_EQ(source.quarantined.size(), 1u);
  EXPECT_EQ(dispatcher.counters().quarantined, 1u);
  EXPECT_EQ(dispatcher.workers(), 2u);
  // The liar is told, and refused when it says hello again.
  std::optional<pb::Envelope> told;
  while ((told = liar.Receive(dispatcher, source, milliseconds(300))) && !told->has_refusal()) {
  }
  ASSERT_TRUE(told.has_value());
  EXPECT_THAT(told->refusal().reason(), ::testing::HasSubstr("quarantined"));
  liar.Hello(1);
  while ((told = liar.Receive(dispatcher, source, milliseconds(300))) && !told->has_refusal()) {
  }
  EXPECT_TRUE(told.has_value());
  EXPECT_EQ(dispatcher.workers(), 2u);
}

TEST_F(DispatcherTest, ResultsOfAnotherEpochAreStale) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  worker.Hello(1);
  auto job = worker.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  worker.Answer(*job, /*epoch_offset=*/1);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_TRUE(source.accepted.empty());
  EXPECT_EQ(dispatcher.counters().stale, 1u);
  worker.Answer(*job);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(source.accepted.size(), 1u);
}

TEST_F(DispatcherTest, AWorkerOfAnotherProtocolVersionIsRefused) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  pb::Envelope hello;
  hello.set_protocol_version(kProtocolVersion + 1);
  hello.mutable_hello()->set_credit(1);
  worker.SendRaw(hello.SerializeAsString());
  auto answer = worker.Receive(dispatcher, source);
  ASSERT_TRUE(answer);
  ASSERT_TRUE(answer->has_refusal());
  EXPECT_NE(answer->refusal().reason().find("protocol version 2"), std::string::npos)
      << answer->refusal().reason();
  EXPECT_EQ(dispatcher.workers(), 0u);
  EXPECT_EQ(dispatcher.counters().refused, 1u);
}

TEST_F(DispatcherTest, GarbageIsCountedAndDroppedAndWorkGoesOn) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  worker.SendRaw(std::string("\xff\x00\x13garbage", 10));
  worker.SendRaw("");
  pb::Envelope empty;  // Well-formed protobuf with no body.
  worker.SendRaw(empty.SerializeAsString());
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(dispatcher.counters().malformed, 3u);
  worker.Hello(1);
  auto job = worker.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  worker.Answer(*job);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(source.accepted.size(), 1u);
}

TEST_F(DispatcherTest, AnUnknownWorkerIsAskedToSayHello) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(0);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  pb::Envelope beat;
  beat.mutable_heartbeat();
  worker.Send(beat);
  auto answer = worker.Receive(dispatcher, source);
  ASSERT_TRUE(answer);
  EXPECT_TRUE(answer->has_reset());
}

// A peer that never said hello, with the sweep id and epoch guessed right, changes nothing.
TEST_F(DispatcherTest, AResultFromAPeerThatHoldsNoJobIsDropped) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  ScriptedWorker worker(context_, dispatcher.endpoint());
  worker.Hello(1);
  auto job = worker.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  ScriptedWorker intruder(context_, dispatcher.endpoint());
  intruder.Answer(*job);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_TRUE(source.accepted.empty());
  EXPECT_EQ(dispatcher.counters().unsolicited, 1u);
  // Nor does the holder answering an attempt it was not sent.
  pb::EvaluationJob other = *job;
  other.set_attempt(7);
  worker.Answer(other);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_TRUE(source.accepted.empty());
  EXPECT_EQ(dispatcher.counters().unsolicited, 2u);
  worker.Answer(*job);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(source.accepted.size(), 1u);
}

TEST_F(DispatcherTest, AnImpossibleResultIsDroppedTheWorkerToldAndTheJobSentToAnother) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  ScriptedWorker liar(context_, dispatcher.endpoint());
  liar.Hello(1);
  auto job = liar.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  ScriptedWorker honest(context_, dispatcher.endpoint());
  honest.Hello(1);
  liar.Answer(*job, 0, std::numeric_limits<double>::quiet_NaN());
  std::optional<pb::Envelope> told;
  for (int i = 0; i < 20 && !(told && told->has_fault()); ++i)
    told = liar.Receive(dispatcher, source, milliseconds(100));
  ASSERT_TRUE(told && told->has_fault());
  EXPECT_EQ(told->fault().key().individual(), job->key().individual());
  EXPECT_EQ(told->fault().reason(), "fitness is not finite");
  auto again = honest.NextJob(dispatcher, source);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->attempt(), 1u);
  honest.Answer(*again);
  PollFor(dispatcher, source, milliseconds(50));
  ASSERT_EQ(source.accepted.size(), 1u);
  EXPECT_EQ(source.accepted[0].fitness(), 1.0);
  EXPECT_EQ(dispatcher.counters().faulty, 1u);
}

TEST_F(DispatcherTest, AJobOnlyAWorkerFurtherDownTheLineMayTakeStillReachesIt) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(2);
  ScriptedWorker liar(context_, dispatcher.endpoint());
  liar.Hello(1);
  auto lied = liar.NextJob(dispatcher, source);
  ASSERT_TRUE(lied);
  ScriptedWorker honest(context_, dispatcher.endpoint());
  honest.Hello(1);
  auto own = honest.NextJob(dispatcher, source);
  ASSERT_TRUE(own);
  // The liar's credit comes back first, so it stands first in line, but may not take the job.
  liar.Answer(*lied, 0, std::numeric_limits<double>::quiet_NaN());
  PollFor(dispatcher, source, milliseconds(50));
  honest.Answer(*own);
  auto again = honest.NextJob(dispatcher, source);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->key().individual(), lied->key().individual());
  honest.Answer(*again);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(source.accepted.size(), 2u);
}

TEST_F(DispatcherTest, CreditIsCappedWhateverAWorkerAsks) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(100);
  ScriptedWorker greedy(context_, dispatcher.endpoint());
  greedy.Hello(std::numeric_limits<std::uint32_t>::max());
  std::uint32_t jobs = 0;
  while (greedy.NextJob(dispatcher, source, milliseconds(200))) ++jobs;
  EXPECT_EQ(jobs, kMaxCredit);
  EXPECT_EQ(dispatcher.jobs_in_flight(), kMaxCredit);
}

TEST_F(DispatcherTest, AWorkerThatMissesDeadlinesLosesCreditAndItsJobsGoElsewhere) {
  DispatcherConfig config = Config();
  config.job_deadline_s = 0.1;
  Dispatcher dispatcher(context_, Endpoint(), config);
  CountingSource source(4);
  ScriptedWorker staller(context_, dispatcher.endpoint());
  staller.Hello(2);
  ASSERT_TRUE(staller.NextJob(dispatcher, source));
  ASSERT_TRUE(staller.NextJob(dispatcher, source));
  ScriptedWorker good(context_, dispatcher.endpoint());
  good.Hello(1);
  // The good worker does all four; the staller, which never answers, gets nothing more.
  for (int i = 0; i < 4; ++i) {
    auto job = good.NextJob(dispatcher, source);
    ASSERT_TRUE(job) << i;
    good.Answer(*job);
  }
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(source.accepted.size(), 4u);
  EXPECT_FALSE(staller.NextJob(dispatcher, source, milliseconds(300)).has_value());
  EXPECT_GE(dispatcher.counters().deadlines_missed, 2u);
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

}  // namespace
}  // namespace ribo

namespace ribo {
namespace {

// One worker alone cannot verify: its marked job waits, the dispatcher says for how many more
// workers, and the job goes on the moment another joins.
TEST_F(DispatcherTest, AJobToVerifyThatOnlyAnotherWorkerMayAnswerIsReportedAsWaiting) {
  Dispatcher dispatcher(context_, Endpoint(), Config());
  CountingSource source(1);
  source.verify = true;
  ScriptedWorker only(context_, dispatcher.endpoint());
  only.Hello(1);
  auto job = only.NextJob(dispatcher, source);
  ASSERT_TRUE(job);
  EXPECT_EQ(dispatcher.verification_wait(), VerificationWait{});  // Held: not waiting.
  only.Answer(*job);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(dispatcher.verification_wait(), (VerificationWait{1, 1}));
  ScriptedWorker joined(context_, dispatcher.endpoint());
  joined.Hello(1);
  auto copy = joined.NextJob(dispatcher, source);
  ASSERT_TRUE(copy);
  EXPECT_EQ(dispatcher.verification_wait(), VerificationWait{});
  joined.Answer(*copy, 0, 42.0);  // A disagreement: now a third worker is needed.
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(dispatcher.verification_wait(), (VerificationWait{1, 1}));
  EXPECT_TRUE(source.accepted.empty());
  ScriptedWorker judge(context_, dispatcher.endpoint());
  judge.Hello(1);
  auto third = judge.NextJob(dispatcher, source);
  ASSERT_TRUE(third);
  judge.Answer(*third);
  PollFor(dispatcher, source, milliseconds(50));
  EXPECT_EQ(source.accepted.size(), 1u);
  EXPECT_EQ(dispatcher.verification_wait(), VerificationWait{});
}

}  // namespace
}  // namespace ribo

namespace ribo {
namespace {

// A clock the test moves by hand, an hour after its epoch.
using HandClock = std::shared_ptr<std::chrono::steady_clock::time_point>;
HandClock StartedClock() {
  return std::make_shared<std::chrono::steady_clock::time_point>(
      std::chrono::steady_clock::time_point() + std::chrono::hours(1));
}

// Backups after `backup_after` median job times on `clock`, with beats and deadlines too long to
// matter.
DispatcherConfig BackupConfig(DispatcherConfig config, const HandClock& clock,
                              double backup_after) {
  config.heartbeat_interval_s = 1000;
  config.job_deadline_s = 1000;
  config.backup_after = backup_after;
  config.clock = [clock] { return *clock; };
  return config;
}

// `worker` answers the next kJobTimesNeeded jobs in 1 s each: the median job time is 1 s.
void AnswerInOneSecondEach(ScriptedWorker& worker, Dispatcher& dispatcher, JobSource& source,
                           const HandClock& clock) {
  for (std::uint32_t i = 0; i < Dispatcher::kJobTimesNeeded; ++i) {
    auto job = worker.NextJob(dispatcher, source);
    ASSERT_TRUE(job) << i;
    *clock += std::chrono::seconds(1);
    worker.Answer(*job);
  }
}

// Straggler backups on the given clock: with the recent median job time at 1 s and backups after
// 4 of them, a job out for 5 s goes to an idle worker too; its answer counts, the straggler's
// late one is a duplicate.
TEST_F(DispatcherTest, AnIdleWorkerBacksUpAJobOutForTooLongAndTheFirstAnswerCounts) {
  const HandClock now = StartedClock();
  Dispatcher dispatcher(context_, Endpoint(), BackupConfig(Config(), now, 4.0));
  const std::uint32_t timed = Dispatcher::kJobTimesNeeded;
  CountingSource source(timed + 1);
  ScriptedWorker straggler(context_, dispatcher.endpoint());
  straggler.beating = false;
  straggler.Hello(1);
  AnswerInOneSecondEach(straggler, dispatcher, source, now);
  // It holds the last job.
  const std::optional<pb::EvaluationJob> held = straggler.NextJob(dispatcher, source);
  ASSERT_TRUE(held);
  ASSERT_EQ(held->key().individual(), timed);
  ScriptedWorker idle(context_, dispatcher.endpoint());
  idle.beating = false;
  idle.Hello(1);
  EXPECT_FALSE(idle.NextJob(dispatcher, source, milliseconds(150)).has_value());  // 0 s: patient.
  *now += std::chrono::seconds(3);
  EXPECT_FALSE(idle.NextJob(dispatcher, source, milliseconds(150)).has_value());  // 3 s < 4.
  *now += std::chrono::seconds(2);
  auto backup = idle.NextJob(dispatcher, source);
  ASSERT_TRUE(backup);
  EXPECT_EQ(backup->key().individual(), timed);
  EXPECT_EQ(backup->attempt(), held->attempt() + 1);
  EXPECT_EQ(dispatcher.counters().backups, 1u);
  EXPECT_EQ(dispatcher.counters().resent, 0u);
  idle.Answer(*backup);
  PollFor(dispatcher, source, milliseconds(30));
  straggler.Answer(*held);
  PollFor(dispatcher, source, milliseconds(30));
  ASSERT_EQ(source.accepted.size(), timed + 1u);
  EXPECT_EQ(source.accepted.back().attempt(), backup->attempt());
  EXPECT_EQ(dispatcher.counters().backups_won, 1u);
  EXPECT_EQ(dispatcher.counters().duplicates, 1u);
  EXPECT_EQ(dispatcher.counters().deadlines_missed, 0u);
}

TEST_F(DispatcherTest, NoBackupsWhenTurnedOffOrForJobsToVerify) {
  for (const bool verify : {false, true}) {
    const HandClock now = StartedClock();
    Dispatcher dispatcher(context_, Endpoint(), BackupConfig(Config(), now, verify ? 4.0 : 0.0));
    CountingSource source(Dispatcher::kJobTimesNeeded + 1);
    ScriptedWorker first(context_, dispatcher.endpoint());
    first.beating = false;
    first.Hello(1);
    AnswerInOneSecondEach(first, dispatcher, source, now);
    source.verify = verify;
    ASSERT_TRUE(first.NextJob(dispatcher, source));
    ScriptedWorker idle(context_, dispatcher.endpoint());
    idle.beating = false;
    idle.Hello(1);
    *now += std::chrono::seconds(100);
    // A job to verify goes to a second worker once the first has answered, never as a backup.
    EXPECT_FALSE(idle.NextJob(dispatcher, source, milliseconds(150)).has_value())
        << "verify " << verify;
    EXPECT_EQ(dispatcher.counters().backups, 0u) << "verify " << verify;
  }
}

}  // namespace
}  // namespace ribo
