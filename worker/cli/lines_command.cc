#include "worker/cli/lines_command.h"

#include <iostream>
#include <string>

#include "common/cli/exit_status.h"
#include "common/proto/convert.h"
#include "common/proto/message_io.h"
#include "common/ribbon/fold_collision.h"
#include "worker/job/evaluate_job.h"

namespace ribo {
namespace {

Result<std::string> EvaluationLine(const ::ribo::v1::EvaluationJob& job) {
  const ::ribo::v1::EvaluationResult result = EvaluateJob(job);
  if (result.status() == ::ribo::v1::INVALID_INPUT) return Error{result.reason()};
  return ToJsonLine(result);
}

Result<std::string> FoldedGeometryLine(const ::ribo::v1::EvaluationJob& job) {
  const auto folded = FoldJob(job);
  if (!folded) return folded.failure();
  const auto collision =
      FindFoldCollision(folded->ribbon, folded->request.folding.overlap_tolerance_m);
  return ToJsonLine(
      FoldedRobotToProto(folded->pattern, folded->ribbon, collision, folded->fallbacks));
}

}  // namespace

LinesCommand::LinesCommand(CLI::App& app, Line line)
    : line_(line),
      command_(
          line == Line::kEvaluation
              ? app.add_subcommand("eval", "Evaluate genomes or fold patterns; one JSON line each")
              : app.add_subcommand("fold",
                                   "Print the folded geometry as JSON: segments, motors, "
                                   "collision verdict")),
      robot_(std::make_unique<RobotOptions>(*command_)) {}

int LinesCommand::Run() const {
  const std::string name = "ribo-worker " + command_->get_name();
  auto jobs = robot_->Jobs();
  if (!jobs) return ReportError(name, jobs.failure());
  const auto labels = robot_->Labels();
  int status = kExitDone;
  for (std::size_t i = 0; i < jobs->size(); ++i) {
    const Result<std::string> line =
        line_ == Line::kEvaluation ? EvaluationLine((*jobs)[i]) : FoldedGeometryLine((*jobs)[i]);
    if (!line) {
      status = ReportError(name, line.failure().Within(labels[i] + ": "));
      continue;
    }
    std::cout << *line << "\n";
  }
  return status;
}

}  // namespace ribo
