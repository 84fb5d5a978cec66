// `ribo-worker --connect ENDPOINT`: serve a master (worker/serve/serve.h) with the options of
// the top-level command: credit, leaving with the master, CURVE keys, logging, and the testing
// knobs that make a straggler.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <string>

#include "worker/serve/serve.h"

namespace ribo {

class ServeCommand {
 public:
  // Adds the options to `app` itself: serving is what ribo-worker does without a subcommand.
  explicit ServeCommand(CLI::App& app);

  // Checks the options, loads the keys and serves until `stop` or the master's goodbye; the
  // exit status.
  int Run(const std::atomic<bool>& stop) const;

 private:
  ServeOptions serve_;
  std::string log_level_ = "info";
  std::string curve_secret_;
  std::string master_key_;
  std::string metrics_bind_;
  double health_stale_s_ = 60.0;
  bool wait_for_next_sweep_ = false;
  bool exit_with_master_ = false;  // The default; the flag stays for scripts that pass it.
};

}  // namespace ribo
