// `ribo-master rescore` with the real binaries: every run's best robot re-evaluated through
// workers, local or started elsewhere, the same rows either way; as evolved it scores what the
// sweep recorded; other settings go to their own file, and change nothing where they should not.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>

#include "tests/master/process/reference_sweep.h"
#include "tests/support/subprocess.h"

namespace ribo {
namespace {

namespace fs = std::filesystem;
using std::chrono::seconds;
using testing::ChildProcess;
using ::testing::HasSubstr;
using testing::ReadWholeFile;
using testing::RunProcess;
using testing::TempDir;
using testing::WaitFor;

const std::string kMaster = testing::BinaryPath("master/ribo-master");
const std::string kWorker = testing::BinaryPath("worker/ribo-worker");

using Row = std::map<std::string, std::string>;

std::vector<Row> ReadCsv(const std::string& path) {
  std::istringstream in(ReadWholeFile(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream fields(line);
  for (std::string field; std::getline(fields, field, ',');) header.push_back(field);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row row;
    std::stringstream values(line);
    std::size_t i = 0;
    for (std::string value; std::getline(values, value, ',') && i < header.size(); ++i) {
      row[header[i]] = value;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// The largest best_fitness of a run's CSV: the run's best robot.
double BestOfRun(const std::string& path) {
  double best = -1e300;
  for (const Row& row : ReadCsv(path)) best = std::max(best, std::stod(row.at("best_fitness")));
  return best;
}

class RescoreProcessTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const std::string sweep = dir_->Write("sweep.txtpb", testing::kSmallSweep);
    const auto run = RunProcess(
        {kMaster, "run", sweep, "--out", Sweep(), "--quiet", "--local-workers", "2"}, seconds(240));
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Sweep() { return dir_->path() + "/sweep"; }

  static TempDir* dir_;
};
TempDir* RescoreProcessTest::dir_ = nullptr;

TEST_F(RescoreProcessTest, EveryRunsBestIsCheckedAndAsEvolvedScoresWhatTheSweepRecorded) {
  const auto rescore =
      RunProcess({kMaster, "rescore", Sweep(), "--quiet", "--local-workers", "2", "--seeds", "2"},
                 seconds(120));
  ASSERT_EQ(rescore.exit_code, 0) << rescore.err;
  const std::vector<Row> rows = ReadCsv(Sweep() + "/rescore/model.csv");
  ASSERT_EQ(rows.size(), 11u * 4u);  // 11 runs x as evolved, motors held, 2 seeds.
  std::map<std::string, int> checks;
  for (const Row& row : rows) {
    ++checks[row.at("check")];
    EXPECT_EQ(row.at("finished"), "1");
    EXPECT_EQ(row.at("generations"), "6");
    if (row.at("check") != "as-evolved") continue;
    const std::string run_csv =
        Sweep() + "/runs/" + row.at("treatment") + "/run-0" + row.at("run") + ".csv";
    // The same job as in the sweep: the same number, to the last digit printed.
    EXPECT_DOUBLE_EQ(std::stod(row.at("fitness")), BestOfRun(run_csv)) << run_csv;
  }
  EXPECT_EQ(checks, (std::map<std::string, int>{
                        {"as-evolved", 11}, {"motors-held", 11}, {"seed-1", 11}, {"seed-2", 11}}));
  for (const Row& row : rows) {
    if (row.at("check") == "seed-2") {
      EXPECT_EQ(row.at("ode_seed"), "2");
    }
  }
}

TEST_F(RescoreProcessTest, WorkersStartedElsewhereGiveTheSameRows) {
  const auto local = RunProcess({kMaster, "rescore", Sweep(), "--quiet", "--local-workers", "1",
                                 "--seeds", "1", "--name", "local"},
                                seconds(120));
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const std::string master_log = dir_->path() + "/remote-master.log";
  ChildProcess master({kMaster, "rescore", Sweep(), "--quiet", "--bind", "tcp://127.0.0.1:*",
                       "--seeds", "1", "--name", "remote"},
                      master_log);
  // The port the master picked, from its log's "listening on ENDPOINT".
  std::string endpoint;
  ASSERT_TRUE(WaitFor(
      [&] {
        const std::string log = ReadWholeFile(master_log);
        const std::size_t at = log.find("listening on ");
        if (at == std::string::npos) return false;
        endpoint = log.substr(at + 13, log.find('\n', at) - at - 13);
        return true;
      },
      seconds(30)));
  ChildProcess worker({kWorker, "--connect", endpoint, "--exit-with-master"},
                      dir_->path() + "/remote-worker.log");
  ASSERT_TRUE(WaitFor([&] { return fs::exists(Sweep() + "/rescore/remote.csv"); }, seconds(120)))
      << ReadWholeFile(dir_->path() + "/remote-master.log");
  EXPECT_EQ(ReadWholeFile(Sweep() + "/rescore/remote.csv"),
            ReadWholeFile(Sweep() + "/rescore/local.csv"));
}

TEST_F(RescoreProcessTest, AnOverlapReadingChangesOnlyRobotsThatStartInsideThemselves) {
  // Most best robots start with parts inside each other, even after six generations. Under
  // model 2's reading, ALL_PARTS, those parts push each other apart, so with motors held the
  // robots travel further than under the model's (docs/model.md "Collisions").
  const auto model = RunProcess({kMaster, "rescore", Sweep(), "--quiet", "--local-workers", "2",
                                 "--seeds", "0", "--name", "as-run"},
                                seconds(120));
  ASSERT_EQ(model.exit_code, 0) << model.err;
  const auto pushed =
      RunProcess({kMaster, "rescore", Sweep(), "--quiet", "--local-workers", "2", "--seeds", "0",
                  "--part-contacts", "ALL_PARTS", "--name", "all-parts"},
                 seconds(120));
  ASSERT_EQ(pushed.exit_code, 0) << pushed.err;
  EXPECT_THAT(ReadWholeFile(Sweep() + "/rescore/all-parts.txtpb"),
              HasSubstr("part_contacts: ALL_PARTS"));
  const std::vector<Row> before = ReadCsv(Sweep() + "/rescore/as-run.csv");
  const std::vector<Row> after = ReadCsv(Sweep() + "/rescore/all-parts.csv");
  ASSERT_EQ(before.size(), after.size());
  double held_before = 0.0;
  double held_after = 0.0;
  int changed = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    ASSERT_EQ(before[i].at("start_overlaps"), after[i].at("start_overlaps"));
    if (before[i].at("start_overlaps") == "0") {
      EXPECT_EQ(before[i].at("fitness"), after[i].at("fitness")) << i;
      continue;
    }
    changed += before[i].at("fitness") != after[i].at("fitness") ? 1 : 0;
    if (before[i].at("check") == "motors-held") {
      held_before += std::stod(before[i].at("travel_m"));
      held_after += std::stod(after[i].at("travel_m"));
    }
  }
  EXPECT_GT(changed, 0);
  EXPECT_GT(held_after, held_before);
}

TEST_F(RescoreProcessTest, BadInputIsOneLineAndExitTwo) {
  const std::string empty = dir_->path() + "/empty";
  fs::create_directories(empty);
  const auto not_a_sweep =
      RunProcess({kMaster, "rescore", empty, "--local-workers", "1"}, seconds(30));
  EXPECT_EQ(not_a_sweep.exit_code, 2);
  EXPECT_THAT(not_a_sweep.err, HasSubstr("not a sweep directory"));
  const auto unnamed = RunProcess(
      {kMaster, "rescore", Sweep(), "--local-workers", "1", "--amplitude-rad", "1"}, seconds(30));
  EXPECT_EQ(unnamed.exit_code, 2);
  EXPECT_THAT(unnamed.err, HasSubstr("--name"));
  const auto bad_setting = RunProcess(
      {kMaster, "rescore", Sweep(), "--local-workers", "1", "--erp", "7", "--name", "bad"},
      seconds(30));
  EXPECT_EQ(bad_setting.exit_code, 2);
  EXPECT_THAT(bad_setting.err, HasSubstr("erp"));
  EXPECT_FALSE(fs::exists(Sweep() + "/rescore/bad.csv"));
}

}  // namespace
}  // namespace ribo
