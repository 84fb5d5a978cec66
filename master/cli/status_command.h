// `ribo-master status`: how far a sweep's output directory has come, treatment by treatment.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace ribo {

class StatusCommand {
 public:
  explicit StatusCommand(CLI::App& app);
  bool parsed() const { return command_->parsed(); }
  // Prints the progress table of the directory. REQUIRES: parsed().
  int Run() const;

 private:
  CLI::App* command_ = nullptr;
  std::string dir_;
  bool json_ = false;
};

}  // namespace ribo
