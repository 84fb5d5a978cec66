// The master's protocol state machine, transition by transition, with the time set by hand:
// credit, loss, deadlines, backups, verification and quarantine, stale, duplicate, unsolicited
// and malformed messages, refusals and rate-limited lines.
#include "master/cluster/dispatcher_core.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <memory>

#include "common/net/envelope.h"
#include "tests/master/cluster/counting_source.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using testing::CountingSource;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;
using Clock = DispatcherCore::Clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

DispatcherCoreConfig Config() {
  DispatcherCoreConfig config;
  config.sweep_id = "sweep";
  config.epoch = 4;
  return config;
}

std::string Hello(std::uint32_t credit, const std::string& host = "test") {
  pb::Envelope hello;
  hello.mutable_hello()->set_credit(credit);
  hello.mutable_hello()->set_model_version(kModelVersion);
  hello.mutable_hello()->set_host(host);
  hello.mutable_hello()->set_pid(7);
  return EncodeEnvelope(hello);
}

std::string Heartbeat() {
  pb::Envelope beat;
  beat.mutable_heartbeat();
  return EncodeEnvelope(beat);
}

// The answer to `job`, with the fitness an honest worker gives unless told otherwise.
std::string Answer(const pb::EvaluationJob& job, std::optional<double> fitness = std::nullopt,
                   std::uint64_t epoch_offset = 0) {
  pb::Envelope envelope;
  pb::EvaluationResult& result = *envelope.mutable_result();
  result.set_sweep_id(job.sweep_id());
  result.set_epoch(job.epoch() + epoch_offset);
  *result.mutable_key() = job.key();
  result.set_attempt(job.attempt());
  result.set_status(pb::OK);
  result.set_fitness(fitness.value_or(1.0 + job.key().individual()));
  result.set_compute_time_s(0.5);
  return EncodeEnvelope(envelope);
}

// The core between scripted workers: each call's messages go to the mailbox of their peer, and
// its lines to the log, in order. The time moves only when a test moves it.
class DispatcherCoreTest : public ::testing::Test {
 protected:
  void Start(const DispatcherCoreConfig& config) {
    core_ = std::make_unique<DispatcherCore>(config);
  }
  void Take(DispatcherActions actions) {
    for (PeerMessage& message : actions.send) {
      Result<pb::Envelope> envelope = DecodeEnvelope(message.bytes);
      ASSERT_TRUE(envelope.ok()) << envelope.error();
      mail_[message.peer].push_back(*envelope);
      marks_[message.peer].push_back(message.lost_if_unsent ? message.lost_if_unsent : "");
    }
    for (LogLine& line : actions.log) log_.push_back(std::move(line));
  }
  // `bytes` from `peer`, then the time passing as after every batch of messages.
  void From(const std::string& peer, const std::string& bytes) {
    Take(core_->Receive(peer, bytes, "", now_, source_));
    Tick();
  }
  void Tick() { Take(core_->Tick(now_, source_)); }
  void Pass(Clock::duration time) {
    now_ += time;
    Tick();
  }
  // What `peer` was sent since the last look.
  std::vector<pb::Envelope> Mail(const std::string& peer) {
    std::vector<pb::Envelope> mail = std::move(mail_[peer]);
    mail_[peer].clear();
    marks_[peer].clear();
    return mail;
  }
  // The jobs among it, in order.
  std::vector<pb::EvaluationJob> Jobs(const std::string& peer) {
    std::vector<pb::EvaluationJob> jobs;
    for (const pb::Envelope& envelope : Mail(peer)) {
      if (envelope.has_job()) jobs.push_back(envelope.job());
    }
    return jobs;
  }
  // The one job `peer` was sent since the last look.
  pb::EvaluationJob OneJob(const std::string& peer) {
    std::vector<pb::EvaluationJob> jobs = Jobs(peer);
    EXPECT_THAT(jobs, SizeIs(1)) << "jobs to " << peer;
    return jobs.empty() ? pb::EvaluationJob() : jobs[0];
  }
  // The bodies of what `peer` was sent since the last look ("welcome", "job", ...).
  std::vector<std::string> Bodies(const std::string& peer) {
    std::vector<std::string> bodies;
    for (const pb::Envelope& envelope : Mail(peer)) bodies.push_back(BodyName(envelope));
    return bodies;
  }
  std::vector<std::string> LogTexts() const {
    std::vector<std::string> texts;
    for (const LogLine& line : log_) texts.push_back(line.text);
    return texts;
  }
  const DispatcherCounters& counters() const { return core_->counters(); }

  Clock::time_point now_ = Clock::time_point() + std::chrono::hours(1);
  CountingSource source_{1};
  std::unique_ptr<DispatcherCore> core_ = std::make_unique<DispatcherCore>(Config());
  std::map<std::string, std::vector<pb::Envelope>> mail_;
  std::map<std::string, std::vector<std::string>> marks_;  // lost_if_unsent of each message.
  std::vector<LogLine> log_;
};

TEST_F(DispatcherCoreTest, AHelloIsWelcomedWithTheSweepAndEpochAndJobsFillItsCredit) {
  source_.count = 5;
  From("a", Hello(2));
  const std::vector<pb::Envelope> mail = Mail("a");
  ASSERT_THAT(mail, SizeIs(3));
  ASSERT_TRUE(mail[0].has_welcome());
  EXPECT_EQ(mail[0].welcome().sweep_id(), "sweep");
  EXPECT_EQ(mail[0].welcome().epoch(), 4u);
  EXPECT_EQ(mail[0].welcome().heartbeat_interval_s(), 1.0);
  ASSERT_TRUE(mail[1].has_job() && mail[2].has_job());
  EXPECT_EQ(mail[1].job().sweep_id(), "sweep");
  EXPECT_EQ(mail[1].job().epoch(), 4u);
  EXPECT_EQ(mail[1].job().attempt(), 0u);
  EXPECT_EQ(mail[2].job().key().individual(), 1u);
  EXPECT_EQ(core_->jobs_in_flight(), 2u);
  EXPECT_EQ(core_->workers(), 1u);
  EXPECT_THAT(LogTexts(), ElementsAre("worker test:7 joined (credit 2); 1 workers"));
}

TEST_F(DispatcherCoreTest, EachResultReachesTheSourceOnceAndFreesACredit) {
  source_.count = 5;
  From("a", Hello(2));
  std::vector<pb::EvaluationJob> held = Jobs("a");
  ASSERT_THAT(held, SizeIs(2));
  Tick();
  EXPECT_THAT(Jobs("a"), IsEmpty()) << "two jobs at once, no more";
  From("a", Answer(held[0]));
  From("a", Answer(held[0]));  // Twice: the worker no longer holds it the second time.
  EXPECT_EQ(counters().unsolicited, 1u);
  for (int i = 0; i < 3; ++i) {
    std::vector<pb::EvaluationJob> jobs = Jobs("a");
    ASSERT_THAT(jobs, SizeIs(1)) << i;
    From("a", Answer(jobs[0]));
  }
  From("a", Answer(held[1]));
  EXPECT_THAT(source_.accepted, SizeIs(5));
  EXPECT_EQ(counters().results, 5u);
  EXPECT_EQ(counters().jobs_sent, 5u);
  EXPECT_EQ(core_->jobs_in_flight(), 0u);
  EXPECT_FALSE(source_.origins[0].verified);
  EXPECT_EQ(source_.origins[0].worker, "a");
}

TEST_F(DispatcherCoreTest, CreditIsCappedWhateverAWorkerAsks) {
  source_.count = 100;
  From("greedy", Hello(std::numeric_limits<std::uint32_t>::max()));
  EXPECT_THAT(Jobs("greedy"), SizeIs(kMaxCredit));
  EXPECT_EQ(core_->jobs_in_flight(), kMaxCredit);
}

TEST_F(DispatcherCoreTest, AWorkerSentNothingForAnIntervalGetsAHeartbeat) {
  source_.count = 0;
  From("a", Hello(1));
  EXPECT_THAT(Bodies("a"), ElementsAre("welcome"));
  Pass(milliseconds(980));
  EXPECT_THAT(Bodies("a"), IsEmpty());
  Pass(milliseconds(20));
  ASSERT_THAT(Bodies("a"), ElementsAre("heartbeat"));
  Pass(milliseconds(500));
  EXPECT_THAT(Bodies("a"), IsEmpty());
}

TEST_F(DispatcherCoreTest, JobsAndHeartbeatsThatCannotBeSentLoseTheirWorker) {
  source_.count = 1;
  From("a", Hello(1));
  ASSERT_THAT(marks_["a"], ElementsAre("", "cannot be reached"));  // The welcome, the job.
  ASSERT_THAT(Jobs("a"), SizeIs(1));
  Pass(seconds(1));
  ASSERT_THAT(marks_["a"], ElementsAre("fell silent"));
}

TEST_F(DispatcherCoreTest, AnUnreachableWorkerIsLostAndItsJobGoesToAnother) {
  source_.count = 1;
  From("a", Hello(1));
  const pb::EvaluationJob job = OneJob("a");
  From("b", Hello(1));
  EXPECT_THAT(Jobs("b"), IsEmpty());
  Take(core_->Unreachable("a", "cannot be reached", now_, source_));
  EXPECT_EQ(core_->workers(), 1u);
  EXPECT_EQ(counters().workers_lost, 1u);
  EXPECT_THAT(LogTexts(), ::testing::Contains("worker test:7 cannot be reached; 1 of its jobs go "
                                              "back to the queue; 1 workers left"));
  const pb::EvaluationJob again = OneJob("b");
  EXPECT_EQ(again.key().individual(), job.key().individual());
  EXPECT_EQ(again.attempt(), 1u);
  From("a", Answer(job));  // From a worker it no longer knows: dropped, and asked to say hello.
  EXPECT_EQ(counters().unsolicited, 1u);
  EXPECT_THAT(Bodies("a"), ElementsAre("reset"));
  From("b", Answer(again));
  EXPECT_THAT(source_.accepted, SizeIs(1));
}

TEST_F(DispatcherCoreTest, JobsOfAWorkerSilentForThreeBeatsGoToAnother) {
  DispatcherCoreConfig config = Config();
  config.heartbeat_interval_s = 0.1;  // Lost after 0.3 s of silence.
  Start(config);
  source_.count = 2;
  From("silent", Hello(2));
  ASSERT_THAT(Jobs("silent"), SizeIs(2));
  From("healthy", Hello(1));
  Pass(milliseconds(200));
  From("healthy", Heartbeat());
  Pass(milliseconds(100));
  EXPECT_EQ(core_->workers(), 2u) << "0.3 s is not more than three beats";
  From("healthy", Heartbeat());
  Pass(milliseconds(20));  // Silence is checked every 20 ms.
  EXPECT_EQ(core_->workers(), 1u);
  EXPECT_EQ(counters().workers_lost, 1u);
  // The healthy worker gets both jobs in turn, each as attempt 1.
  for (int i = 0; i < 2; ++i) {
    const pb::EvaluationJob job = OneJob("healthy");
    EXPECT_EQ(job.attempt(), 1u) << i;
    From("healthy", Answer(job));
  }
  EXPECT_THAT(source_.accepted, SizeIs(2));
  EXPECT_EQ(counters().resent, 2u);
}

TEST_F(DispatcherCoreTest, SayingHelloAgainLosesTheJobsOfTheFirstHello) {
  source_.count = 1;
  From("a", Hello(1));
  const pb::EvaluationJob job = OneJob("a");
  From("a", Hello(1));
  EXPECT_EQ(counters().workers_lost, 1u);
  EXPECT_EQ(core_->workers(), 1u);
  std::vector<pb::Envelope> mail = Mail("a");
  ASSERT_THAT(mail, SizeIs(2));
  EXPECT_TRUE(mail[0].has_welcome());
  ASSERT_TRUE(mail[1].has_job());
  EXPECT_EQ(mail[1].job().attempt(), 1u);
  From("a", Answer(job));  // The attempt it no longer holds.
  EXPECT_EQ(counters().unsolicited, 1u);
  From("a", Answer(mail[1].job()));
  EXPECT_THAT(source_.accepted, SizeIs(1));
}

TEST_F(DispatcherCoreTest, AJobPastItsDeadlineIsSentElsewhereAndTheLateAnswerIsDropped) {
  DispatcherCoreConfig config = Config();
  config.job_deadline_s = 10;
  config.heartbeat_interval_s = 100;
  Start(config);
  From("slow", Hello(1));
  const pb::EvaluationJob job = OneJob("slow");
  From("quick", Hello(1));
  Pass(seconds(10));
  EXPECT_THAT(Jobs("quick"), IsEmpty()) << "not past it yet";
  EXPECT_EQ(counters().deadlines_missed, 0u);
  Pass(milliseconds(20));  // Deadlines are checked every 20 ms.
  const pb::EvaluationJob again = OneJob("quick");
  EXPECT_EQ(again.key().individual(), job.key().individual());
  EXPECT_EQ(again.attempt(), 1u);
  EXPECT_EQ(counters().deadlines_missed, 1u);
  EXPECT_EQ(counters().resent, 1u);
  From("quick", Answer(again));
  From("slow", Answer(job));
  ASSERT_THAT(source_.accepted, SizeIs(1));
  EXPECT_EQ(source_.accepted[0].attempt(), 1u);
  EXPECT_EQ(counters().duplicates, 1u);
  EXPECT_EQ(core_->workers(), 2u);
}

TEST_F(DispatcherCoreTest, AWorkerThatMissesDeadlinesLosesCreditAndItsJobsGoElsewhere) {
  DispatcherCoreConfig config = Config();
  config.job_deadline_s = 1;
  config.heartbeat_interval_s = 100;
  Start(config);
  source_.count = 4;
  From("staller", Hello(2));
  const std::vector<pb::EvaluationJob> stalled = Jobs("staller");
  ASSERT_THAT(stalled, SizeIs(2));
  Pass(seconds(2));
  EXPECT_EQ(counters().deadlines_missed, 2u);
  // The good worker does all four, the two late ones first.
  From("good", Hello(1));
  for (int i = 0; i < 4; ++i) {
    const pb::EvaluationJob job = OneJob("good");
    EXPECT_EQ(job.attempt(), i < 2 ? 1u : 0u) << i;
    From("good", Answer(job));
  }
  EXPECT_THAT(source_.accepted, SizeIs(4));
  EXPECT_EQ(core_->jobs_in_flight(), 0u);
  // The staller's late answer is a duplicate, and its credit stays lost: with two jobs new, the
  // good worker takes one and the staller, which still holds the other late job, none.
  source_.count = 6;
  From("staller", Answer(stalled[0]));
  EXPECT_EQ(counters().duplicates, 1u);
  EXPECT_THAT(Jobs("staller"), IsEmpty());
  EXPECT_THAT(Jobs("good"), SizeIs(1));
}

TEST_F(DispatcherCoreTest, ResultsOfAnotherEpochOrSweepAreStale) {
  From("a", Hello(1));
  const pb::EvaluationJob job = OneJob("a");
  From("a", Answer(job, std::nullopt, /*epoch_offset=*/1));
  pb::EvaluationJob other_sweep = job;
  other_sweep.set_sweep_id("another");
  From("a", Answer(other_sweep));
  EXPECT_THAT(source_.accepted, IsEmpty());
  EXPECT_EQ(counters().stale, 2u);
  From("a", Answer(job));
  EXPECT_THAT(source_.accepted, SizeIs(1));
}

TEST_F(DispatcherCoreTest, AWorkerOfAnotherProtocolVersionIsRefused) {
  pb::Envelope hello;
  hello.set_protocol_version(kProtocolVersion + 1);
  hello.mutable_hello()->set_credit(1);
  hello.mutable_hello()->set_model_version(kModelVersion);
  hello.mutable_hello()->set_host(std::string(1000, 'h'));
  From("a", hello.SerializeAsString());
  const std::vector<pb::Envelope> mail = Mail("a");
  ASSERT_THAT(mail, SizeIs(1));
  ASSERT_TRUE(mail[0].has_refusal());
  EXPECT_THAT(mail[0].refusal().reason(), HasSubstr("protocol version 2"));
  EXPECT_EQ(core_->workers(), 0u);
  EXPECT_EQ(counters().refused, 1u);
  // The host name is cut for the log.
  ASSERT_THAT(log_, SizeIs(1));
  EXPECT_EQ(log_[0].level, LogLevel::kWarn);
  EXPECT_THAT(log_[0].text, HasSubstr("refused a worker on " + std::string(64, 'h') + "..."));
  EXPECT_THAT(log_[0].text, ::testing::Not(HasSubstr(std::string(65, 'h'))));
}

TEST_F(DispatcherCoreTest, AWorkerOfAnotherModelIsRefusedWithOneLineNamingBoth) {
  // A worker built before a field of the job existed would evaluate under its old model.
  for (const std::uint32_t theirs : {kModelVersion + 1, 0U}) {
    pb::Envelope hello;
    hello.mutable_hello()->set_credit(1);
    hello.mutable_hello()->set_host("old-build");
    hello.mutable_hello()->set_pid(9);
    if (theirs != 0) hello.mutable_hello()->set_model_version(theirs);
    From("w" + std::to_string(theirs), EncodeEnvelope(hello));
    const std::vector<pb::Envelope> mail = Mail("w" + std::to_string(theirs));
    ASSERT_THAT(mail, SizeIs(1));
    ASSERT_TRUE(mail[0].has_refusal());
    EXPECT_THAT(mail[0].refusal().reason(), HasSubstr("model version " + std::to_string(theirs)));
    EXPECT_THAT(mail[0].refusal().reason(),
                HasSubstr("is not this master's " + std::to_string(kModelVersion)));
    if (theirs == 0) {
      EXPECT_THAT(mail[0].refusal().reason(), HasSubstr("a build before model versions"));
    }
  }
  EXPECT_EQ(core_->workers(), 0u);
  EXPECT_EQ(counters().refused, 2u);
  ASSERT_THAT(log_, SizeIs(2));
  EXPECT_THAT(log_[0].text, HasSubstr("refused a worker on old-build pid 9: model version " +
                                      std::to_string(kModelVersion + 1) + " is not this master's " +
                                      std::to_string(kModelVersion)));
  EXPECT_THAT(source_.accepted, IsEmpty());
}

TEST_F(DispatcherCoreTest, GarbageIsCountedAndDroppedAndWorkGoesOn) {
  From("a", std::string("\xff\x00\x13garbage", 10));
  From("a", "");
  From("a", pb::Envelope().SerializeAsString());  // Well-formed protobuf with no body.
  From("a", std::string(kMaxMessageBytes + 1, 'x'));
  Take(core_->Misframed("a", 3, now_));
  EXPECT_EQ(counters().malformed, 5u);
  EXPECT_THAT(LogTexts().back(), HasSubstr("dropped a message of 3 frames (expected 2)"));
  EXPECT_THAT(Mail("a"), IsEmpty());
  From("a", Hello(1));
  From("a", Answer(OneJob("a")));
  EXPECT_THAT(source_.accepted, SizeIs(1));
}

TEST_F(DispatcherCoreTest, AnUnknownWorkerIsAskedToSayHello) {
  From("a", Heartbeat());
  EXPECT_THAT(Bodies("a"), ElementsAre("reset"));
  EXPECT_EQ(core_->workers(), 0u);
}

// A peer that never said hello, with the sweep id and epoch guessed right, changes nothing.
TEST_F(DispatcherCoreTest, AResultFromAPeerThatHoldsNoJobIsDropped) {
  From("worker", Hello(1));
  const pb::EvaluationJob job = OneJob("worker");
  From("intruder", Answer(job));
  EXPECT_THAT(source_.accepted, IsEmpty());
  EXPECT_EQ(counters().unsolicited, 1u);
  EXPECT_THAT(LogTexts().back(), HasSubstr("from an unknown peer, which does not hold it"));
  // Nor does the holder answering an attempt it was not sent.
  pb::EvaluationJob other = job;
  other.set_attempt(7);
  From("worker", Answer(other));
  EXPECT_THAT(source_.accepted, IsEmpty());
  EXPECT_EQ(counters().unsolicited, 2u);
  From("worker", Answer(job));
  EXPECT_THAT(source_.accepted, SizeIs(1));
}

TEST_F(DispatcherCoreTest, AnImpossibleResultIsDroppedTheWorkerToldAndTheJobSentToAnother) {
  From("liar", Hello(1));
  const pb::EvaluationJob job = OneJob("liar");
  From("honest", Hello(1));
  From("liar", Answer(job, std::numeric_limits<double>::quiet_NaN()));
  const std::vector<pb::Envelope> told = Mail("liar");
  ASSERT_THAT(told, SizeIs(1));
  ASSERT_TRUE(told[0].has_fault());
  EXPECT_EQ(told[0].fault().key().individual(), job.key().individual());
  EXPECT_EQ(told[0].fault().attempt(), job.attempt());
  EXPECT_EQ(told[0].fault().reason(), "fitness is not finite");
  const pb::EvaluationJob again = OneJob("honest");
  EXPECT_EQ(again.attempt(), 1u);
  From("honest", Answer(again));
  ASSERT_THAT(source_.accepted, SizeIs(1));
  EXPECT_EQ(source_.accepted[0].fitness(), 1.0);
  EXPECT_EQ(counters().faulty, 1u);
  EXPECT_EQ(core_->workers(), 2u) << "a faulty worker keeps its place";
}

TEST_F(DispatcherCoreTest, AJobOnlyAWorkerFurtherDownTheLineMayTakeStillReachesIt) {
  source_.count = 2;
  From("liar", Hello(1));
  const pb::EvaluationJob lied = OneJob("liar");
  From("honest", Hello(1));
  const pb::EvaluationJob own = OneJob("honest");
  // The liar's credit comes back first, so it stands first in line, but may not take the job.
  From("liar", Answer(lied, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_THAT(Jobs("liar"), IsEmpty());
  From("honest", Answer(own));
  const pb::EvaluationJob again = OneJob("honest");
  EXPECT_EQ(again.key().individual(), lied.key().individual());
  From("honest", Answer(again));
  EXPECT_THAT(source_.accepted, SizeIs(2));
}

// Alone, the one worker that failed a job gets it again: no other could.
TEST_F(DispatcherCoreTest, AJobAWorkerFailedGoesBackToItWhenNoOtherIsThere) {
  From("a", Hello(1));
  const pb::EvaluationJob job = OneJob("a");
  From("a", Answer(job, std::numeric_limits<double>::infinity()));
  const pb::EvaluationJob again = OneJob("a");
  EXPECT_EQ(again.attempt(), 1u);
  From("a", Answer(again));
  EXPECT_THAT(source_.accepted, SizeIs(1));
}

TEST_F(DispatcherCoreTest, AVerifiedJobCountsOnlyWhenASecondWorkerGivesTheSameAnswer) {
  source_.verify = true;
  From("first", Hello(1));
  const pb::EvaluationJob job = OneJob("first");
  From("first", Answer(job));
  EXPECT_THAT(source_.accepted, IsEmpty());
  // Alone, the first worker never gets the job again: an answer must come from another.
  Pass(seconds(2));
  EXPECT_THAT(Jobs("first"), IsEmpty());
  From("second", Hello(1));
  const pb::EvaluationJob copy = OneJob("second");
  EXPECT_EQ(copy.key().individual(), job.key().individual());
  From("second", Answer(copy));
  ASSERT_THAT(source_.accepted, SizeIs(1));
  EXPECT_TRUE(source_.origins[0].verified);
  EXPECT_EQ(source_.origins[0].worker, "first");
  EXPECT_EQ(source_.accepted[0].compute_time_s(), 1.0) << "the time of both answers";
  EXPECT_EQ(counters().verified, 1u);
  EXPECT_EQ(counters().results, 1u);
  EXPECT_EQ(counters().disagreements, 0u);
  EXPECT_THAT(source_.quarantined, IsEmpty());
}

TEST_F(DispatcherCoreTest, ADisagreementIsDecidedByAThirdWorkerAndTheOddOneQuarantined) {
  source_.verify = true;
  From("liar", Hello(1));
  const pb::EvaluationJob job = OneJob("liar");
  From("liar", Answer(job, 42.0));  // Plausible, and wrong.
  From("honest", Hello(1));
  From("honest", Answer(OneJob("honest")));
  EXPECT_THAT(source_.accepted, IsEmpty());
  EXPECT_EQ(counters().disagreements, 1u);
  EXPECT_THAT(
      LogTexts(),
      ::testing::Contains(HasSubstr("workers disagree on job 0/0/0 (2 answers); asking another")));
  From("judge", Hello(1));
  From("judge", Answer(OneJob("judge")));
  ASSERT_THAT(source_.accepted, SizeIs(1));
  EXPECT_EQ(source_.accepted[0].fitness(), 1.0 + job.key().individual());  // The honest answer.
  EXPECT_EQ(source_.origins[0].worker, "honest");
  EXPECT_TRUE(source_.origins[0].verified);
  EXPECT_THAT(source_.quarantined, ElementsAre("liar"));
  EXPECT_EQ(counters().quarantined, 1u);
  EXPECT_EQ(core_->workers(), 2u);
  EXPECT_EQ(log_.back().level, LogLevel::kWarn);  // The liar's loss, after the quarantine.
  EXPECT_THAT(LogTexts(), ::testing::Contains(HasSubstr("quarantined worker test:7")));
  // The liar is told, and refused whatever it says after, a hello included.
  const std::vector<pb::Envelope> told = Mail("liar");
  ASSERT_THAT(told, SizeIs(1));
  ASSERT_TRUE(told[0].has_refusal());
  EXPECT_EQ(told[0].refusal().reason(), kQuarantinedReason);
  From("liar", Hello(1));
  EXPECT_THAT(Bodies("liar"), ElementsAre("refusal"));
  From("liar", Heartbeat());
  EXPECT_THAT(Bodies("liar"), ElementsAre("refusal"));
  EXPECT_EQ(core_->workers(), 2u);
  EXPECT_EQ(counters().refused, 2u);
}

// The quarantined worker's answers to other jobs still being verified no longer count: those
// jobs need two other workers that agree.
TEST_F(DispatcherCoreTest, AQuarantinedWorkersOtherAnswersNoLongerCount) {
  source_.verify = true;
  source_.count = 2;
  From("liar", Hello(2));
  const std::vector<pb::EvaluationJob> jobs = Jobs("liar");
  ASSERT_THAT(jobs, SizeIs(2));
  From("liar", Answer(jobs[1]));  // Honest this time; it will not count.
  From("liar", Answer(jobs[0], 42.0));
  From("honest", Hello(1));
  const pb::EvaluationJob first = OneJob("honest");
  ASSERT_EQ(first.key().individual(), 0u);
  From("honest", Answer(first));  // A disagreement on job 0; it takes job 1 next.
  const pb::EvaluationJob second = OneJob("honest");
  ASSERT_EQ(second.key().individual(), 1u);
  From("judge", Hello(1));
  From("judge", Answer(OneJob("judge")));  // Job 0 decided, the liar quarantined.
  ASSERT_THAT(source_.accepted, SizeIs(1));
  ASSERT_THAT(source_.quarantined, ElementsAre("liar"));
  // Job 1 had the liar's answer alone: the honest worker's does not settle it.
  From("honest", Answer(second));
  EXPECT_THAT(source_.accepted, SizeIs(1));
  From("judge", Answer(OneJob("judge")));
  ASSERT_THAT(source_.accepted, SizeIs(2));
  EXPECT_EQ(source_.accepted[1].key().individual(), 1u);
  EXPECT_EQ(source_.origins[1].worker, "honest");
}

TEST_F(DispatcherCoreTest, TwoWorkersThatAgreeOnAnImpossibleResultBothCountForNothing) {
  source_.verify = true;
  for (const char* peer : {"a", "b", "c", "d"}) From(peer, Hello(1));
  From("a", Answer(OneJob("a"), std::numeric_limits<double>::quiet_NaN()));
  From("b", Answer(OneJob("b"), std::numeric_limits<double>::quiet_NaN()));
  EXPECT_THAT(source_.accepted, IsEmpty());
  EXPECT_EQ(counters().faulty, 1u);
  EXPECT_THAT(Bodies("b"), ElementsAre("fault"));
  From("c", Answer(OneJob("c")));
  From("d", Answer(OneJob("d")));
  ASSERT_THAT(source_.accepted, SizeIs(1));
  EXPECT_EQ(source_.origins[0].worker, "c");
  EXPECT_THAT(source_.quarantined, IsEmpty());
}

// One worker alone cannot verify: its marked job waits, the core says for how many more
// workers (once, in the log), and the job goes on the moment another joins.
TEST_F(DispatcherCoreTest, AJobToVerifyThatOnlyAnotherWorkerMayAnswerIsReportedAsWaiting) {
  source_.verify = true;
  From("only", Hello(1));
  const pb::EvaluationJob job = OneJob("only");
  EXPECT_EQ(core_->verification_wait(), VerificationWait{});  // Held: not waiting.
  From("only", Answer(job));
  EXPECT_EQ(core_->verification_wait(), (VerificationWait{1, 1}));
  EXPECT_EQ(log_.back().level, LogLevel::kWarn);
  EXPECT_THAT(log_.back().text, HasSubstr("1 jobs to verify wait for 1 more workers"));
  const std::size_t lines = log_.size();
  Pass(seconds(1));
  EXPECT_THAT(log_, SizeIs(lines)) << "said once";
  From("joined", Hello(1));
  const pb::EvaluationJob copy = OneJob("joined");
  EXPECT_EQ(core_->verification_wait(), VerificationWait{});
  EXPECT_EQ(log_.back().text, "no job to verify waits for another worker any more");
  From("joined", Answer(copy, 42.0));  // A disagreement: now a third worker is needed.
  EXPECT_EQ(core_->verification_wait(), (VerificationWait{1, 1}));
  EXPECT_THAT(source_.accepted, IsEmpty());
  From("judge", Hello(1));
  From("judge", Answer(OneJob("judge")));
  EXPECT_THAT(source_.accepted, SizeIs(1));
  EXPECT_EQ(core_->verification_wait(), VerificationWait{});
}

// Backups after `backup_after` median job times, with beats and deadlines too long to matter.
DispatcherCoreConfig BackupConfig(double backup_after) {
  DispatcherCoreConfig config = Config();
  config.heartbeat_interval_s = 1000;
  config.job_deadline_s = 1000;
  config.backup_after = backup_after;
  return config;
}

class DispatcherCoreBackupTest : public DispatcherCoreTest {
 protected:
  // `peer` answers the next kJobTimesNeeded jobs in 1 s each: the median job time is 1 s. The
  // job handed out after the last is marked for verification when `verify_the_next`.
  void AnswerInOneSecondEach(const std::string& peer, bool verify_the_next = false) {
    for (std::uint32_t i = 0; i < DispatcherCore::kJobTimesNeeded; ++i) {
      const pb::EvaluationJob job = OneJob(peer);
      now_ += seconds(1);
      if (i + 1 == DispatcherCore::kJobTimesNeeded) source_.verify = verify_the_next;
      From(peer, Answer(job));
    }
  }
};

// With the recent median job time at 1 s and backups after 4 of them, a job out for 4 s goes to
// an idle worker too; its answer counts, and the straggler's late one is a duplicate.
TEST_F(DispatcherCoreBackupTest, AnIdleWorkerBacksUpAJobOutForTooLongAndTheFirstAnswerCounts) {
  Start(BackupConfig(4.0));
  const std::uint32_t timed = DispatcherCore::kJobTimesNeeded;
  source_.count = timed + 1;
  From("straggler", Hello(1));
  AnswerInOneSecondEach("straggler");
  const pb::EvaluationJob held = OneJob("straggler");
  ASSERT_EQ(held.key().individual(), timed);
  From("idle", Hello(1));
  EXPECT_THAT(Jobs("idle"), IsEmpty()) << "0 s: patient";
  Pass(seconds(3));
  EXPECT_THAT(Jobs("idle"), IsEmpty()) << "3 s < 4";
  Pass(seconds(1));
  const pb::EvaluationJob backup = OneJob("idle");
  EXPECT_EQ(backup.key().individual(), timed);
  EXPECT_EQ(backup.attempt(), held.attempt() + 1);
  EXPECT_EQ(counters().backups, 1u);
  EXPECT_EQ(counters().resent, 0u);
  From("idle", Answer(backup));
  From("straggler", Answer(held));
  ASSERT_THAT(source_.accepted, SizeIs(timed + 1));
  EXPECT_EQ(source_.accepted.back().attempt(), backup.attempt());
  EXPECT_EQ(counters().backups_won, 1u);
  EXPECT_EQ(counters().duplicates, 1u);
  EXPECT_EQ(counters().deadlines_missed, 0u);
}

// A straggler beaten by a backup is given one job fewer at a time until it answers one first.
TEST_F(DispatcherCoreBackupTest, AStragglerWhoseBackupWonLosesACredit) {
  Start(BackupConfig(2.0));
  source_.count = 2;
  From("straggler", Hello(2));
  const std::vector<pb::EvaluationJob> held = Jobs("straggler");
  ASSERT_THAT(held, SizeIs(2));
  source_.count += DispatcherCore::kJobTimesNeeded;
  From("fast", Hello(1));
  AnswerInOneSecondEach("fast");
  // Nothing new to send: the fast worker backs up the straggler's first job, out for 8 s.
  const pb::EvaluationJob backup = OneJob("fast");
  EXPECT_EQ(backup.key().individual(), held[0].key().individual());
  source_.count += 3;
  From("fast", Answer(backup));
  EXPECT_EQ(counters().backups_won, 1u);
  EXPECT_THAT(Jobs("fast"), SizeIs(1));
  // Its late answer frees a credit it may no longer use while it holds its other job.
  From("straggler", Answer(held[0]));
  EXPECT_EQ(counters().duplicates, 1u);
  EXPECT_THAT(Jobs("straggler"), IsEmpty());
  // Its next answer counts, and earns the credit back: it takes both jobs left.
  From("straggler", Answer(held[1]));
  EXPECT_THAT(Jobs("straggler"), SizeIs(2));
}

TEST_F(DispatcherCoreBackupTest, NoBackupsBeforeEnoughJobTimesAreKnown) {
  Start(BackupConfig(2.0));
  source_.count = 2;
  From("first", Hello(1));
  const pb::EvaluationJob timed = OneJob("first");
  now_ += seconds(1);
  From("first", Answer(timed));
  ASSERT_THAT(Jobs("first"), SizeIs(1));
  From("idle", Hello(1));
  Pass(seconds(100));
  EXPECT_THAT(Jobs("idle"), IsEmpty());
  EXPECT_EQ(counters().backups, 0u);
}

TEST_F(DispatcherCoreBackupTest, NoBackupsWhenTurnedOffOrForJobsToVerify) {
  for (const bool verify : {false, true}) {
    Start(BackupConfig(verify ? 4.0 : 0.0));
    source_ = CountingSource(DispatcherCore::kJobTimesNeeded + 1);
    mail_.clear();
    From("first", Hello(1));
    AnswerInOneSecondEach("first", verify);
    ASSERT_THAT(Jobs("first"), SizeIs(1));
    From("idle", Hello(1));
    Pass(seconds(100));
    // A job to verify goes to a second worker once the first has answered, never as a backup.
    EXPECT_THAT(Jobs("idle"), IsEmpty()) << "verify " << verify;
    EXPECT_EQ(counters().backups, 0u) << "verify " << verify;
  }
}

TEST_F(DispatcherCoreTest, LinesAPeerCausesAreRateLimitedAndTheNextSaysHowManyWereLeftOut) {
  for (int i = 0; i < 8; ++i) From("noisy", "garbage");
  EXPECT_EQ(counters().malformed, 8u);
  EXPECT_THAT(log_, SizeIs(5)) << "five lines a peer per minute";
  EXPECT_EQ(counters().log_lines_suppressed, 3u);
  From("other", "garbage");
  EXPECT_THAT(log_.back().text, HasSubstr("(3 lines like it left out)"));
  Pass(seconds(60));
  From("noisy", "garbage");
  EXPECT_THAT(log_, SizeIs(7));
  EXPECT_THAT(log_.back().text, ::testing::Not(HasSubstr("left out")));
}

TEST_F(DispatcherCoreTest, GoodbyeGoesToEveryWorker) {
  source_.count = 0;
  From("a", Hello(1));
  From("b", Hello(1));
  (void)Mail("a");
  (void)Mail("b");
  Take(core_->Goodbye(now_));
  EXPECT_THAT(Bodies("a"), ElementsAre("goodbye"));
  EXPECT_THAT(Bodies("b"), ElementsAre("goodbye"));
}

}  // namespace
}  // namespace ribo
