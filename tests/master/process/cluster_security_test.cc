// Only trusted workers: with CURVE keys the real master admits the workers whose public keys are
// listed and no others, local workers still serve it, and without keys it listens on loopback
// only unless told otherwise. Bad key files are one-line errors naming the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <csignal>
#include <filesystem>
#include <zmq.hpp>

#include "tests/master/process/reference_sweep.h"
#include "tests/support/subprocess.h"

namespace ribo {
namespace {

namespace fs = std::filesystem;
using std::chrono::seconds;
using testing::ChildProcess;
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

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

class ClusterSecurityTest : public ::testing::Test {
 protected:
  void SetUp() override { sweep_file_ = dir_.Write("sweep.txtpb", testing::kSmallSweep); }
  std::string Path(const std::string& name) const { return dir_.path() + "/" + name; }
  std::string Log(const std::string& name) const { return Path(name + ".log"); }
  // `ribo-master keygen --out DIR/NAME`; returns the public key.
  std::string Keygen(const std::string& name) const {
    const auto made = RunProcess({kMaster, "keygen", "--out", Path(name)});
    EXPECT_EQ(made.exit_code, 0) << made.err;
    return ReadWholeFile(Path(name + ".pub")).substr(0, 40);
  }
  std::string Endpoint(const std::string& out) const {
    EXPECT_TRUE(WaitFor([&] { return fs::exists(out + "/endpoint"); }, seconds(20)));
    std::string endpoint = ReadWholeFile(out + "/endpoint");
    if (!endpoint.empty()) endpoint.pop_back();
    return endpoint;
  }

  TempDir dir_;
  std::string sweep_file_;
};

TEST_F(ClusterSecurityTest, OnlyListedWorkersGetJobsAndTheSweepStillCompletes) {
  Keygen("master");
  Keygen("trusted");
  const std::string stranger_key = Keygen("stranger");
  Keygen("impostor");  // A master key that is not the master's.
  const std::string out = Path("out");
  // One local worker (keys made by the master) and one trusted worker started here.
  ChildProcess master(
      {kMaster, "run", sweep_file_, "--out", out, "--quiet", "--bind", "tcp://127.0.0.1:*",
       "--local-workers", "1", "--curve-secret", Path("master.key"), "--authorized-keys",
       Path("trusted.pub"), "--heartbeat-s", "0.3"},
      Log("master"));
  const std::string endpoint = Endpoint(out);
  ASSERT_FALSE(endpoint.empty()) << ReadWholeFile(Log("master"));
  ChildProcess stranger({kWorker, "--connect", endpoint, "--curve-secret", Path("stranger.key"),
                         "--master-key", Path("master.pub")},
                        Log("stranger"));
  ChildProcess misdirected({kWorker, "--connect", endpoint, "--curve-secret", Path("trusted.key"),
                            "--master-key", Path("impostor.pub")},
                           Log("misdirected"));
  ChildProcess plain({kWorker, "--connect", endpoint}, Log("plain"));
  ChildProcess trusted({kWorker, "--connect", endpoint, "--curve-secret", Path("trusted.key"),
                        "--master-key", Path("master.pub"), "--exit-with-master"},
                       Log("trusted"));
  EXPECT_EQ(master.Wait(seconds(240)), 0) << ReadWholeFile(Log("master"));
  EXPECT_EQ(trusted.Wait(seconds(10)), 0);
  EXPECT_EQ(ResultFiles(out), ReferenceFiles());

  const std::string master_log = ReadWholeFile(Log("master"));
  EXPECT_THAT(master_log, HasSubstr("CURVE on"));
  EXPECT_THAT(master_log, HasSubstr("key local workers)"));
  EXPECT_THAT(master_log, HasSubstr(":" + std::to_string(trusted.pid()) + " joined"));
  EXPECT_THAT(master_log, HasSubstr("key trusted)"));
  EXPECT_THAT(master_log, HasSubstr("refused a worker from 127.0.0.1: public key not authorized "
                                    "(key " +
                                    stranger_key + ")"));
  for (const ChildProcess* outsider : {&stranger, &misdirected, &plain}) {
    EXPECT_THAT(master_log, Not(HasSubstr(":" + std::to_string(outsider->pid()) + " joined")));
  }
  // The outsiders never got a job and said why. The stranger, whose key the master refused,
  // exited 3 (retrying cannot change that); the others still wait.
  EXPECT_EQ(stranger.Wait(std::chrono::seconds(10)), 3);
  EXPECT_TRUE(misdirected.running());
  EXPECT_TRUE(plain.running());
  const std::string stranger_log = ReadWholeFile(Log("stranger"));
  EXPECT_THAT(stranger_log, Not(HasSubstr("serving sweep")));
  EXPECT_THAT(stranger_log, HasSubstr("the master refused this worker's key (ZAP status 400)"));
  EXPECT_THAT(stranger_log, HasSubstr("--authorized-keys; exiting"));
  EXPECT_THAT(ReadWholeFile(Log("misdirected")), Not(HasSubstr("serving sweep")));
  EXPECT_THAT(ReadWholeFile(Log("misdirected")), HasSubstr("handshake with the master failed"));
  EXPECT_THAT(ReadWholeFile(Log("plain")), Not(HasSubstr("serving sweep")));
  // The local workers' secret key is the master's alone.
  struct stat info {};
  ASSERT_EQ(stat((out + "/state/local-worker.key").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
}

TEST_F(ClusterSecurityTest, LocalWorkersServeAMasterWithKeysAndResume) {
  Keygen("master");
  Keygen("nobody");
  const std::string out = Path("out");
  const std::vector<std::string> keys = {"--curve-secret", Path("master.key"), "--authorized-keys",
                                         Path("nobody.pub")};
  {
    std::vector<std::string> argv = {kMaster, "run",     sweep_file_,       "--out",
                                     out,     "--quiet", "--local-workers", "2"};
    argv.insert(argv.end(), keys.begin(), keys.end());
    ChildProcess master(argv, Log("first"));
    ASSERT_TRUE(WaitFor([&] { return testing::Checkpoints(out) >= 1; }, seconds(60)))
        << ReadWholeFile(Log("first"));
    master.Kill(SIGTERM);
    EXPECT_EQ(master.Wait(seconds(20)), 143) << ReadWholeFile(Log("first"));
  }
  std::vector<std::string> argv = {kMaster, "resume", out, "--quiet", "--local-workers", "2"};
  argv.insert(argv.end(), keys.begin(), keys.end());
  const auto resumed = RunProcess(argv, seconds(240));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("CURVE on"));
  EXPECT_EQ(ResultFiles(out), ReferenceFiles());
}

TEST_F(ClusterSecurityTest, WithoutKeysOnlyLoopbackUnlessInsecureBindIsGiven) {
  for (const char* endpoint : {"tcp://0.0.0.0:*", "tcp://*:*"}) {
    const auto refused =
        RunProcess({kMaster, "run", sweep_file_, "--out", Path("refused"), "--bind", endpoint});
    EXPECT_EQ(refused.exit_code, 2);
    EXPECT_THAT(refused.err,
                HasSubstr(std::string("refusing to listen on ") + endpoint + " without keys"));
    EXPECT_THAT(refused.err, HasSubstr("--insecure-bind"));
    EXPECT_FALSE(fs::exists(Path("refused"))) << "nothing is written when refused";
  }
  const std::string out = Path("insecure");
  ChildProcess master({kMaster, "run", sweep_file_, "--out", out, "--bind", "tcp://0.0.0.0:*",
                       "--insecure-bind", "--quiet"},
                      Log("insecure"));
  EXPECT_THAT(Endpoint(out), HasSubstr("tcp://0.0.0.0:"));
  EXPECT_THAT(ReadWholeFile(Log("insecure")), HasSubstr("without keys (--insecure-bind)"));
  master.Kill(SIGTERM);
  EXPECT_EQ(master.Wait(seconds(10)), 143);
  // A resume listens where the last master did, so the same rule applies to it.
  const auto resumed = RunProcess({kMaster, "resume", out, "--quiet", "--local-workers", "0"});
  EXPECT_EQ(resumed.exit_code, 2);
  EXPECT_THAT(resumed.err, HasSubstr("the endpoint of the previous master"));
}

TEST_F(ClusterSecurityTest, BindEndpointsAreResolvedAndTriedBeforeAnythingIsWritten) {
  // A name libzmq cannot bind, a name nobody resolves, a port already taken.
  zmq::context_t context(1);
  zmq::socket_t taken(context, zmq::socket_type::router);
  taken.bind("tcp://127.0.0.1:*");
  const std::string taken_endpoint = taken.get(zmq::sockopt::last_endpoint);
  for (const std::string& bind : {std::string("tcp://no-such-host.invalid:5555"), taken_endpoint}) {
    const std::string out = Path("never-" + std::to_string(bind.size()));
    const auto run = RunProcess({kMaster, "run", sweep_file_, "--out", out, "--bind", bind});
    EXPECT_EQ(run.exit_code, 2) << bind << ": " << run.err;
    EXPECT_THAT(run.err, HasSubstr("cannot listen on"));
    EXPECT_FALSE(fs::exists(out)) << bind;
  }
  // localhost is loopback, and is bound as 127.0.0.1.
  const std::string out = Path("localhost");
  ChildProcess master({kMaster, "run", sweep_file_, "--out", out, "--quiet", "--bind",
                       "tcp://localhost:*", "--local-workers", "1"},
                      Log("localhost"));
  EXPECT_EQ(master.Wait(std::chrono::seconds(120)), 0) << ReadWholeFile(Log("localhost"));
  EXPECT_THAT(ReadWholeFile(out + "/endpoint"), HasSubstr("tcp://127.0.0.1:"));
  EXPECT_EQ(ResultFiles(out), ReferenceFiles());
}

TEST_F(ClusterSecurityTest, BadKeyFilesAreOneLineErrorsNamingTheFile) {
  Keygen("master");
  const std::string garbage = dir_.Write("garbage.key", "this is not a key\n");
  const std::string missing = Path("missing.pub");
  struct Case {
    std::vector<std::string> argv;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{kMaster, "run", sweep_file_, "--out", Path("o1"), "--curve-secret", garbage,
        "--authorized-keys", Path("master.pub")},
       "--curve-secret " + garbage + ":1: not a CURVE key"},
      {{kMaster, "run", sweep_file_, "--out", Path("o2"), "--curve-secret", Path("master.key"),
        "--authorized-keys", missing},
       "--authorized-keys " + missing + ": cannot read"},
      {{kMaster, "run", sweep_file_, "--out", Path("o3"), "--curve-secret", Path("master.key")},
       "--curve-secret and --authorized-keys go together"},
      {{kWorker, "--connect", "tcp://127.0.0.1:1", "--curve-secret", garbage, "--master-key",
        Path("master.pub")},
       "--curve-secret " + garbage + ":1: not a CURVE key"},
      {{kWorker, "--connect", "tcp://127.0.0.1:1", "--curve-secret", Path("master.key"),
        "--master-key", missing},
       "--master-key " + missing + ": cannot read"},
      {{kWorker, "--connect", "tcp://127.0.0.1:1", "--master-key", Path("master.pub")},
       "--curve-secret and --master-key go together"},
      {{kMaster, "keygen", "--out", Path("master")}, "master.key: exists; give --force"},
  };
  for (const Case& c : cases) {
    const auto run = RunProcess(c.argv, seconds(20));
    EXPECT_EQ(run.exit_code, 2) << c.message << "\n" << run.err;
    EXPECT_THAT(run.err, HasSubstr(c.message));
    EXPECT_EQ(Lines(run.err), 1) << run.err;
  }
}

}  // namespace
}  // namespace ribo
