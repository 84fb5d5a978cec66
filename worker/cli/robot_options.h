// The options `ribo-worker eval`, `fold`, `replay` and `export` share: which robots, on which
// ribbon, with which model numbers.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "common/cli/message_options.h"
#include "common/util/result.h"
#include "ribo/v1/ribo.pb.h"

namespace ribo {

class RobotOptions {
 public:
  explicit RobotOptions(CLI::App& command);

  // One job per genome file and per --folds pattern, in the order given. Fails with a one-line
  // message on an unreadable genome file or a bad option value.
  Result<std::vector<::ribo::v1::EvaluationJob>> Jobs() const;

  // The one robot of a command that writes one file; fails unless exactly one is given.
  Result<::ribo::v1::EvaluationJob> OneJob() const;

  // A label per job for messages: the genome file or "--folds #i".
  std::vector<std::string> Labels() const;

 private:
  std::vector<std::string> genome_files_;
  std::vector<std::string> folds_;
  std::uint32_t segments_ = 60;
  std::string variable_;
  std::uint32_t spacing_ = 30;
  bool no_collisions_ = false;
  std::string folding_ = "as-designed";
  std::unique_ptr<MessageOptions> simulation_;
  CLI::Option* segments_option_ = nullptr;
};

}  // namespace ribo
