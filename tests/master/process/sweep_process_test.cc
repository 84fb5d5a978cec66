// Sweeps with the real binaries on loopback: the same files whatever the number of workers,
// whichever worker or master is killed on the way; one master per directory; protocol
// refusals and garbage on the sockets.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <memory>
#include <zmq.hpp>

#include "common/net/envelope.h"
#include "tests/master/process/reference_sweep.h"
#include "tests/support/subprocess.h"

namespace ribo {
namespace {

namespace fs = std::filesystem;
namespace pb = ::ribo::v1;
using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::Checkpoints;
using testing::ChildProcess;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::ReadWholeFile;
using testing::ReferenceFiles;
using testing::ResultFiles;
using testing::RunProcess;
using testing::TempDir;
using testing::WaitFor;

const std::string kMaster = testing::BinaryPath("master/ribo-master");
const std::string kWorker = testing::BinaryPath("worker/ribo-worker");

constexpr const char* kSweep = testing::kSmallSweep;

class SweepProcessTest : public ::testing::Test {
 protected:
  void SetUp() override { sweep_file_ = dir_.Write("sweep.txtpb", kSweep); }
  std::string Out(const std::string& name) const { return dir_.path() + "/" + name; }
  std::string Log(const std::string& name) const { return dir_.path() + "/" + name + ".log"; }

  TempDir dir_;
  std::string sweep_file_;
  std::vector<std::unique_ptr<ChildProcess>> workers_;
};

TEST_F(SweepProcessTest, OneTwoAndFourLocalWorkersWriteTheSameFilesAsTheReference) {
  const auto& reference = ReferenceFiles();
  ASSERT_EQ(reference.count("summary.csv"), 1u);
  ASSERT_EQ(reference.count("runs/a/run-01.csv"), 1u);
  EXPECT_EQ(std::count(reference.at("runs/a/run-01.csv").begin(),
                       reference.at("runs/a/run-01.csv").end(), '\n'),
            7);  // Header and six generations.
  for (const char* workers : {"1", "2", "4"}) {
    const std::string out = Out(std::string("w") + workers);
    const auto run = RunProcess(
        {kMaster, "run", sweep_file_, "--out", out, "--quiet", "--local-workers", workers},
        seconds(240));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(ResultFiles(out), reference) << workers << " workers";
  }
}

TEST_F(SweepProcessTest, AWorkerKilledMidGenerationChangesNothing) {
  const std::string out = Out("killed-worker");
  ChildProcess master({kMaster, "run", sweep_file_, "--out", out, "--quiet", "--bind",
                       "tcp://127.0.0.1:*", "--heartbeat-s", "0.2"},
                      Log("master"));
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out + "/endpoint"); }, seconds(20)));
  std::string endpoint = ReadWholeFile(out + "/endpoint");
  endpoint.pop_back();
  ChildProcess victim({kWorker, "--connect", endpoint, "--exit-with-master"}, Log("victim"));
  ChildProcess survivor({kWorker, "--connect", endpoint, "--exit-with-master"}, Log("survivor"));
  ASSERT_TRUE(WaitFor([&] { return Checkpoints(out) >= 1; }, seconds(60)));
  ASSERT_FALSE(fs::exists(out + "/summary.csv")) << "the sweep ended before the kill";
  victim.Kill(SIGKILL);
  EXPECT_EQ(master.Wait(seconds(240)), 0) << ReadWholeFile(Log("master"));
  // The master notices either way: the heartbeat stops, or a send to the closed peer fails.
  const std::string victim_lost =
      ":" + std::to_string(victim.pid()) + " (fell silent|cannot be reached)";
  EXPECT_THAT(ReadWholeFile(Log("master")), ContainsRegex(victim_lost));
  EXPECT_EQ(ResultFiles(out), ReferenceFiles());
}

TEST_F(SweepProcessTest, AMasterKilledMidSweepResumesToTheSameFiles) {
  const std::string out = Out("killed-master");
  {
    ChildProcess master(
        {kMaster, "run", sweep_file_, "--out", out, "--quiet", "--local-workers", "2"},
        Log("first"));
    ASSERT_TRUE(WaitFor([&] { return Checkpoints(out) >= 2; }, seconds(60)));
    master.Kill(SIGKILL);
    master.Wait(seconds(10));
  }
  ASSERT_FALSE(fs::exists(out + "/summary.csv")) << "the sweep ended before the kill";
  // `status` reads how far it came: some run-generations, not all.
  const auto stopped = RunProcess({kMaster, "status", out}, seconds(30));
  ASSERT_EQ(stopped.exit_code, 4) << stopped.err;  // Not done.
  EXPECT_THAT(stopped.out, HasSubstr("sweep not done"));
  EXPECT_THAT(stopped.out, ContainsRegex("\nall +[0-9]+ +[1-9][0-9]* +[0-9]+ +[1-9][0-9]* / "));
  EXPECT_THAT(stopped.out, Not(HasSubstr("100.0%")));
  const auto resumed =
      RunProcess({kMaster, "resume", out, "--quiet", "--local-workers", "2"}, seconds(240));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("resuming"));
  EXPECT_EQ(ResultFiles(out), ReferenceFiles());
  const auto done = RunProcess({kMaster, "status", out}, seconds(30));
  ASSERT_EQ(done.exit_code, 0) << done.err;
  EXPECT_THAT(done.out, HasSubstr("sweep done"));
  EXPECT_THAT(done.out, ContainsRegex("\nall .* 100.0%"));
  // The machine form: the sweep's provenance (two masters: the killed one and the resumed),
  // each treatment's progress, and whether it is done.
  const auto json = RunProcess({kMaster, "status", out, "--json"}, seconds(30));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_THAT(json.out, HasSubstr("\"done\":true"));
  EXPECT_THAT(json.out, ContainsRegex("\"masters\":\\[\"1 ribo-master [^\"]*\",\"2 ribo-master "));
  EXPECT_THAT(json.out, HasSubstr("{\"name\":\"all\""));
  EXPECT_THAT(json.out, HasSubstr("\"base_seed\":\""));
  EXPECT_EQ(RunProcess({kMaster, "status", Out("no-such-sweep")}, seconds(30)).exit_code, 2);
}

TEST_F(SweepProcessTest, ASweepExtendedToMoreGenerationsIsTheLongerSweep) {
  // The sweep at half its generations, run to the end, then extended: the files of the sweep
  // that asked for all of them from the start (its sweep.txtpb included, byte for byte).
  std::string shorter = kSweep;
  const std::size_t at = shorter.find("generations: 6");
  ASSERT_NE(at, std::string::npos);
  shorter.replace(at, std::string("generations: 6").size(), "generations: 3");
  const std::string out = Out("extended");
  const auto first = RunProcess({kMaster, "run", dir_.Write("shorter.txtpb", shorter), "--out", out,
                                 "--quiet", "--local-workers", "2"},
                                seconds(240));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_TRUE(fs::exists(out + "/summary.csv"));
  const auto cut = RunProcess({kMaster, "resume", out, "--generations", "2"}, seconds(30));
  EXPECT_EQ(cut.exit_code, 2);
  EXPECT_THAT(cut.err, HasSubstr("extended, not cut"));
  const auto extended =
      RunProcess({kMaster, "resume", out, "--generations", "6", "--quiet", "--local-workers", "2"},
                 seconds(240));
  ASSERT_EQ(extended.exit_code, 0) << extended.err;
  EXPECT_THAT(extended.err, HasSubstr("from 3 to 6 generations"));
  EXPECT_EQ(ResultFiles(out), ReferenceFiles());
}

TEST_F(SweepProcessTest, ASweepBegunUnderModel2ResumesUnderItsReading) {
  // A ribbon whose parts start inside each other, so the contact reading shows. The same sweep
  // stating ALL_PARTS, model 2's default, is the reference; a directory without DIR/state/model
  // (as model 2 left them) resumes under ALL_PARTS too, and one of this model does not.
  const std::string sweep = R"(name: "model-record"
base_seed: 5
generations: 3
runs_per_treatment: 2
defaults { simulation { steps: 600 } neat { population_size: 16 } }
treatment { name: "b" ribbon { segments: 60 motor_spacing: 30 } }
)";
  std::string stated = sweep;
  stated.replace(stated.find("steps: 600"), 10, "steps: 600 part_contacts: ALL_PARTS");
  const auto run = [&](const std::string& file, const std::string& out) {
    return RunProcess({kMaster, "run", file, "--out", out, "--quiet", "--local-workers", "2"},
                      seconds(240));
  };
  const auto runs = [](const std::string& out) {
    std::map<std::string, std::string> csvs = ResultFiles(out);
    std::erase_if(csvs, [](const auto& file) { return !file.first.starts_with("runs/"); });
    return csvs;
  };
  ASSERT_EQ(run(dir_.Write("stated.txtpb", stated), Out("stated")).exit_code, 0);
  const std::string unset = dir_.Write("unset.txtpb", sweep);
  ASSERT_EQ(run(unset, Out("now")).exit_code, 0);
  EXPECT_EQ(ReadWholeFile(Out("now") + "/state/model"),
            std::to_string(pb::MODEL_VERSION_CURRENT) + "\n");
  ASSERT_NE(runs(Out("now")), runs(Out("stated")));  // The reading matters to this sweep.

  // Made as model 2 made it: the sweep file and a state/ with no record of the model.
  const std::string old = Out("model-2");
  fs::create_directories(old + "/state");
  fs::copy_file(unset, old + "/sweep.txtpb");
  const auto resumed =
      RunProcess({kMaster, "resume", old, "--quiet", "--local-workers", "2"}, seconds(240));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(runs(old), runs(Out("stated")));
  const auto status = RunProcess({kMaster, "status", old, "--json"}, seconds(30));
  EXPECT_THAT(status.out, HasSubstr("\"model_version\":2"));

  // A sweep of a model this build does not compute is refused, naming it.
  fs::create_directories(Out("newer") + "/state");
  fs::copy_file(unset, Out("newer") + "/sweep.txtpb");
  const std::string newer = std::to_string(pb::MODEL_VERSION_CURRENT + 1);
  dir_.Write("newer/state/model", newer + "\n");
  const auto refused = RunProcess({kMaster, "resume", Out("newer"), "--local-workers", "1"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("begun under model " + newer));
}

TEST_F(SweepProcessTest, WorkersStartedElsewhereServeTheResumedMaster) {
  const std::string out = Out("restarted");
  std::string endpoint;
  {
    ChildProcess master({kMaster, "run", sweep_file_, "--out", out, "--quiet", "--bind",
                         "tcp://127.0.0.1:*", "--heartbeat-s", "0.2"},
                        Log("first"));
    ASSERT_TRUE(WaitFor([&] { return fs::exists(out + "/endpoint"); }, seconds(20)));
    endpoint = ReadWholeFile(out + "/endpoint");
    endpoint.pop_back();
    workers_.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{kWorker, "--connect", endpoint, "--exit-with-master"},
        Log("worker")));
    ASSERT_TRUE(WaitFor([&] { return Checkpoints(out) >= 1; }, seconds(60)));
    master.Kill(SIGKILL);
    master.Wait(seconds(10));
  }
  ASSERT_FALSE(fs::exists(out + "/summary.csv")) << "the sweep ended before the kill";
  // The same worker process, still running, finds the new master on the same endpoint.
  const auto resumed =
      RunProcess({kMaster, "resume", out, "--quiet", "--heartbeat-s", "0.2"}, seconds(240));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("listening on " + endpoint));
  EXPECT_EQ(ResultFiles(out), ReferenceFiles());
  const std::string worker_log = ReadWholeFile(Log("worker"));
  // One worker process served both masters (it rejoined on a Reset or after the silence).
  EXPECT_THAT(worker_log, HasSubstr("master epoch 1"));
  EXPECT_THAT(worker_log, HasSubstr("master epoch 2"));
  EXPECT_EQ(workers_[0]->Wait(seconds(10)), 0);  // It ended with the sweep.
}

TEST_F(SweepProcessTest, ASecondMasterOnTheSameDirectoryIsRefused) {
  const std::string out = Out("busy");
  ChildProcess master(
      {kMaster, "run", sweep_file_, "--out", out, "--quiet", "--bind", "tcp://127.0.0.1:*"},
      Log("master"));  // No workers: it waits.
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out + "/endpoint"); }, seconds(20)));
  const auto second = RunProcess({kMaster, "resume", out, "--quiet", "--local-workers", "0"});
  EXPECT_EQ(second.exit_code, 2);
  EXPECT_THAT(second.err, HasSubstr("another master is running this sweep"));
  const auto again = RunProcess({kMaster, "run", sweep_file_, "--out", out, "--quiet"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("already holds a sweep"));
  master.Kill(SIGTERM);
  EXPECT_EQ(master.Wait(seconds(10)), 143);  // Stopped, resumable.
}

// Kubernetes and Slurm read 128 + the signal's number; one command serves the first start and
// every restart.
TEST_F(SweepProcessTest, TheExitStatusNamesTheStopSignalAndRunResumesWhatItFinds) {
  const std::string out = Out("restarted");
  const std::vector<std::string> run = {kMaster,
                                        "run",
                                        sweep_file_,
                                        "--out",
                                        out,
                                        "--quiet",
                                        "--resume-if-exists",
                                        "--bind",
                                        "tcp://127.0.0.1:*"};
  ChildProcess interrupted(run, Log("interrupted"));  // No workers: it waits.
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out + "/endpoint"); }, seconds(20)));
  interrupted.Kill(SIGINT);
  EXPECT_EQ(interrupted.Wait(seconds(10)), 130);

  ChildProcess worker({kWorker, "--connect", "tcp://127.0.0.1:1"}, Log("lonely-worker"));
  ASSERT_TRUE(WaitFor([&] { return !ReadWholeFile(Log("lonely-worker")).empty(); }, seconds(10)));
  worker.Kill(SIGTERM);
  EXPECT_EQ(worker.Wait(seconds(10)), 143);

  // The same sweep again, comments and layout aside: resumed to the reference's files.
  const std::string reformatted =
      dir_.Write("reformatted.txtpb", std::string("# again\n") + kSweep);
  const auto resumed = RunProcess({kMaster, "run", reformatted, "--out", out, "--quiet",
                                   "--resume-if-exists", "--local-workers", "2"},
                                  seconds(240));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ResultFiles(out), ReferenceFiles());
  EXPECT_EQ(ReadWholeFile(out + "/sweep.txtpb"), kSweep);  // The directory's own text is kept.

  // Another sweep in the directory is refused, naming what differs.
  std::string other_text = kSweep;
  other_text.replace(other_text.find("base_seed: 3"), 12, "base_seed: 4");
  const std::string other = dir_.Write("other.txtpb", other_text);
  const auto refused =
      RunProcess({kMaster, "run", other, "--out", out, "--quiet", "--resume-if-exists"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("is another sweep than " + other));
  EXPECT_THAT(refused.err, HasSubstr("base_seed"));
}

// Bad input of any kind exits 2 with one line saying what and where, whoever parses it.
TEST_F(SweepProcessTest, BadInputExitsTwoWithOneLine) {
  const std::string bad_sweep = dir_.Write("bad.txtpb", "generations: 3\nrunz: 1\n");
  const std::vector<std::vector<std::string>> commands = {
      {kMaster, "run", dir_.path() + "/missing.txtpb", "--out", Out("missing")},  // CLI11's.
      {kMaster, "run", bad_sweep, "--out", Out("bad")},                           // The parser's.
      {kMaster, "resume", Out("never-made")},                                     // The directory.
      {kMaster, "resume", fs::path(sweep_file_).parent_path().string()},  // A sweep file alone.
      {kMaster, "run", sweep_file_, "--out", Out("flag"), "--max-active-runs", "0"},
      {kMaster, "report", Out("never-made")},
      {kMaster, "xor", "--population-size", "0"},
      // Verification with one local worker and no --bind: no marked job could ever count.
      {kMaster, "run", sweep_file_, "--out", Out("alone"), "--local-workers", "1", "--verify-share",
       "0.1"},
      // Metrics off loopback without keys, from either program.
      {kMaster, "run", sweep_file_, "--out", Out("metrics"), "--metrics-bind", "0.0.0.0:0"},
      {kWorker, "--connect", "tcp://127.0.0.1:1", "--metrics-bind", "0.0.0.0:0"},
      {kMaster, "run", sweep_file_, "--out", Out("portless"), "--metrics-bind", "127.0.0.1"},
  };
  for (const auto& command : commands) {
    const auto run = RunProcess(command);
    EXPECT_EQ(run.exit_code, 2) << command[1] << " " << command[2] << ": " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
  EXPECT_FALSE(fs::exists(Out("bad")));  // A bad sweep file leaves nothing behind.
  EXPECT_FALSE(fs::exists(Out("alone")));
  EXPECT_FALSE(fs::exists(Out("metrics")));
  EXPECT_FALSE(fs::exists(Out("portless")));
}

TEST_F(SweepProcessTest, GarbageOnTheMastersSocketCrashesNothing) {
  const std::string out = Out("garbage");
  ChildProcess master(
      {kMaster, "run", sweep_file_, "--out", out, "--quiet", "--bind", "tcp://127.0.0.1:*"},
      Log("master"));
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out + "/endpoint"); }, seconds(20)));
  std::string endpoint = ReadWholeFile(out + "/endpoint");
  endpoint.pop_back();
  {
    zmq::context_t context(1);
    zmq::socket_t noise(context, zmq::socket_type::dealer);
    noise.set(zmq::sockopt::linger, 500);
    noise.connect(endpoint);
    for (int i = 0; i < 50; ++i) {
      std::string bytes(static_cast<std::size_t>(1 + i * 7), static_cast<char>(0xA5 ^ i));
      noise.send(zmq::buffer(bytes), i % 5 == 0 ? zmq::send_flags::sndmore : zmq::send_flags::none);
    }
    noise.send(zmq::buffer(std::string("end")), zmq::send_flags::none);
  }
  ChildProcess worker({kWorker, "--connect", endpoint, "--exit-with-master"}, Log("worker"));
  EXPECT_EQ(master.Wait(seconds(240)), 0) << ReadWholeFile(Log("master"));
  EXPECT_THAT(ReadWholeFile(Log("master")), HasSubstr("dropped a message"));
  EXPECT_EQ(ResultFiles(out), ReferenceFiles());
}

// A master played by the test: a ROUTER on loopback that the real worker connects to.
class ScriptedMaster {
 public:
  ScriptedMaster() : socket_(context_, zmq::socket_type::router) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.bind("tcp://127.0.0.1:*");
    endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
  }
  const std::string& endpoint() const { return endpoint_; }
  // The next message and its sender, waiting up to `timeout`.
  std::optional<std::pair<std::string, pb::Envelope>> Receive(
      milliseconds timeout = milliseconds(10000)) {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      zmq::poll(&item, 1, milliseconds(50));
      if (!(item.revents & ZMQ_POLLIN)) continue;
      zmq::message_t peer;
      zmq::message_t body;
      (void)socket_.recv(peer);
      (void)socket_.recv(body);
      Result<pb::Envelope> envelope = DecodeEnvelope(body.to_string_view());
      if (envelope && !envelope->has_heartbeat())
        return std::make_pair(peer.to_string(), *envelope);
    }
    return std::nullopt;
  }
  void SendRaw(const std::string& peer, const std::string& bytes) {
    socket_.send(zmq::buffer(peer), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(bytes), zmq::send_flags::none);
  }
  void Send(const std::string& peer, pb::Envelope envelope) {
    SendRaw(peer, EncodeEnvelope(std::move(envelope)));
  }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
  std::string endpoint_;
};

TEST_F(SweepProcessTest, AWorkerLeavesAMasterOfAnotherProtocolVersion) {
  ScriptedMaster fake;
  ChildProcess worker({kWorker, "--connect", fake.endpoint()}, Log("worker"));
  auto hello = fake.Receive();
  ASSERT_TRUE(hello && hello->second.has_hello());
  EXPECT_EQ(hello->second.protocol_version(), kProtocolVersion);
  pb::Envelope welcome;
  welcome.set_protocol_version(kProtocolVersion + 1);
  welcome.mutable_welcome()->set_epoch(1);
  fake.SendRaw(hello->first, welcome.SerializeAsString());
  EXPECT_EQ(worker.Wait(seconds(10)), 3);
  EXPECT_THAT(ReadWholeFile(Log("worker")), HasSubstr("the master speaks protocol version 2"));
}

TEST_F(SweepProcessTest, ARefusedWorkerSaysWhyAndExits) {
  ScriptedMaster fake;
  ChildProcess worker({kWorker, "--connect", fake.endpoint()}, Log("worker"));
  auto hello = fake.Receive();
  ASSERT_TRUE(hello);
  pb::Envelope refusal;
  refusal.mutable_refusal()->set_reason("protocol version 1 is not this master's 2");
  fake.Send(hello->first, refusal);
  EXPECT_EQ(worker.Wait(seconds(10)), 3);
  EXPECT_THAT(ReadWholeFile(Log("worker")), HasSubstr("refused by the master: protocol version 1"));
}

TEST_F(SweepProcessTest, GarbageOnAWorkersSocketCrashesNothing) {
  ScriptedMaster fake;
  ChildProcess worker({kWorker, "--connect", fake.endpoint()}, Log("worker"));
  auto hello = fake.Receive();
  ASSERT_TRUE(hello);
  fake.SendRaw(hello->first, std::string("\x08\xff\xff\xff\xff\x0f garbage"));
  fake.SendRaw(hello->first, "");
  pb::Envelope welcome;
  welcome.mutable_welcome()->set_epoch(9);
  welcome.mutable_welcome()->set_heartbeat_interval_s(1);
  fake.Send(hello->first, welcome);
  pb::Envelope job;
  job.mutable_job()->set_epoch(9);
  job.mutable_job()->mutable_key()->set_individual(42);
  job.mutable_job()->set_fold_pattern(std::string(60, '.'));
  job.mutable_job()->mutable_simulation()->set_steps(30);
  fake.Send(hello->first, job);
  auto result = fake.Receive();
  ASSERT_TRUE(result && result->second.has_result()) << ReadWholeFile(Log("worker"));
  EXPECT_EQ(result->second.result().key().individual(), 42u);
  EXPECT_EQ(result->second.result().status(), pb::OK);
  EXPECT_EQ(result->second.result().steps_simulated(), 30u);
  EXPECT_TRUE(worker.running());
  EXPECT_THAT(ReadWholeFile(Log("worker")), HasSubstr("dropped a message from the master"));
}

}  // namespace
}  // namespace ribo
