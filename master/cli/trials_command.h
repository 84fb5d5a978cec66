// `ribo-master xor` and `ribo-master fold-target`: the NEAT engine proved on problems with
// known solutions, many independent runs, the share solved and the cost printed.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "common/cli/message_options.h"
#include "master/domains/problem.h"

namespace ribo {

class TrialsCommand {
 public:
  // Adds the command `name` to `app`; `problem` makes the problem its runs solve.
  TrialsCommand(CLI::App& app, const std::string& name, const std::string& description,
                std::function<Problem()> problem);

  bool parsed() const { return command_->parsed(); }
  // Runs the trials and prints their summary. REQUIRES: parsed().
  int Run() const;

 private:
  CLI::App* command_;
  std::string name_;
  std::function<Problem()> problem_;
  std::uint32_t runs_ = 100;
  std::uint64_t seed_ = 1;
  std::uint32_t generations_ = 500;
  std::unique_ptr<MessageOptions> neat_;
};

}  // namespace ribo
