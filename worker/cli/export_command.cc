#include "worker/cli/export_command.h"

#include <cmath>

#include "common/cli/exit_status.h"
#include "common/ribbon/geometry.h"
#include "worker/cli/write_output.h"
#include "worker/export/mesh.h"
#include "worker/export/print_sequence.h"
#include "worker/job/evaluate_job.h"

namespace ribo {
namespace {

int Fail(const Error& error) { return ReportError("ribo-worker export", error); }

// The printer's instructions: the pattern itself, not the simulated bodies.
std::string PrinterInstructions(const FoldedJob& folded, bool gcode) {
  const FoldingConfig& folding = folded.request.folding;
  const RibbonMaterial material{folding.segment_width_m, folding.segment_thickness_m,
                                folded.request.physics.density_kg_per_m3,
                                folded.request.layout.motor_spacing, folding.geometry};
  const auto steps = PrintSequence(folded.pattern, material.motor_spacing, folding);
  return gcode ? PrintGcode(steps, material) : PrintCsv(steps, material);
}

// The robot's boxes; off flat ground, where the simulation starts it, on the terrain around it.
TriangleMesh RobotMesh(const FoldedJob& folded, bool per_segment, double scale) {
  const std::vector<PartBox> boxes = PlanBoxes(
      folded.ribbon, per_segment ? BoxPlan::kOnePerSegment : BoxPlan::kStraightRunsMerged);
  const PhysicsConfig& physics = folded.request.physics;
  if (physics.terrain.kind == TerrainKind::kFlat) return BoxesToMesh(boxes, scale);
  std::vector<PartBox> placed = boxes;
  const double lift = StartLift(folded.ribbon, physics);
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d high = -low;
  for (PartBox& box : placed) {
    box.center.z() += lift;
    const Eigen::Vector3d reach = box.axes.cwiseAbs() * box.half_extents;
    low = low.cwiseMin(box.center - reach);
    high = high.cwiseMax(box.center + reach);
  }
  TriangleMesh mesh = BoxesToMesh(placed, scale);
  AddTerrainToMesh(Terrain(physics.terrain), low.x(), high.x(), low.y(), high.y(),
                   /*margin_m=*/2.0, /*base_m=*/0.1, scale, &mesh);
  return mesh;
}

}  // namespace

ExportCommand::ExportCommand(CLI::App& app)
    : command_(app.add_subcommand(
          "export",
          "Write one folded robot (as folded, before simulation) as a triangle mesh for 3D "
          "printing (a closed box shell per straight run of segments; overlapping shells "
          "intersect and slicers take their union), or as the instructions of a ribbon printer "
          "that bends it")),
      robot_(std::make_unique<RobotOptions>(*command_)) {
  command_
      ->add_option("--format", format_,
                   "stl (binary STL), obj (Wavefront OBJ, one object per box), bend (the "
                   "printer's bends, feeds and motors as CSV) or gcode (the same for a two-axis "
                   "bender; docs/model.md \"Printing\")")
      ->required()
      ->group("Output");
  command_->add_option("--units", units_, "m or mm (coordinates times 1000)")
      ->capture_default_str()
      ->group("Output");
  command_->add_option("--out", out_, "The mesh file to write; - is stdout")
      ->type_name("FILE")
      ->required()
      ->group("Output");
  command_
      ->add_flag("--per-segment", per_segment_,
                 "One box per segment instead of one per straight run")
      ->group("Output");
}

int ExportCommand::Run() const {
  if (format_ != "stl" && format_ != "obj" && format_ != "bend" && format_ != "gcode") {
    return Fail(Error{"--format " + format_ + ": expected stl, obj, bend or gcode"});
  }
  if (units_ != "m" && units_ != "mm") {
    return Fail(Error{"--units " + units_ + ": expected m or mm"});
  }
  const auto job = robot_->OneJob();
  if (!job) return Fail(job.failure());
  const auto folded = FoldJob(*job);
  if (!folded) return Fail(folded.failure().Within(robot_->Labels().front() + ": "));

  std::string bytes;
  if (format_ == "bend" || format_ == "gcode") {
    bytes = PrinterInstructions(*folded, format_ == "gcode");
  } else {
    const TriangleMesh mesh = RobotMesh(*folded, per_segment_, units_ == "mm" ? 1000.0 : 1.0);
    const std::string title = "ribo folded robot, " + std::to_string(folded->pattern.size()) +
                              " segments, a motor every " +
                              std::to_string(folded->request.layout.motor_spacing) + ", units " +
                              units_;
    bytes = format_ == "stl"
                ? BinaryStl(mesh, title)
                : ObjText(mesh, title + ", folds " + FormatFoldPattern(folded->pattern));
  }
  const auto written = WriteOutput(out_, bytes);
  if (!written) return Fail(written.failure());
  return kExitDone;
}

}  // namespace ribo
