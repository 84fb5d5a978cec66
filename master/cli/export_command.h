// `ribo-master export DIR --sqlite FILE`: a sweep's database made from its checkpoints, for a
// sweep made before DIR/results.sqlite existed or with --no-database. It reads without the lock,
// so it may run beside the sweep's master.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace ribo {

class ExportCommand {
 public:
  explicit ExportCommand(CLI::App& app);
  bool parsed() const { return command_->parsed(); }
  // Writes the database. REQUIRES: parsed().
  int Run() const;

 private:
  CLI::App* command_ = nullptr;
  std::string dir_;
  std::string sqlite_;
};

}  // namespace ribo
