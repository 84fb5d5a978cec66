// ribo-bench-decode: genomes a second the master turns into cache keys, on the pool a sweep
// decodes with (ParallelFor and CacheKeyOfGenome, as SweepCore::Enqueue calls them: one
// generation's batch at a time), for each number of threads beside the caller. The genomes are
// robots evolution produced (RecordedRobots files, bench/robots/). Windows of the thread
// counts alternate, so that a machine's other load falls on all of them alike; the scaling is
// the median of each round's ratio. Also checks that every count gives the same keys. Prints
// figures; asserts nothing.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/cli/guarded_main.h"
#include "common/proto/convert.h"
#include "common/proto/message_io.h"
#include "common/util/sample_statistics.h"
#include "master/sweep/cache_key.h"
#include "master/sweep/parallel_for.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using Clock = std::chrono::steady_clock;

// A key, or nothing for a genome without one: comparable across thread counts.
std::optional<std::string> OptionalKey(Result<std::string> key) {
  if (!key) return std::nullopt;
  return std::move(*key);
}

// A genome with the treatment its robot was recorded under.
struct Decodable {
  Genome genome;
  TreatmentPlan treatment;
};

// The treatment of a recorded job: what decoding needs of its ribbon and simulation.
Result<TreatmentPlan> TreatmentOf(const pb::RecordedRobot& robot) {
  TreatmentPlan treatment;
  treatment.name = robot.treatment();
  Result<RibbonLayout> layout = LayoutFromProto(robot.job().ribbon());
  if (!layout) return layout.failure();
  Result<FoldingConfig> folding = FoldingFromProto(robot.job().simulation());
  if (!folding) return folding.failure();
  Result<Controller> controller = ControllerFromProto(robot.job().simulation().controller());
  if (!controller) return controller.failure();
  treatment.layout = *layout;
  treatment.folding = *folding;
  treatment.controller = *controller;
  return treatment;
}

// Decodes batches of `batch` genomes, cycling through `all`, for `seconds`; genomes a second.
double Rate(ParallelFor& pool, const std::vector<Decodable>& all, std::size_t batch, double seconds,
            std::vector<std::optional<std::string>>& keys) {
  std::size_t next = 0;
  std::uint64_t decoded = 0;
  const auto start = Clock::now();
  const auto until = start + std::chrono::duration<double>(seconds);
  while (Clock::now() < until) {
    const std::size_t first = next;
    const std::size_t n = std::min(batch, all.size() - first);
    pool.Run(n, [&](std::size_t i) {
      keys[first + i] =
          OptionalKey(CacheKeyOfGenome(all[first + i].genome, all[first + i].treatment));
    });
    decoded += n;
    next = first + n == all.size() ? 0 : first + n;
  }
  return static_cast<double>(decoded) / std::chrono::duration<double>(Clock::now() - start).count();
}

int Main(int argc, char** argv) {
  CLI::App app{"ribo-bench-decode: genomes a second the master's decoding pool turns into keys"};
  std::vector<std::string> files;
  std::vector<std::size_t> thread_counts{0, 1};
  std::size_t batch = 100;
  int rounds = 7;
  double seconds = 1.0;
  app.add_option("--robots", files, "RecordedRobots files (bench/robots/*.pb)")
      ->type_name("FILE")
      ->required();
  app.add_option("--threads", thread_counts, "Threads beside the caller, one pool each")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--batch", batch, "Genomes per call, as one generation's jobs")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--rounds", rounds, "Rounds; each measures every thread count once")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seconds", seconds, "Length of one measurement")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  pb::RecordedRobots recorded;
  for (const std::string& file : files) {
    if (Status read = ReadRecordedRobots(file, &recorded); !read) {
      std::fprintf(stderr, "ribo-bench-decode: %s\n", read.error().c_str());
      return 2;
    }
  }
  std::set<std::string> treatments;
  std::vector<Decodable> all;
  for (const pb::RecordedRobot& robot : recorded.robots()) {
    Result<Genome> genome = GenomeFromProto(robot.job().genome());
    Result<TreatmentPlan> treatment = TreatmentOf(robot);
    if (!genome || !treatment) {
      std::fprintf(stderr, "ribo-bench-decode: %s run %u individual %u: %s\n",
                   robot.treatment().c_str(), robot.run(), robot.individual(),
                   (!genome ? genome.error() : treatment.error()).c_str());
      return 2;
    }
    treatments.insert(robot.treatment());
    all.push_back({std::move(genome).value(), std::move(treatment).value()});
  }
  if (all.empty()) {
    std::fprintf(stderr, "ribo-bench-decode: the files hold no robots\n");
    return 2;
  }

  std::vector<std::unique_ptr<ParallelFor>> pools;
  for (std::size_t threads : thread_counts) pools.push_back(std::make_unique<ParallelFor>(threads));
  std::vector<std::vector<std::optional<std::string>>> keys(
      pools.size(), std::vector<std::optional<std::string>>(all.size()));
  for (std::size_t p = 0; p < pools.size(); ++p) {  // Every key once, before the clock runs.
    pools[p]->Run(all.size(), [&](std::size_t i) {
      keys[p][i] = OptionalKey(CacheKeyOfGenome(all[i].genome, all[i].treatment));
    });
  }
  std::vector<std::vector<double>> rates(pools.size());
  std::vector<std::vector<double>> ratios(pools.size());
  for (int round = 0; round < rounds; ++round) {
    for (std::size_t p = 0; p < pools.size(); ++p) {
      rates[p].push_back(Rate(*pools[p], all, batch, seconds, keys[p]));
      ratios[p].push_back(rates[p].back() / rates[0].back());
    }
  }
  std::printf("%zu genomes (%zu treatments), batches of %zu, %d rounds of %.1f s each\n",
              all.size(), treatments.size(), batch, rounds, seconds);
  for (std::size_t p = 0; p < pools.size(); ++p) {
    const double median = Median(rates[p]);
    std::printf(
        "%zu threads beside the caller (%zu decoding): median %8.0f genomes/s (%.2f us a genome), "
        "%.2fx the first count (median of the rounds' ratios); keys %s\n",
        thread_counts[p], thread_counts[p] + 1, median, 1e6 / median, Median(ratios[p]),
        keys[p] == keys[0] ? "identical" : "DIFFERENT");
  }
  return 0;
}

}  // namespace
}  // namespace ribo

int main(int argc, char** argv) {
  return ribo::GuardedMain("ribo-bench-decode", &ribo::Main, argc, argv);
}
