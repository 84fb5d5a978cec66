// The progress display's text and its estimate of the time left.
#include "master/sweep/progress_line.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::ElementsAre;

TEST(ProgressLine, TheTimeLeftWaitsForAGenerationOfEveryRunInProgress) {
  EXPECT_EQ(ProgressLine::SecondsLeft(60.0, 0, 4, 100), std::nullopt);
  EXPECT_EQ(ProgressLine::SecondsLeft(60.0, 3, 4, 100), std::nullopt) << "a wave not yet done";
  EXPECT_EQ(ProgressLine::SecondsLeft(9.0, 8, 4, 100), std::nullopt) << "under 10 s";
  EXPECT_EQ(ProgressLine::SecondsLeft(60.0, 4, 4, 100), 60.0 / 4 * 100);
  EXPECT_EQ(ProgressLine::SecondsLeft(20.0, 10, 0, 5), 10.0);  // No run in progress.
}

TEST(ProgressLine, TheLineSaysEstimatingUntilItCan) {
  SweepProgress progress;
  progress.runs_done = 1;
  progress.runs_total = 4;
  progress.active = {{1, 3}, {2, 0}};
  progress.best_fitness = 12.5;
  EXPECT_EQ(ProgressLine::Format(progress, 2, 10.0, std::nullopt),
            "runs 1/4 [r1:g3 r2:g0] | 10.0 eval/s | 2 workers | best 12.500 | left estimating");
  EXPECT_EQ(ProgressLine::Format(progress, 2, 10.0, 3725.0),
            "runs 1/4 [r1:g3 r2:g0] | 10.0 eval/s | 2 workers | best 12.500 | left 1:02:05");
}

pb::LiveView View() {
  pb::LiveView view;
  view.set_runs(8);
  view.set_runs_done(2);
  view.set_run_generations(120);
  view.set_run_generations_done(45);
  pb::LiveTreatment* a = view.add_treatments();
  a->set_name("60x10");
  a->set_runs(4);
  a->set_runs_started(4);
  a->set_runs_done(2);
  a->set_best_fitness(11.6792);
  pb::LiveTreatment* b = view.add_treatments();
  b->set_name("150x10-off");
  b->set_runs(4);
  return view;
}

TEST(ProgressLine, TheBlockHasALineATreatmentAndOneForTheSweep) {
  EXPECT_THAT(
      ProgressLine::FormatBlock(View(), 2, 70.1, 101.0, "", 200, 24),
      ElementsAre("60x10       2/4 runs done, 2 running      best 11.679",
                  "150x10-off  0/4 runs done                 best -",
                  "all         2/8 runs, 45/120 run-generations | 70.1 eval/s | 2 workers | left "
                  "0:01:41"));
  const std::vector<std::string> narrow =
      ProgressLine::FormatBlock(View(), 1, 0.0, std::nullopt, "3 jobs to verify wait", 30, 24);
  ASSERT_EQ(narrow.size(), 3u);
  for (const std::string& line : narrow) EXPECT_LE(line.size(), 29u) << "one row each: " << line;
  EXPECT_EQ(narrow[2], "all         2/8 runs, 45/120 ");
  EXPECT_THAT(ProgressLine::FormatBlock(View(), 1, 0.0, std::nullopt, "3 jobs wait", 200, 24)[2],
              ::testing::EndsWith("1 worker | left estimating | 3 jobs wait"));
}

TEST(ProgressLine, ABlockTallerThanTheTerminalCountsTheRestAndShowsWhatRunsFirst) {
  pb::LiveView view = View();  // 60x10 running, 150x10-off not begun.
  for (int i = 0; i < 6; ++i) {
    pb::LiveTreatment* done = view.add_treatments();
    done->set_name("done" + std::to_string(i));
    done->set_runs(1);
    done->set_runs_done(1);
  }
  pb::LiveTreatment* late = view.add_treatments();
  late->set_name("late");
  late->set_runs(2);
  late->set_runs_started(1);
  const std::vector<std::string> block = ProgressLine::FormatBlock(view, 1, 0.0, 5.0, "", 200, 7);
  ASSERT_EQ(block.size(), 6u) << "at most height - 1 lines";
  EXPECT_THAT(block[0], ::testing::StartsWith("60x10 "));
  EXPECT_THAT(block[1], ::testing::StartsWith("150x10-off "));
  EXPECT_THAT(block[2], ::testing::StartsWith("late "));
  EXPECT_THAT(block[3], ::testing::StartsWith("done0 "));
  EXPECT_EQ(block[4], "+5 more treatments: ribo-master status DIR");
  EXPECT_THAT(block[5], ::testing::StartsWith("all "));
  // Room for all: the sweep file's order.
  EXPECT_THAT(ProgressLine::FormatBlock(view, 1, 0.0, 5.0, "", 200, 24)[2],
              ::testing::StartsWith("done0 "));
}

}  // namespace
}  // namespace ribo
