// WriteReport: DIR/report/ for a sweep's output directory: index.html (one page that opens
// offline), the figures as SVG files with the gnuplot scripts that drew them, the numbers as
// JSON and CSV, and a recorded replay of the sweep's best robot. Reads the sweep; changes nothing
// outside DIR/report, so it also works while the sweep runs. Several sweeps make one report
// (in a directory of its own) with their treatments side by side, as SWEEP/TREATMENT
// (joined_sweeps.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/util/result.h"

namespace ribo {

struct ReportOptions {
  std::vector<std::string> sweep_dirs;  // One or more.
  std::string version;                  // Of the program writing the report, stated on it.
  std::string out_dir;                  // Empty: DIR/report of the one sweep.
  std::string worker_binary;            // ribo-worker, for the replay.
  std::string viewer_script;            // The bundled 3D viewer (report-viewer.js).
  std::string gnuplot = "gnuplot";
  std::string claims_file;         // A ribo.v1.Claims text file to check; empty for none.
  std::string claims_name;         // What the page calls it; empty: claims_file.
  std::uint32_t replay_every = 5;  // Record every n-th step of the replay.
  bool replay = true;
  // A video of every run's best robot (videos/NAME.mp4) and its GIF thumbnail in the gallery,
  // rendered by `ribo-worker replay --video` (which needs ffmpeg).
  bool videos = false;
  std::function<void(std::size_t done, std::size_t total)> video_progress;  // May be empty.
  std::function<void(const std::string&)> progress;  // One line per stage; may be empty.
};

// Returns the path of index.html.
Result<std::string> WriteReport(const ReportOptions& options);

// The paper's claims file beside this executable (claims/ribosomal-robots.txtpb, which the
// build copies from deploy/claims/), or that path in words when there is none.
std::string DefaultClaimsFile();

// The default claims file's name in the repository, which the page gives rather than the copy's.
inline constexpr char kDefaultClaimsName[] = "deploy/claims/ribosomal-robots.txtpb";

// The viewer script beside this executable (or in the build tree's master/), if there is one.
std::string DefaultViewerScript();

}  // namespace ribo
