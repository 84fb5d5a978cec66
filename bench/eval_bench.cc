// ribo-bench-eval: milliseconds per evaluation of random legal fold patterns, or of robots
// evolution produced (from a sweep's checkpoints, or recorded in a file), and where the time
// goes (fold check, building the ODE scene, collision detection, stepping), plus the cost of
// rejected designs decoded from random CPPNs. Prints figures; it asserts nothing, so a busy
// machine cannot make it fail. Under callgrind with --instructions it also marks every measured
// evaluation so that bench/instructions.sh can count its instructions alone.
#include <valgrind/callgrind.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bench/pattern_set.h"
#include "bench/recorded_robots.h"
#include "common/cli/guarded_main.h"
#include "common/proto/message_io.h"
#include "common/ribbon/fold_collision.h"
#include "common/ribbon/geometry.h"
#include "common/ribbon/seed_genome.h"
#include "common/util/rng.h"
#include "common/util/sample_statistics.h"
#include "worker/sim/evaluate.h"

namespace ribo {
namespace {

using Clock = std::chrono::steady_clock;

// Accumulates the time spent in each simulation phase.
class PhaseTimer : public PhaseObserver {
 public:
  PhaseVerdict Enter(SimulationPhase phase) override {
    const Clock::time_point now = Clock::now();
    if (has_current_)
      seconds_[static_cast<int>(current_)] += std::chrono::duration<double>(now - since_).count();
    current_ = phase;
    since_ = now;
    has_current_ = phase != SimulationPhase::kDone;
    return PhaseVerdict::kGoOn;
  }
  double seconds(SimulationPhase phase) const { return seconds_[static_cast<int>(phase)]; }

 private:
  double seconds_[4] = {0, 0, 0, 0};
  SimulationPhase current_ = SimulationPhase::kBuild;
  Clock::time_point since_;
  bool has_current_ = false;
};

// Callgrind statistics per evaluation: zeroed before it, dumped after it under a label such as
// "ribo pass 60x30", which instructions.sh groups by.
class InstructionMarks {
 public:
  explicit InstructionMarks(bool on) : on_(on) {}
  void Begin() const {
    if (on_) CALLGRIND_ZERO_STATS;
  }
  void End(const std::string& label) const {
    if (on_) CALLGRIND_DUMP_STATS_AT(label.c_str());
  }

 private:
  bool on_;
};

// The seed CPPN with random weights, links from x and two hidden nodes: folds all along the
// ribbon, so that most long ribbons collide.
Genome RandomCppn(Rng& rng) {
  Genome genome = RibbonSeedGenome(/*variable_length=*/false, 0.0);
  const auto weight = [&rng] { return rng.Uniform(-3.0, 3.0); };
  for (ConnectionGene& link : genome.connections) link.weight = weight();
  std::uint64_t innovation = genome.connections.size();
  std::uint32_t next_node = kNodeLength + 1;
  for (int h = 0; h < 2; ++h) {
    const std::uint32_t hidden = next_node++;
    genome.nodes.push_back(
        {hidden, NodeKind::kHidden, kHiddenActivations[rng.Below(kHiddenActivations.size())]});
    genome.connections.push_back({innovation++, kNodeX, hidden, weight(), true});
    genome.connections.push_back({innovation++, kNodeD, hidden, weight(), true});
    for (std::uint32_t out : {kNodeUpDown, kNodeLeftRight}) {
      genome.connections.push_back({innovation++, hidden, out, weight(), true});
    }
  }
  for (std::uint32_t out : {kNodeUpDown, kNodeLeftRight}) {
    genome.connections.push_back({innovation++, kNodeX, out, weight(), true});
  }
  return genome;
}

double Seconds(Clock::time_point from) {
  return std::chrono::duration<double>(Clock::now() - from).count();
}

struct BenchOptions {
  PatternSet set{15, 0.1, 1, {"60x30", "150x10", "300x10"}};
  PhysicsConfig physics;
  InstructionMarks marks{false};
  bool terrain_given = false;  // --terrain: also for recorded robots, which carry their own.
  bool solver_given = false;   // --quickstep-iterations or --max-contacts-per-pair: likewise.
  bool cppn_phase = false;     // --cppn-phase (recorded robots).
  bool self_avoiding = false;  // --self-avoiding (recorded robots).
  bool each = false;           // --each: a line per recorded robot.
};

void BenchPassing(std::uint32_t segments, std::uint32_t spacing, const BenchOptions& options) {
  Rng rng(options.set.seed);
  const FoldingConfig folding;
  EvaluationRequest request;
  request.layout.segments = segments;
  request.layout.motor_spacing = spacing;
  request.physics = options.physics;
  const std::string label = "ribo pass " + std::to_string(segments) + "x" + std::to_string(spacing);

  std::vector<double> pass_ms;
  std::vector<double> check_us;
  double check_s = 0;
  double build_s = 0;
  double collide_s = 0;
  double step_s = 0;
  double total_s = 0;
  int attempts = 0;
  int rejected = 0;
  const int patterns = options.set.patterns;
  while (static_cast<int>(pass_ms.size()) < patterns && attempts < 100 * patterns) {
    ++attempts;
    request.robot = RandomFoldPattern(rng, segments, spacing, options.set.fold_chance);
    // The fold check on its own, as the evaluation runs it first.
    const Clock::time_point check_start = Clock::now();
    const FoldedRibbon ribbon = FoldRibbon(std::get<FoldPattern>(request.robot), spacing, folding);
    const bool collides = FindFoldCollision(ribbon, folding.overlap_tolerance_m).has_value();
    const double check = Seconds(check_start);
    if (collides) {
      ++rejected;
      continue;
    }
    PhaseTimer timer;
    options.marks.Begin();
    const Clock::time_point start = Clock::now();
    const Evaluation e = Evaluate(request, &timer);
    const double seconds = Seconds(start);
    options.marks.End(label);
    if (e.status != EvaluationStatus::kOk) continue;  // Unstable: not a passing evaluation.
    pass_ms.push_back(1e3 * seconds);
    check_us.push_back(1e6 * check);
    total_s += seconds;
    check_s += check;
    build_s += timer.seconds(SimulationPhase::kBuild);
    collide_s += timer.seconds(SimulationPhase::kCollide);
    step_s += timer.seconds(SimulationPhase::kStep);
  }
  if (pass_ms.empty()) {
    std::printf("%4u x%-2u  no legal pattern found in %d attempts\n", segments, spacing, attempts);
    return;
  }
  const double median = Median(pass_ms);
  std::printf(
      "%4u x%-2u %3u motors | passing: n=%3zu median %7.1f ms  %6.1f eval/s/core, fold check "
      "%6.1f us | fold check %4.1f%%  build %4.1f%%  collide %4.1f%%  step %4.1f%% | %d patterns "
      "rejected on the way\n",
      segments, spacing, MotorCount(segments, spacing), pass_ms.size(), median, 1e3 / median,
      Median(check_us), 100 * check_s / total_s, 100 * build_s / total_s, 100 * collide_s / total_s,
      100 * step_s / total_s, rejected);
}

// Designs decoded from random CPPNs that the fold check rejects: decoding, folding and the check.
void BenchRejected(std::uint32_t segments, std::uint32_t spacing, const BenchOptions& options) {
  Rng rng(options.set.seed);
  EvaluationRequest request;
  request.layout.segments = segments;
  request.layout.motor_spacing = spacing;
  request.physics = options.physics;
  const std::string label =
      "ribo reject " + std::to_string(segments) + "x" + std::to_string(spacing);
  std::vector<double> reject_us;
  int attempts = 0;
  const int patterns = options.set.patterns;
  while (static_cast<int>(reject_us.size()) < patterns && attempts < 100 * patterns) {
    ++attempts;
    request.robot = RandomCppn(rng);
    // A passing design would be simulated: only rejected ones are measured and marked.
    const FoldPattern pattern = ResolveRobot(request)->pattern;
    const FoldedRibbon ribbon = FoldRibbon(pattern, spacing, request.folding);
    if (!FindFoldCollision(ribbon, request.folding.overlap_tolerance_m)) continue;
    options.marks.Begin();
    const Clock::time_point start = Clock::now();
    const Evaluation e = Evaluate(request);
    const double seconds = Seconds(start);
    options.marks.End(label);
    if (e.status == EvaluationStatus::kFoldCollision) reject_us.push_back(1e6 * seconds);
  }
  std::printf("%4u x%-2u rejected designs from random CPPNs: n=%3zu of %d, median %.1f us\n",
              segments, spacing, reject_us.size(), attempts,
              reject_us.empty() ? 0.0 : Median(reject_us));
}

// For --cppn-phase: the genome gains the co-evolved controller's two outputs, linked from the
// bias with weights that saturate them to phase 0 and the whole limit, the paper's drive of the
// first motor (docs/model.md "Co-evolved control"). On one-motor ribbons (x30) the robot then
// walks exactly as before, so the difference in cost is what the outputs add.
void DriveWithThePapersFirstMotor(EvaluationRequest& request) {
  auto* genome = std::get_if<Genome>(&request.robot);
  if (!genome) return;
  std::uint32_t next_id = 0;
  std::uint64_t next_innovation = 0;
  std::uint32_t bias = 0;
  for (const NodeGene& n : genome->nodes) {
    next_id = std::max(next_id, n.id + 1);
    if (n.kind == NodeKind::kBias) bias = n.id;
  }
  for (const ConnectionGene& c : genome->connections)
    next_innovation = std::max(next_innovation, c.innovation + 1);
  for (const double weight : {-100.0, 100.0}) {
    genome->nodes.push_back({next_id, NodeKind::kOutput, Activation::kBipolarSigmoid});
    genome->connections.push_back({next_innovation++, bias, next_id++, weight, true});
  }
  request.physics.controller = Controller::kCppnPhase;
}

// Robots evolution produced, by treatment and generation: every robot as a worker evaluates it
// (a fold collision costs its check alone), and those that pass it.
void BenchRecorded(const ::ribo::v1::RecordedRobots& recorded, const BenchOptions& options) {
  struct Group {
    std::vector<double> all_ms;
    std::vector<double> pass_ms;
    double build_s = 0;
    double collide_s = 0;
    double step_s = 0;
    double pass_s = 0;
    int collisions = 0;
    std::uint32_t segments = 0;
    // Of each passing robot, per step: contact joints, and QuickStep's constraint rows (three a
    // contact with friction, six a hinge servo: ODE's getInfo1 of the two joints).
    std::vector<double> contacts;
    std::vector<double> part_contacts;
    std::vector<double> rows;
  };
  std::map<std::pair<std::string, std::uint32_t>, Group> groups;
  for (const auto& robot : recorded.robots()) {
    Result<EvaluationRequest> request = RecordedRequest(robot);
    if (!request) {
      std::fprintf(stderr, "ribo-bench-eval: %s\n", request.error().c_str());
      continue;
    }
    if (options.physics.engine != request->physics.engine) {
      request->physics.engine = options.physics.engine;
    }
    if (options.terrain_given) request->physics.terrain = options.physics.terrain;
    if (options.solver_given) {
      request->physics.quickstep_iterations = options.physics.quickstep_iterations;
      request->physics.max_contacts_per_pair = options.physics.max_contacts_per_pair;
    }
    if (options.cppn_phase) DriveWithThePapersFirstMotor(*request);
    if (options.self_avoiding && request->layout.collisions == CollisionMode::kOn)
      request->layout.folding = FoldingMode::kSelfAvoiding;
    Group& group = groups[{robot.treatment(), robot.generation()}];
    const std::string label =
        "ribo evolved " + robot.treatment() + " g" + std::to_string(robot.generation());
    PhaseTimer timer;
    options.marks.Begin();
    const Clock::time_point start = Clock::now();
    const Evaluation e = Evaluate(*request, &timer);
    const double seconds = Seconds(start);
    options.marks.End(label);
    group.all_ms.push_back(1e3 * seconds);
    group.segments = e.segments;
    const double steps = std::max<double>(e.steps_simulated, 1);
    const double contacts = static_cast<double>(e.scenery_contacts + e.part_contacts) / steps;
    const double part_contacts = static_cast<double>(e.part_contacts) / steps;
    const double rows = (request->physics.friction_mu > 0 ? 3.0 : 1.0) * contacts + 6.0 * e.motors;
    if (options.each) {
      std::printf(
          "%s run %u individual %u: %s, %.1f ms, %u steps, per step %.2f contacts (%.2f "
          "between parts), %.1f rows\n",
          robot.treatment().c_str(), robot.run(), robot.individual(),
          e.status == EvaluationStatus::kOk              ? "ok"
          : e.status == EvaluationStatus::kFoldCollision ? "fold collision"
                                                         : "not ok",
          1e3 * seconds, e.steps_simulated, contacts, part_contacts, rows);
    }
    if (e.status == EvaluationStatus::kFoldCollision) ++group.collisions;
    if (e.status != EvaluationStatus::kOk) continue;
    group.pass_ms.push_back(1e3 * seconds);
    group.contacts.push_back(contacts);
    group.part_contacts.push_back(part_contacts);
    group.rows.push_back(rows);
    group.pass_s += seconds;
    group.build_s += timer.seconds(SimulationPhase::kBuild);
    group.collide_s += timer.seconds(SimulationPhase::kCollide);
    group.step_s += timer.seconds(SimulationPhase::kStep);
  }
  for (const auto& [key, g] : groups) {
    const double pass_s = g.pass_s > 0 ? g.pass_s : 1.0;
    std::printf(
        "%-14s gen %3u | robots n=%3zu mean %7.2f ms, fold collisions %3.0f%% | passing n=%3zu "
        "median %7.1f ms  build %4.1f%%  collide %4.1f%%  step %4.1f%% | per step: contacts "
        "median %5.1f (between parts %5.1f), QuickStep rows median %5.1f\n",
        key.first.c_str(), key.second, g.all_ms.size(), Mean(g.all_ms),
        100.0 * g.collisions / static_cast<double>(g.all_ms.size()), g.pass_ms.size(),
        g.pass_ms.empty() ? 0.0 : Median(g.pass_ms), 100 * g.build_s / pass_s,
        100 * g.collide_s / pass_s, 100 * g.step_s / pass_s,
        g.contacts.empty() ? 0.0 : Median(g.contacts),
        g.part_contacts.empty() ? 0.0 : Median(g.part_contacts),
        g.rows.empty() ? 0.0 : Median(g.rows));
  }
}

int Main(int argc, char** argv) {
  CLI::App app{"ribo-bench-eval: cost of one evaluation on random legal fold patterns"};
  BenchOptions options;
  std::string engine = "fast";
  bool instructions = false;
  bool rejected = false;
  AddPatternSetOptions(app, options.set, "Measured evaluations per configuration");
  AddEngineOption(app, engine, "fast or reference");
  CLI::Option* iterations =
      app.add_option("--quickstep-iterations", options.physics.quickstep_iterations,
                     "QuickStep iterations (changes the physics; see ribo-bench-agreement)")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
  CLI::Option* contacts =
      app.add_option("--max-contacts-per-pair", options.physics.max_contacts_per_pair,
                     "Contact points per geom pair (changes the physics; see "
                     "ribo-bench-agreement)")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
  app.add_flag("--rejected", rejected, "Also measure rejected designs decoded from random CPPNs");
  std::string terrain;
  app.add_option("--terrain", terrain,
                 "flat, rough or steps, with the schema's defaults for its numbers (docs/model.md "
                 "\"Terrain and task\"); recorded robots keep their own without it")
      ->check(CLI::IsMember({"flat", "rough", "steps"}));
  app.add_flag("--self-avoiding", options.self_avoiding,
               "Recorded robots printed with self-avoiding folding (docs/model.md)");
  app.add_flag("--cppn-phase", options.cppn_phase,
               "Recorded robots with the co-evolved controller's two outputs added, saturated to "
               "the paper's drive of the first motor (the same walk on one-motor ribbons)");
  std::string from;
  std::vector<std::string> robots_files;
  std::string record;
  RecordOptions record_options;
  app.add_option("--from", from,
                 "Robots evolution produced: the populations in a sweep directory's checkpoints "
                 "instead of random patterns")
      ->type_name("SWEEP_DIR");
  app.add_option("--robots", robots_files,
                 "Robots recorded in files (ribo.v1.RecordedRobots, binary .pb or text; "
                 "bench/robots/ has some)")
      ->type_name("FILE")
      ->excludes("--from");
  app.add_option("--treatment", record_options.treatments, "With --from: only these treatments");
  app.add_option("--sample", record_options.sample,
                 "With --from or --robots: robots per treatment, drawn by --seed (0: all)")
      ->capture_default_str();
  app.add_option("--record", record,
                 "With --from or --robots: write the robots to FILE (binary "
                 "ribo.v1.RecordedRobots) instead of timing; --robots reads several such files, "
                 "or text ones")
      ->type_name("FILE");
  app.add_flag("--each", options.each,
               "Recorded robots: a line for each robot simulated, in the order of callgrind's "
               "dumps with --instructions");
  app.add_flag("--instructions", instructions,
               "Mark each evaluation for callgrind (run by bench/instructions.sh)");
  CLI11_PARSE(app, argc, argv);
  if (instructions && !RUNNING_ON_VALGRIND) {
    std::fprintf(stderr,
                 "ribo-bench-eval: --instructions needs valgrind --tool=callgrind; "
                 "bench/instructions.sh runs it so\n");
    return 2;
  }
  const Result<std::vector<BenchLayout>> layouts = ParseLayouts(options.set.layouts);
  if (!layouts) {
    std::fprintf(stderr, "ribo-bench-eval: %s\n", layouts.error().c_str());
    return 2;
  }
  options.marks = InstructionMarks(instructions);
  options.physics.engine = EngineNamed(engine);
  options.terrain_given = !terrain.empty();
  options.solver_given = iterations->count() > 0 || contacts->count() > 0;
  options.physics.terrain.kind = terrain == "rough"   ? TerrainKind::kRough
                                 : terrain == "steps" ? TerrainKind::kSteps
                                                      : TerrainKind::kFlat;
  if (!from.empty() || !robots_files.empty()) {
    ::ribo::v1::RecordedRobots recorded;
    if (!from.empty()) {
      record_options.seed = options.set.seed;
      Result<::ribo::v1::RecordedRobots> read = RecordFromSweep(from, record_options);
      if (!read) {
        std::fprintf(stderr, "ribo-bench-eval: %s\n", read.error().c_str());
        return 2;
      }
      recorded = std::move(read).value();
    }
    for (const std::string& file : robots_files) {
      if (Status read = ReadRecordedRobots(file, &recorded); !read) {
        std::fprintf(stderr, "ribo-bench-eval: %s\n", read.error().c_str());
        return 2;
      }
    }
    if (!robots_files.empty() && record_options.sample > 0)
      recorded = SampleRobots(recorded, record_options.sample, options.set.seed);
    if (!record.empty()) {
      std::string sources = "--from " + std::filesystem::path(from).filename().string();
      if (from.empty()) {
        sources = "--robots";
        for (const std::string& file : robots_files)
          sources += " " + std::filesystem::path(file).filename().string();
      }
      recorded.set_source("ribo-bench-eval " + sources + " --sample " +
                          std::to_string(record_options.sample) + " --seed " +
                          std::to_string(options.set.seed));
      // Binary, which is a fifth of the text format's size; `protoc --decode` shows it.
      std::ofstream out(record, std::ios::binary | std::ios::trunc);
      out << recorded.SerializeAsString();
      if (!out) {
        std::fprintf(stderr, "ribo-bench-eval: --record %s: cannot write\n", record.c_str());
        return 1;
      }
      std::printf("%s: %d robots\n", record.c_str(), recorded.robots_size());
      return 0;
    }
    BenchRecorded(recorded, options);
    return 0;
  }
  for (const BenchLayout& layout : *layouts) {
    BenchPassing(layout.segments, layout.spacing, options);
    if (rejected) BenchRejected(layout.segments, layout.spacing, options);
  }
  return 0;
}

}  // namespace
}  // namespace ribo

int main(int argc, char** argv) {
  return ribo::GuardedMain("ribo-bench-eval", &ribo::Main, argc, argv);
}
