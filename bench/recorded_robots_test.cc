// The robots the repository ships for the evaluation benchmark stay readable and evaluable as
// the schema evolves: each file holds its ribbon's robots of one generation, every job converts.
#include "bench/recorded_robots.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "worker/job/evaluate_job.h"

namespace ribo {
namespace {

namespace fs = std::filesystem;

TEST(RecordedRobots, TheShippedFilesHoldTheirRibbonsRobotsOfOneGeneration) {
  const fs::path dir = fs::path(RIBO_SOURCE_DIR) / "bench/robots";
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::smatch name;
    const std::string file = entry.path().filename().string();
    if (entry.path().extension() != ".pb") continue;  // The README and the sweep file.
    ASSERT_TRUE(std::regex_match(file, name, std::regex(R"(([0-9]+x[0-9]+)-g([0-9]+)\.pb)")))
        << file;
    ::ribo::v1::RecordedRobots robots;
    const Status read = ReadRecordedRobots(entry.path().string(), &robots);
    ASSERT_TRUE(read.ok()) << read.error();
    EXPECT_EQ(robots.robots_size(), 100) << file;
    EXPECT_FALSE(robots.source().empty()) << file;
    for (const auto& robot : robots.robots()) {
      EXPECT_EQ(robot.treatment(), name[1].str()) << file;
      EXPECT_EQ(robot.generation(), std::stoul(name[2].str())) << file;
      const Result<EvaluationRequest> request = RequestFromJob(robot.job());
      ASSERT_TRUE(request.ok()) << file << ": " << request.error();
      EXPECT_EQ(std::to_string(request->layout.segments) + "x" +
                    std::to_string(request->layout.motor_spacing),
                name[1].str());
    }
    ++files;
  }
  EXPECT_EQ(files, 9u);
}

TEST(RecordedRobots, ASampleIsDrawnByTheSeedPerTreatmentAndKeepsTheOrder) {
  ::ribo::v1::RecordedRobots robots;
  const fs::path dir = fs::path(RIBO_SOURCE_DIR) / "bench/robots";
  for (const char* file : {"60x30-g50.pb", "60x10-g50.pb"}) {
    const Status read = ReadRecordedRobots((dir / file).string(), &robots);
    ASSERT_TRUE(read.ok()) << read.error();
  }
  const auto sample = SampleRobots(robots, 8, 3);
  ASSERT_EQ(sample.robots_size(), 16);
  // Treatments by name; within one, the file's order.
  for (int i = 0; i < 16; ++i) EXPECT_EQ(sample.robots(i).treatment(), i < 8 ? "60x10" : "60x30");
  for (int i = 1; i < 16; ++i) {
    if (i == 8) continue;
    const auto& a = sample.robots(i - 1);
    const auto& b = sample.robots(i);
    EXPECT_LT(std::make_pair(a.run(), a.individual()), std::make_pair(b.run(), b.individual()));
  }
  EXPECT_EQ(SampleRobots(robots, 8, 3).SerializeAsString(), sample.SerializeAsString());
  EXPECT_NE(SampleRobots(robots, 8, 4).SerializeAsString(), sample.SerializeAsString());
  EXPECT_EQ(SampleRobots(robots, 0, 3).robots_size(), 200);
  EXPECT_EQ(SampleRobots(robots, 500, 3).robots_size(), 200);
}

TEST(RecordedRobots, AFileThatIsNotRobotsIsAnErrorNamingIt) {
  ::ribo::v1::RecordedRobots robots;
  const Status read =
      ReadRecordedRobots(std::string(RIBO_SOURCE_DIR) + "/deploy/sweeps/quick.txtpb", &robots);
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().find("quick.txtpb"), std::string::npos) << read.error();
}

}  // namespace
}  // namespace ribo
