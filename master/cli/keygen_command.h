// `ribo-master keygen`: writes a CURVE key pair for a master or a worker.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace ribo {

class KeygenCommand {
 public:
  explicit KeygenCommand(CLI::App& app);
  bool parsed() const { return command_->parsed(); }
  // Writes PREFIX.key and PREFIX.pub and prints the public key. REQUIRES: parsed().
  int Run() const;

 private:
  CLI::App* command_ = nullptr;
  std::string prefix_;
  bool force_ = false;
};

}  // namespace ribo
