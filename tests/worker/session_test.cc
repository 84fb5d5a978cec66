// The worker's protocol state machine, transition by transition, with the time given.
#include "worker/serve/session.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/cli/exit_status.h"
#include "common/net/envelope.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;
using Clock = WorkerSession::Clock;
using std::chrono::milliseconds;

SessionConfig Config() {
  SessionConfig config;
  config.credit = 2;
  config.heartbeat_interval_s = 1.0;
  config.missed_beats = 3;
  config.min_backoff_s = 0.1;
  config.max_backoff_s = 0.5;
  config.host = "node-7";
  config.pid = 42;
  return config;
}

pb::Envelope Decode(const std::string& bytes) {
  Result<pb::Envelope> envelope = DecodeEnvelope(bytes);
  EXPECT_TRUE(envelope.ok()) << envelope.error();
  return envelope.ok() ? *envelope : pb::Envelope();
}

std::string Welcome(double heartbeat_s = 0.5) {
  pb::Envelope e;
  e.mutable_welcome()->set_sweep_id("sweep-1");
  e.mutable_welcome()->set_epoch(3);
  e.mutable_welcome()->set_heartbeat_interval_s(heartbeat_s);
  return EncodeEnvelope(std::move(e));
}

std::string Job(std::uint32_t individual) {
  pb::Envelope e;
  e.mutable_job()->mutable_key()->set_individual(individual);
  return EncodeEnvelope(std::move(e));
}

template <class Body>
std::string Message(Body body) {
  pb::Envelope e;
  body(e);
  return EncodeEnvelope(std::move(e));
}

class Session : public ::testing::Test {
 protected:
  Clock::time_point At(int ms) const { return start_ + milliseconds(ms); }
  void Join() {
    (void)session_.Connect(At(0));
    (void)session_.Receive(Welcome(), At(10));
  }
  const Clock::time_point start_ = Clock::time_point() + std::chrono::hours(1);
  WorkerSession session_{Config()};
};

TEST_F(Session, ConnectSaysHelloWithCreditHostAndPid) {
  const SessionActions actions = session_.Connect(At(0));
  ASSERT_THAT(actions.send, SizeIs(1));
  const pb::Envelope hello = Decode(actions.send[0]);
  ASSERT_TRUE(hello.has_hello());
  EXPECT_EQ(hello.hello().credit(), 2U);
  EXPECT_EQ(hello.hello().host(), "node-7");
  EXPECT_EQ(hello.hello().pid(), 42U);
  EXPECT_EQ(hello.protocol_version(), kProtocolVersion);
  EXPECT_FALSE(session_.welcomed());
}

TEST_F(Session, JobsAndResultsOnlyAfterTheWelcome) {
  (void)session_.Connect(At(0));
  EXPECT_THAT(session_.Receive(Job(1), At(5)).evaluate, IsEmpty());
  EXPECT_THAT(session_.Forward("result", At(6)).send, IsEmpty());
  const SessionActions welcomed = session_.Receive(Welcome(0.5), At(10));
  EXPECT_TRUE(session_.welcomed());
  EXPECT_EQ(session_.heartbeat_s(), 0.5);
  ASSERT_THAT(welcomed.log, SizeIs(1));
  EXPECT_EQ(welcomed.log[0].text, "serving sweep sweep-1 (master epoch 3)");
  const SessionActions job = session_.Receive(Job(7), At(20));
  ASSERT_THAT(job.evaluate, SizeIs(1));
  EXPECT_EQ(job.evaluate[0].key().individual(), 7U);
  EXPECT_THAT(session_.Forward("result", At(30)).send, ::testing::ElementsAre("result"));
}

TEST_F(Session, HeartbeatsWhenQuietForOneInterval) {
  Join();  // Heartbeat 0.5 s from the Welcome; Hello sent at 0.
  EXPECT_THAT(session_.Tick(At(400)).send, IsEmpty());
  const SessionActions beat = session_.Tick(At(500));
  ASSERT_THAT(beat.send, SizeIs(1));
  EXPECT_TRUE(Decode(beat.send[0]).has_heartbeat());
  EXPECT_THAT(session_.Tick(At(900)).send, IsEmpty());  // 0.4 s after the beat.
  (void)session_.Forward("result", At(1000));           // Anything sent counts.
  EXPECT_THAT(session_.Tick(At(1400)).send, IsEmpty());
  EXPECT_THAT(session_.Tick(At(1500)).send, SizeIs(1));
}

TEST_F(Session, NoHeartbeatBeforeTheWelcome) {
  (void)session_.Connect(At(0));
  const SessionActions waiting = session_.Tick(At(2000));
  EXPECT_THAT(waiting.send, IsEmpty());
  EXPECT_FALSE(waiting.reconnect);  // Silence, not a new connection, while it waits.
}

TEST_F(Session, TheMasterIsLostAfterItsMissedBeats) {
  Join();  // Heard at 10 ms; grace 3 x 0.5 s.
  (void)session_.Receive(Message([](pb::Envelope& e) { e.mutable_heartbeat(); }), At(1000));
  EXPECT_FALSE(session_.Tick(At(2500)).reconnect);
  const SessionActions lost = session_.Tick(At(2501));
  EXPECT_TRUE(lost.reconnect);
  EXPECT_TRUE(lost.clear_queue);
  ASSERT_THAT(lost.log, SizeIs(1));
  EXPECT_EQ(lost.log[0].text, "no word from the master for 1.5 s; reconnecting");
}

TEST_F(Session, AMasterThatNeverWelcomesIsLostWithAHintAboutKeys) {
  (void)session_.Connect(At(0));  // Grace 3 x 1 s until a Welcome.
  EXPECT_FALSE(session_.Tick(At(3000)).reconnect);
  const SessionActions lost = session_.Tick(At(3001));
  EXPECT_TRUE(lost.reconnect);
  ASSERT_THAT(lost.log, SizeIs(1));
  EXPECT_THAT(lost.log[0].text, HasSubstr("a master with keys needs --curve-secret"));
}

TEST_F(Session, ANewConnectionForgetsTheWelcome) {
  Join();
  (void)session_.Connect(At(100));
  EXPECT_FALSE(session_.welcomed());
  EXPECT_EQ(session_.heartbeat_s(), 1.0);
  EXPECT_THAT(session_.Receive(Job(1), At(110)).evaluate, IsEmpty());
}

TEST_F(Session, BackoffDoublesToTheMaximumAndAWelcomeResetsIt) {
  EXPECT_EQ(session_.NextBackoff(), 0.1);
  EXPECT_EQ(session_.NextBackoff(), 0.2);
  EXPECT_EQ(session_.NextBackoff(), 0.4);
  EXPECT_EQ(session_.NextBackoff(), 0.5);
  EXPECT_EQ(session_.NextBackoff(), 0.5);
  Join();
  EXPECT_EQ(session_.NextBackoff(), 0.1);
}

TEST_F(Session, AResetSaysHelloAgainAtOnce) {
  Join();
  const SessionActions reset =
      session_.Receive(Message([](pb::Envelope& e) { e.mutable_reset(); }), At(50));
  EXPECT_TRUE(reset.reconnect);
  EXPECT_TRUE(reset.clear_queue);
  EXPECT_FALSE(reset.exit.has_value());
  EXPECT_EQ(session_.NextBackoff(), 0.0);
  EXPECT_EQ(session_.NextBackoff(), 0.1);
}

TEST_F(Session, GoodbyeExitsOrWaitsQuietlyForTheNextMaster) {
  SessionConfig config = Config();
  config.exit_on_goodbye = true;  // The default.
  WorkerSession ends(config);
  (void)ends.Connect(At(0));
  const SessionActions done =
      ends.Receive(Message([](pb::Envelope& e) { e.mutable_goodbye(); }), At(50));
  EXPECT_EQ(done.exit, kExitDone);
  EXPECT_TRUE(done.clear_queue);
  ASSERT_THAT(done.log, SizeIs(1));
  EXPECT_EQ(done.log[0].text, "the master ended its sweep; exiting");

  config.exit_on_goodbye = false;  // --wait-for-next-sweep.
  WorkerSession pool(config);
  (void)pool.Connect(At(0));
  (void)pool.Receive(Message([](pb::Envelope& e) { e.mutable_welcome(); }), At(1));
  const SessionActions wait =
      pool.Receive(Message([](pb::Envelope& e) { e.mutable_goodbye(); }), At(50));
  EXPECT_TRUE(wait.reconnect);
  EXPECT_TRUE(wait.clear_queue);
  EXPECT_FALSE(wait.exit.has_value());
  ASSERT_THAT(wait.log, SizeIs(1));
  EXPECT_THAT(wait.log[0].text, HasSubstr("waiting for the next master"));
  // The master is gone, as it said: no warning of keys or silence while waiting, only retries.
  (void)pool.Connect(At(51));
  for (int s = 60; s < 120; s += 5) {
    const SessionActions tick = pool.Tick(At(s * 1000));
    EXPECT_THAT(tick.log, IsEmpty()) << "at " << s << " s";
    if (tick.reconnect) (void)pool.Connect(At(s * 1000));
  }
  // A new master's welcome ends the wait: its silence is a fault again.
  (void)pool.Receive(Message([](pb::Envelope& e) { e.mutable_welcome(); }), At(121000));
  const SessionActions lost = pool.Tick(At(200000));
  ASSERT_THAT(lost.log, SizeIs(1));
  EXPECT_THAT(lost.log[0].text, HasSubstr("no word from the master"));
}

TEST_F(Session, ARefusalOrAnotherProtocolVersionEndsTheWorker) {
  (void)session_.Connect(At(0));
  const SessionActions refused = session_.Receive(
      Message([](pb::Envelope& e) { e.mutable_refusal()->set_reason("not on the list"); }), At(5));
  EXPECT_EQ(refused.exit, kExitRefused);
  ASSERT_THAT(refused.log, SizeIs(1));
  EXPECT_EQ(refused.log[0].text, "refused by the master: not on the list");

  pb::Envelope future;
  future.mutable_heartbeat();
  future.set_protocol_version(kProtocolVersion + 1);
  const SessionActions other = session_.Receive(future.SerializeAsString(), At(6));
  EXPECT_EQ(other.exit, kExitRefused);
  ASSERT_THAT(other.log, SizeIs(1));
  EXPECT_THAT(other.log[0].text, HasSubstr("speaks protocol version"));
}

TEST_F(Session, MalformedMessagesAreCountedAndTheirLinesRateLimited) {
  Join();
  std::size_t lines = 0;
  for (int i = 0; i < 50; ++i) lines += session_.Receive("\xff\xff garbage", At(20 + i)).log.size();
  EXPECT_EQ(lines, 10U);  // 10 per peer per minute.
  const SessionActions later = session_.Receive("\xff", At(20 + 61000));
  ASSERT_THAT(later.log, SizeIs(1));
  EXPECT_THAT(later.log[0].text, HasSubstr("(51 so far) (40 lines like it left out)"));
  // A message, even a malformed one, proves the master alive.
  EXPECT_FALSE(session_.Tick(At(20 + 61000 + 1400)).reconnect);
}

TEST_F(Session, AFailedHandshakeIsSaidOnce) {
  const SessionActions first = session_.HandshakeFailed(/*auth=*/true, 400);
  ASSERT_THAT(first.log, SizeIs(1));
  EXPECT_THAT(first.log[0].text, HasSubstr("ZAP status 400"));
  EXPECT_EQ(first.exit, kExitRefused);  // Retrying cannot change a refused key.
  EXPECT_THAT(session_.HandshakeFailed(true, 400).log, IsEmpty());
}

TEST_F(Session, AJobBeyondTheCreditIsSaidRateLimited) {
  std::size_t lines = 0;
  for (int i = 0; i < 20; ++i) lines += session_.JobDropped(At(i)).log.size();
  EXPECT_EQ(lines, 10U);
}

}  // namespace
}  // namespace ribo
