// `ribo-master report DIR`: the shell over WriteReport.
#pragma once

#include <CLI/CLI.hpp>

#include "master/report/write_report.h"

namespace ribo {

class ReportCommand {
 public:
  explicit ReportCommand(CLI::App& app);
  bool parsed() const { return command_->parsed(); }
  // Writes DIR/report and prints the page's path. REQUIRES: parsed().
  int Run();

 private:
  CLI::App* command_ = nullptr;
  ReportOptions options_;
  bool no_replay_ = false;
  bool no_claims_ = false;
};

}  // namespace ribo
