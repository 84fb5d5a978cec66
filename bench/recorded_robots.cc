// Reading a sweep directory's populations as benchmark robots.
#include "bench/recorded_robots.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "common/proto/message_io.h"
#include "common/util/rng.h"
#include "ribo/v1/sweep.pb.h"
#include "worker/job/evaluate_job.h"

namespace ribo {

namespace fs = std::filesystem;
namespace pb = ::ribo::v1;

Result<pb::RecordedRobots> RecordFromSweep(const std::string& dir, const RecordOptions& options) {
  pb::Sweep sweep;
  if (Status read = ReadMessageFile(dir + "/sweep.txtpb", &sweep); !read) return read.failure();
  // Each treatment's job tail: the sweep's defaults, then the treatment's own fields.
  std::map<std::string, pb::EvaluationJob> tails;
  for (const pb::Treatment& treatment : sweep.treatment()) {
    pb::EvaluationJob& tail = tails[treatment.name()];
    *tail.mutable_ribbon() = sweep.defaults().ribbon();
    tail.mutable_ribbon()->MergeFrom(treatment.ribbon());
    *tail.mutable_simulation() = sweep.defaults().simulation();
    tail.mutable_simulation()->MergeFrom(treatment.simulation());
  }
  for (const std::string& name : options.treatments) {
    if (!tails.contains(name)) return Error{dir + "/sweep.txtpb: no treatment " + name};
  }
  std::error_code error;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir + "/state", error)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("run-") && name.ends_with(".pb")) files.push_back(entry.path());
  }
  if (error) return Error{dir + "/state: " + error.message()};
  std::sort(files.begin(), files.end());

  pb::RecordedRobots all;
  for (const fs::path& file : files) {
    pb::RunCheckpoint checkpoint;
    if (Status read = ReadBinaryMessageFile(file.string(), "a run checkpoint", &checkpoint);
        !read) {
      return read.failure();
    }
    const auto tail = tails.find(checkpoint.treatment());
    if (tail == tails.end()) continue;
    if (!options.treatments.empty() &&
        std::find(options.treatments.begin(), options.treatments.end(), tail->first) ==
            options.treatments.end()) {
      continue;
    }
    const pb::RunState& state = checkpoint.neat();
    for (int i = 0; i < state.population_size(); ++i) {
      pb::RecordedRobot robot;
      robot.set_treatment(checkpoint.treatment());
      robot.set_run(checkpoint.run());
      robot.set_generation(state.generation());
      robot.set_individual(static_cast<std::uint32_t>(i));
      *robot.mutable_job() = tail->second;
      *robot.mutable_job()->mutable_genome() = state.population(i).genome();
      robot.mutable_job()->mutable_key()->set_generation(state.generation());
      robot.mutable_job()->mutable_key()->set_individual(static_cast<std::uint32_t>(i));
      *all.add_robots() = std::move(robot);
    }
  }
  return SampleRobots(all, options.sample, options.seed);
}

pb::RecordedRobots SampleRobots(const pb::RecordedRobots& robots, std::uint32_t sample,
                                std::uint64_t seed) {
  std::map<std::string, std::vector<const pb::RecordedRobot*>> by_treatment;
  for (const pb::RecordedRobot& robot : robots.robots())
    by_treatment[robot.treatment()].push_back(&robot);
  pb::RecordedRobots out;
  out.set_source(robots.source());
  Rng rng(seed);
  for (auto& [name, group] : by_treatment) {
    if (sample > 0 && group.size() > sample) {
      // A seeded partial shuffle; the sample keeps the robots' order.
      std::vector<std::size_t> order(group.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      for (std::size_t i = 0; i < sample; ++i) {
        std::swap(order[i], order[i + rng.Below(order.size() - i)]);
      }
      order.resize(sample);
      std::sort(order.begin(), order.end());
      for (std::size_t i : order) *out.add_robots() = *group[i];
    } else {
      for (const pb::RecordedRobot* robot : group) *out.add_robots() = *robot;
    }
  }
  return out;
}

Result<EvaluationRequest> RecordedRequest(const pb::RecordedRobot& robot) {
  Result<EvaluationRequest> request = RequestFromJob(robot.job());
  if (!request) {
    return request.failure().Within(robot.treatment() + " run " + std::to_string(robot.run()) +
                                    " individual " + std::to_string(robot.individual()) + ": ");
  }
  return request;
}

}  // namespace ribo
