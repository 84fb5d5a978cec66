// Command-line options to evaluation jobs.
#include "worker/cli/robot_options.h"

#include <charconv>

#include "common/proto/message_io.h"

namespace ribo {
namespace pb = ::ribo::v1;
namespace {

// "MIN:MAX" -> range, or why not.
Result<pb::LengthRange> ParseRange(const std::string& text) {
  const auto colon = text.find(':');
  std::uint32_t lo = 0;
  std::uint32_t hi = 0;
  const char* end = text.data() + text.size();
  if (colon == std::string::npos ||
      std::from_chars(text.data(), text.data() + colon, lo).ptr != text.data() + colon ||
      std::from_chars(text.data() + colon + 1, end, hi).ptr != end) {
    return Error{"--variable " + text + ": expected MIN:MAX, e.g. 60:300"};
  }
  pb::LengthRange range;
  range.set_min_segments(lo);
  range.set_max_segments(hi);
  return range;
}

}  // namespace

RobotOptions::RobotOptions(CLI::App& command) {
  command.add_option("genomes", genome_files_, "CPPN genome files (protobuf text or JSON)");
  command.add_option("--folds", folds_, "A fold pattern, one of . U D L R per segment")
      ->type_name("PATTERN");
  segments_option_ = command.add_option("--segments", segments_, "Fixed ribbon length")
                         ->capture_default_str()
                         ->group("Ribbon");
  command.add_option("--variable", variable_, "Variable length: the CPPN picks in MIN:MAX")
      ->type_name("MIN:MAX")
      ->excludes(segments_option_)
      ->group("Ribbon");
  command.add_option("--spacing", spacing_, "A motor every k segments")
      ->capture_default_str()
      ->group("Ribbon");
  command
      .add_flag("--no-collisions", no_collisions_,
                "No fold check; parts pass through each other (paper, Fig. 7)")
      ->group("Ribbon");
  command
      .add_option("--folding", folding_,
                  "as-designed (the paper) or self-avoiding: a CPPN's fold that would collide "
                  "gives way to its next most desired one (docs/model.md)")
      ->check(CLI::IsMember({"as-designed", "self-avoiding"}))
      ->capture_default_str()
      ->group("Ribbon");
  simulation_ = std::make_unique<MessageOptions>(command, pb::SimulationSpec(), "Simulation");
}

Result<std::vector<pb::EvaluationJob>> RobotOptions::Jobs() const {
  pb::EvaluationJob base;
  pb::RibbonSpec& ribbon = *base.mutable_ribbon();
  if (!variable_.empty()) {
    Result<pb::LengthRange> range = ParseRange(variable_);
    if (!range) return range.failure();
    *ribbon.mutable_variable() = *range;
  } else {
    ribbon.set_segments(segments_);
  }
  ribbon.set_motor_spacing(spacing_);
  ribbon.set_collision_mode(no_collisions_ ? pb::COLLISIONS_OFF : pb::COLLISIONS_ON);
  if (folding_ == "self-avoiding") ribbon.set_folding(pb::SELF_AVOIDING);
  if (Status applied = simulation_->Apply(base.mutable_simulation()); !applied) {
    return applied.failure();
  }

  std::vector<pb::EvaluationJob> jobs;
  for (const std::string& path : genome_files_) {
    pb::EvaluationJob job = base;
    if (Status read = ReadMessageFile(path, job.mutable_genome()); !read) {
      return read.failure();
    }
    jobs.push_back(std::move(job));
  }
  for (const std::string& pattern : folds_) {
    pb::EvaluationJob job = base;
    job.set_fold_pattern(pattern);
    // A pattern fixes the length: it need not be repeated with --segments.
    if (!job.ribbon().has_variable() && segments_option_->count() == 0) {
      job.mutable_ribbon()->set_segments(static_cast<std::uint32_t>(pattern.size()));
    }
    jobs.push_back(std::move(job));
  }
  if (jobs.empty()) return Error{"nothing to evaluate: give genome files or --folds PATTERN"};
  return jobs;
}

Result<pb::EvaluationJob> RobotOptions::OneJob() const {
  Result<std::vector<pb::EvaluationJob>> jobs = Jobs();
  if (!jobs) return jobs.failure();
  if (jobs->size() != 1) {
    return Error{"one robot at a time: give one genome file or one --folds PATTERN, not " +
                 std::to_string(jobs->size())};
  }
  return std::move(jobs->front());
}

std::vector<std::string> RobotOptions::Labels() const {
  std::vector<std::string> labels = genome_files_;
  for (std::size_t i = 0; i < folds_.size(); ++i)
    labels.push_back("--folds #" + std::to_string(i + 1));
  return labels;
}

}  // namespace ribo
