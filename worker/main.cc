// ribo-worker: evaluates ribbon robots. `--connect ENDPOINT` serves a master; `eval`, `fold`,
// `replay` and `export` work on files and patterns given on the command line.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <functional>
#include <iostream>

#include "common/cli/exit_status.h"
#include "common/cli/guarded_main.h"
#include "common/cli/version.h"
#include "common/proto/convert.h"
#include "common/proto/message_io.h"
#include "common/ribbon/fold_collision.h"
#include "common/ribbon/geometry.h"
#include "worker/cli/replay_command.h"
#include "worker/cli/robot_options.h"
#include "worker/cli/write_output.h"
#include "worker/export/mesh.h"
#include "worker/export/print_sequence.h"
#include "worker/job/evaluate_job.h"
#include "worker/serve/serve.h"

namespace {

std::atomic<bool> stop_requested{false};
extern "C" void RequestStop(int /*signal*/) { stop_requested = true; }

// Prints the error as "ribo-worker COMMAND: message" and returns its exit status.
int Fail(const std::string& command, const ribo::Error& error) {
  return ribo::ReportError("ribo-worker " + command, error);
}

// Runs `handle` on every job the options describe and prints the JSON line it returns; a job it
// rejects is reported on stderr and fails the command, the others still run.
int ForEachJob(
    const std::string& command, const ribo::RobotOptions& options,
    const std::function<ribo::Result<std::string>(const ribo::v1::EvaluationJob&)>& handle) {
  auto jobs = options.Jobs();
  if (!jobs) return Fail(command, jobs.failure());
  const auto labels = options.Labels();
  int status = ribo::kExitDone;
  for (std::size_t i = 0; i < jobs->size(); ++i) {
    const ribo::Result<std::string> line = handle((*jobs)[i]);
    if (!line) {
      status = Fail(command, line.failure().Within(labels[i] + ": "));
      continue;
    }
    std::cout << *line << "\n";
  }
  return status;
}

// One JSON result per robot.
ribo::Result<std::string> EvalLine(const ribo::v1::EvaluationJob& job) {
  const ribo::v1::EvaluationResult result = ribo::EvaluateJob(job);
  if (result.status() == ribo::v1::INVALID_INPUT) return ribo::Error{result.reason()};
  return ribo::ToJsonLine(result);
}

// The folded geometry of a robot, with its collision verdict.
ribo::Result<std::string> FoldLine(const ribo::v1::EvaluationJob& job) {
  const auto folded = ribo::FoldJob(job);
  if (!folded) return folded.failure();
  const auto collision =
      ribo::FindFoldCollision(folded->ribbon, folded->request.folding.overlap_tolerance_m);
  return ribo::ToJsonLine(
      ribo::FoldedRobotToProto(folded->pattern, folded->ribbon, collision, folded->fallbacks));
}

struct ExportOptions {
  std::string format;
  std::string units = "m";
  std::string out;
  bool per_segment = false;
};

// The folded robot as a triangle mesh file.
int Export(const ExportOptions& mesh_options, const ribo::RobotOptions& options) {
  const auto fail = [](const ribo::Error& error) { return Fail("export", error); };
  const std::string& format = mesh_options.format;
  if (format != "stl" && format != "obj" && format != "bend" && format != "gcode") {
    return fail(ribo::Error{"--format " + format + ": expected stl, obj, bend or gcode"});
  }
  if (mesh_options.units != "m" && mesh_options.units != "mm") {
    return fail(ribo::Error{"--units " + mesh_options.units + ": expected m or mm"});
  }
  const auto job = options.OneJob();
  if (!job) return fail(job.failure());
  const auto folded = ribo::FoldJob(*job);
  if (!folded) return fail(folded.failure().Within(options.Labels().front() + ": "));
  if (format == "bend" || format == "gcode") {
    // The printer's instructions: the pattern itself, not the simulated bodies.
    const ribo::FoldingConfig& folding = folded->request.folding;
    const ribo::RibbonMaterial material{folding.segment_width_m, folding.segment_thickness_m,
                                        folded->request.physics.density_kg_per_m3,
                                        folded->request.layout.motor_spacing, folding.geometry};
    const auto steps = ribo::PrintSequence(folded->pattern, material.motor_spacing, folding);
    const auto written =
        ribo::WriteOutput(mesh_options.out, format == "bend" ? ribo::PrintCsv(steps, material)
                                                             : ribo::PrintGcode(steps, material));
    if (!written) return fail(written.failure());
    return ribo::kExitDone;
  }

  const std::vector<ribo::PartBox> boxes = ribo::PlanBoxes(
      folded->ribbon, mesh_options.per_segment ? ribo::BoxPlan::kOnePerSegment
                                               : ribo::BoxPlan::kStraightRunsMerged);
  const double scale = mesh_options.units == "mm" ? 1000.0 : 1.0;
  const ribo::PhysicsConfig& physics = folded->request.physics;
  ribo::TriangleMesh mesh;
  if (physics.terrain.kind == ribo::TerrainKind::kFlat) {
    mesh = ribo::BoxesToMesh(boxes, scale);
  } else {
    // The robot where the simulation starts it, on the terrain around it.
    std::vector<ribo::PartBox> placed = boxes;
    const double lift = ribo::StartLift(folded->ribbon, physics);
    Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY);
    Eigen::Vector3d high = -low;
    for (ribo::PartBox& box : placed) {
      box.center.z() += lift;
      const Eigen::Vector3d reach = box.axes.cwiseAbs() * box.half_extents;
      low = low.cwiseMin(box.center - reach);
      high = high.cwiseMax(box.center + reach);
    }
    mesh = ribo::BoxesToMesh(placed, scale);
    ribo::AddTerrainToMesh(ribo::Terrain(physics.terrain), low.x(), high.x(), low.y(), high.y(),
                           /*margin_m=*/2.0, /*base_m=*/0.1, scale, &mesh);
  }
  const std::string title =
      "ribo folded robot, " + std::to_string(folded->pattern.size()) + " segments, a motor every " +
      std::to_string(folded->request.layout.motor_spacing) + ", units " + mesh_options.units;
  const std::string bytes =
      mesh_options.format == "stl"
          ? ribo::BinaryStl(mesh, title)
          : ribo::ObjText(mesh, title + ", folds " + ribo::FormatFoldPattern(folded->pattern));
  const auto written = ribo::WriteOutput(mesh_options.out, bytes);
  if (!written) return fail(written.failure());
  return ribo::kExitDone;
}

int Main(int argc, char** argv) {
  CLI::App app{"ribo-worker: folds ribbon robots, simulates them in ODE and scores their walk"};
  app.set_version_flag("--version", ribo::VersionLine("ribo-worker"));
  app.require_subcommand(0, 1);
  ribo::ServeOptions serve;
  std::string log_level = "info";
  app.add_option("--connect", serve.endpoint, "Serve the master at ENDPOINT (tcp://HOST:PORT)")
      ->type_name("ENDPOINT");
  app.add_option("--credit", serve.session.credit,
                 "Jobs held at once: one running, the rest queued")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_flag("--exit-with-master", serve.session.exit_on_goodbye,
               "Exit when the master ends its sweep (for workers a master starts itself)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  app.add_option("--test-slowdown", serve.straggler.slowdown,
                 "Testing only: send each result after F times its evaluation's time")
      ->type_name("F")
      ->check(CLI::Range(1.0, 1000.0))
      ->group("Testing");
  app.add_flag("--test-stall", serve.straggler.stall,
               "Testing only: take jobs and never answer them (heartbeats go on)")
      ->group("Testing");
  std::string curve_secret;
  std::string master_key;
  app.add_option("--curve-secret", curve_secret,
                 "This worker's CURVE secret key (ribo-master keygen); needs --master-key")
      ->type_name("FILE");
  app.add_option("--master-key", master_key,
                 "The master's CURVE public key (its .pub file): talk only to that master")
      ->type_name("FILE");

  CLI::App* eval =
      app.add_subcommand("eval", "Evaluate genomes or fold patterns; one JSON line each");
  const ribo::RobotOptions eval_options(*eval);
  CLI::App* fold = app.add_subcommand(
      "fold", "Print the folded geometry as JSON: segments, motors, collision verdict");
  const ribo::RobotOptions fold_options(*fold);

  const ribo::ReplayCommand replay(app);

  CLI::App* mesh = app.add_subcommand(
      "export",
      "Write one folded robot (as folded, before simulation) as a triangle mesh for 3D "
      "printing (a closed box shell per straight run of segments; overlapping shells intersect "
      "and slicers take their union), or as the instructions of a ribbon printer that bends it");
  const ribo::RobotOptions export_options(*mesh);
  ExportOptions export_settings;
  mesh->add_option("--format", export_settings.format,
                   "stl (binary STL), obj (Wavefront OBJ, one object per box), bend (the "
                   "printer's bends, feeds and motors as CSV) or gcode (the same for a two-axis "
                   "bender; docs/model.md \"Printing\")")
      ->required()
      ->group("Output");
  mesh->add_option("--units", export_settings.units, "m or mm (coordinates times 1000)")
      ->capture_default_str()
      ->group("Output");
  mesh->add_option("--out", export_settings.out, "The mesh file to write; - is stdout")
      ->type_name("FILE")
      ->required()
      ->group("Output");
  mesh->add_flag("--per-segment", export_settings.per_segment,
                 "One box per segment instead of one per straight run")
      ->group("Output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ribo::ExitForParseError(app, e, "ribo-worker");
  }
  if (eval->parsed()) return ForEachJob("eval", eval_options, EvalLine);
  if (fold->parsed()) return ForEachJob("fold", fold_options, FoldLine);
  if (replay.parsed()) return replay.Run();
  if (mesh->parsed()) return Export(export_settings, export_options);
  if (serve.endpoint.empty()) {
    return ribo::ReportError("ribo-worker",
                             ribo::Error{"give --connect ENDPOINT, or a command "
                                         "(eval, fold, replay, export); see --help"});
  }
  if (curve_secret.empty() != master_key.empty()) {
    return ribo::ReportError("ribo-worker",
                             ribo::Error{"--curve-secret and --master-key go together"});
  }
  if (!curve_secret.empty()) {
    if (!ribo::CurveAvailable()) {
      return ribo::ReportError("ribo-worker", ribo::Error{"this libzmq was built without CURVE"});
    }
    ribo::Result<ribo::CurveKeyPair> own = ribo::ReadSecretKeyFile(curve_secret);
    if (!own) return ribo::ReportError("ribo-worker", own.failure().Within("--curve-secret "));
    ribo::Result<std::string> master = ribo::ReadPublicKeyFile(master_key);
    if (!master) {
      return ribo::ReportError("ribo-worker", master.failure().Within("--master-key "));
    }
    serve.curve = ribo::ServeOptions::Curve{std::move(own).value(), std::move(master).value()};
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e [worker %P] %l: %v");
  std::signal(SIGTERM, RequestStop);
  std::signal(SIGINT, RequestStop);
  return ribo::Serve(serve, stop_requested);
}

}  // namespace

int main(int argc, char** argv) { return ribo::GuardedMain("ribo-worker", &Main, argc, argv); }
