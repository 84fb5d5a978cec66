// `ribo-master report`: options, progress on stderr, the page's path on stdout.
#include "master/cli/report_command.h"

#include <iostream>

#include "common/cli/exit_status.h"
#include "common/cli/progress_bar.h"
#include "common/cli/version.h"
#include "master/cluster/local_workers.h"

namespace ribo {

ReportCommand::ReportCommand(CLI::App& app) {
  command_ = app.add_subcommand(
      "report",
      "Write DIR/report/index.html: figures, t-tests, robots and a replay of a sweep; or, with "
      "several sweeps and --out, one report of them all");
  command_->add_option("dir", options_.sweep_dirs, "The sweep's output directory, or several")
      ->required();
  command_->add_option("--out", options_.out_dir,
                       "Where to write the report (default: DIR/report; needed for several "
                       "sweeps, whose treatments it names SWEEP/TREATMENT)");
  command_->add_option("--replay-every", options_.replay_every, "Record every n-th step")
      ->capture_default_str()
      ->check(CLI::Range(1u, 1500u));
  command_->add_flag("--no-replay", no_replay_, "Leave out the replay and the 3D viewer");
  command_->add_option("--claims", options_.claims_file,
                       "A claims file (ribo.v1.Claims) to check against the sweep (default: the "
                       "paper's, claims/ribosomal-robots.txtpb beside ribo-master)");
  command_->add_flag("--no-claims", no_claims_, "Check no claims")->excludes("--claims");
  command_->add_flag("--videos", options_.videos,
                     "Also render a video of every run's best robot (videos/*.mp4) and a GIF "
                     "thumbnail in the gallery; needs ffmpeg");
  command_->add_option("--worker-binary", options_.worker_binary,
                       "The ribo-worker for the replay (default: beside ribo-master)");
}

int ReportCommand::Run() {
  if (options_.sweep_dirs.size() > 1 && options_.out_dir.empty()) {
    return ReportError("ribo-master report",
                       Error{"a report of " + std::to_string(options_.sweep_dirs.size()) +
                             " sweeps needs --out DIR (it belongs to none of them)"});
  }
  options_.replay = !no_replay_;
  options_.version = VersionLine("ribo-master");
  if (options_.worker_binary.empty()) options_.worker_binary = DefaultWorkerBinary();
  options_.viewer_script = DefaultViewerScript();
  if (no_claims_) {
    options_.claims_file.clear();
  } else if (options_.claims_file.empty()) {
    options_.claims_file = DefaultClaimsFile();
    options_.claims_name = kDefaultClaimsName;
  }
  options_.progress = [](const std::string& line) { std::cerr << "report: " << line << "\n"; };
  ProgressBar videos("report: videos", stderr);
  options_.video_progress = [&videos](std::size_t done, std::size_t total) {
    videos.Update(done, total);
  };
  const Result<std::string> page = WriteReport(options_);
  if (!page) return ReportError("ribo-master report", page.failure());
  std::cout << *page << "\n";
  return kExitDone;
}

}  // namespace ribo
