// The report's files: numbers, figures through gnuplot, the replay through ribo-worker, the page.
#include "master/report/write_report.h"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "common/ops/child_process.h"
#include "common/proto/convert.h"
#include "common/proto/message_io.h"
#include "common/util/beside_executable.h"
#include "common/util/number_text.h"
#include "master/report/claims.h"
#include "master/report/figures.h"
#include "master/report/joined_sweeps.h"
#include "master/report/physics_checks.h"
#include "master/report/report_data.h"
#include "master/report/report_page.h"
#include "master/sweep/sweep_dir.h"
#include "master/sweep/sweep_plan.h"

namespace ribo {
namespace {

namespace fs = std::filesystem;
namespace pb = ::ribo::v1;

// Runs argv in directory cwd and waits for it, its output into `log`. Relative paths in the
// tool's name and the log are the caller's, so they are made absolute before the child changes
// directory.
Status RunTool(std::vector<std::string> argv, const std::string& cwd,
               const std::string& relative_log) {
  if (argv[0].find('/') != std::string::npos) argv[0] = std::filesystem::absolute(argv[0]);
  const std::string log = std::filesystem::absolute(relative_log);
  ChildSpec tool;
  tool.argv = argv;
  tool.directory = cwd;
  tool.output = log;
  Result<pid_t> pid = StartChild(tool);
  if (!pid) return pid.failure();
  const int exit_status = WaitChild(*pid);
  if (exit_status == kCannotRun)
    return Failure(argv[0] + ": not found (is it installed? deploy/local/setup.sh installs it)");
  if (exit_status != 0) {
    const Result<std::string> output = ReadFile(log);
    std::string tail = output ? *output : "";
    if (tail.size() > 600) tail = tail.substr(tail.size() - 600);
    return Failure(argv[0] + " failed; see " + log + ": " + tail);
  }
  return Status::Ok();
}

// A setting as written ("0.05"), not to the last bit.
std::string ShortNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

std::string OptionalCsv(bool has, double v) { return has ? RoundTrip(v) : ""; }

// Fields joined by commas, ending the line.
std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + fields[i];
  return line + "\n";
}

std::string Quoted(const std::string& text) { return "\"" + text + "\""; }

// The statistics of one comparison, in the column order of ComparisonColumns.
constexpr char kComparisonColumns[] =
    "difference_of_means,ci_low,ci_high,student_p,welch_p,mann_whitney_u,mann_whitney_p,a12,p,"
    "adjusted_p,margin,equivalence_p,adjusted_equivalence_p";
std::vector<std::string> ComparisonColumns(const pb::ClaimComparisonResult& c) {
  return {RoundTrip(c.difference_of_means()),
          OptionalCsv(c.has_ci_low(), c.ci_low()),
          OptionalCsv(c.has_ci_high(), c.ci_high()),
          OptionalCsv(c.has_student_p(), c.student_p()),
          OptionalCsv(c.has_welch_p(), c.welch_p()),
          OptionalCsv(c.has_mann_whitney_u(), c.mann_whitney_u()),
          OptionalCsv(c.has_mann_whitney_p(), c.mann_whitney_p()),
          OptionalCsv(c.has_a12(), c.a12()),
          OptionalCsv(c.has_p(), c.p()),
          OptionalCsv(c.has_adjusted_p(), c.adjusted_p()),
          OptionalCsv(c.has_margin(), c.margin()),
          OptionalCsv(c.has_equivalence_p(), c.equivalence_p()),
          OptionalCsv(c.has_adjusted_equivalence_p(), c.adjusted_equivalence_p())};
}
constexpr std::size_t kComparisonColumnCount = 13;

// claims.csv: a row per claim and test at the final budget; claims-budget.csv: the same at
// every generation. A share claim's p and adjusted p share the comparisons' columns.
std::pair<std::string, std::string> ClaimTables(const pb::ClaimsReport& claims) {
  std::string final_rows =
      std::string(
          "claim,verdict,generation,claim_test,level,family_size,test,first,second,"
          "first_mean,first_sd,first_runs,second_mean,second_sd,second_runs,") +
      kComparisonColumns + ",count,total,share,opposite_p,adjusted_opposite_p,test_verdict,note\n";
  std::string budget = std::string("claim,generation,verdict,family_size,test,") +
                       kComparisonColumns + ",opposite_p,adjusted_opposite_p,test_verdict\n";
  // A share check's p columns, at the positions of the comparisons'.
  const auto share_columns = [](const pb::ClaimCheck& check) {
    std::vector<std::string> row(kComparisonColumnCount);
    row[8] = OptionalCsv(check.has_p(), check.p());
    row[9] = OptionalCsv(check.has_adjusted_p(), check.adjusted_p());
    return row;
  };
  const auto append = [](std::vector<std::string>* row, const std::vector<std::string>& more) {
    row->insert(row->end(), more.begin(), more.end());
  };
  for (const pb::ClaimResult& claim : claims.claims()) {
    std::map<std::string, const pb::ClaimTreatmentResult*> treatments;
    for (const pb::ClaimTreatmentResult& t : claim.treatments()) treatments[t.id()] = &t;
    const pb::ClaimCheck& last = claim.final();
    const bool checked = !claim.treatments().empty();
    const std::vector<std::string> head = {claim.id(),
                                           VerdictName(last.verdict()),
                                           checked ? std::to_string(last.generation()) : "",
                                           pb::ClaimTest_Name(claim.test()),
                                           ShortNumber(claim.level()),
                                           checked ? std::to_string(last.family_size()) : ""};
    // Mean, sd and runs of a claim treatment (empty when the sweep lacks it).
    const auto summary = [&](const std::string& id) -> std::vector<std::string> {
      const auto it = treatments.find(id);
      if (it == treatments.end()) return {"", "", ""};
      const pb::SampleSummary& s = it->second->final_best();
      return {RoundTrip(s.mean()), RoundTrip(s.sd()), std::to_string(s.n())};
    };
    std::string missing;
    for (const std::string& m : claim.missing()) missing += (missing.empty() ? "" : "; ") + m;
    if (last.comparisons().empty()) {
      std::vector<std::string> row = head;
      row.emplace_back(checked ? "share" : "");
      row.resize(row.size() + 8);  // first .. second_runs.
      append(&row,
             checked ? share_columns(last) : std::vector<std::string>(kComparisonColumnCount));
      if (checked) {
        append(&row,
               {std::to_string(last.count()), std::to_string(last.total()), RoundTrip(last.share()),
                OptionalCsv(last.has_opposite_p(), last.opposite_p()),
                OptionalCsv(last.has_adjusted_opposite_p(), last.adjusted_opposite_p())});
      } else {
        row.resize(row.size() + 5);
      }
      row.push_back(VerdictName(last.verdict()));
      row.push_back(Quoted(missing));
      final_rows += CsvLine(row);
    }
    for (const pb::ClaimComparisonResult& c : last.comparisons()) {
      std::vector<std::string> row = head;
      append(&row, {Quoted(DescribeComparison(c)), c.first(), c.second()});
      append(&row, summary(c.first()));
      append(&row, summary(c.second()));
      append(&row, ComparisonColumns(c));
      row.resize(row.size() + 5);  // count .. adjusted_opposite_p.
      row.push_back(ComparisonVerdictName(c));
      row.push_back(Quoted(c.untestable()));
      final_rows += CsvLine(row);
    }
    for (const pb::ClaimCheck& check : claim.budget()) {
      const std::vector<std::string> at = {claim.id(), std::to_string(check.generation()),
                                           VerdictName(check.verdict()),
                                           std::to_string(check.family_size())};
      if (check.comparisons().empty()) {
        std::vector<std::string> row = at;
        row.emplace_back("share");
        append(&row, share_columns(check));
        append(&row, {OptionalCsv(check.has_opposite_p(), check.opposite_p()),
                      OptionalCsv(check.has_adjusted_opposite_p(), check.adjusted_opposite_p()),
                      VerdictName(check.verdict())});
        budget += CsvLine(row);
      }
      for (const pb::ClaimComparisonResult& c : check.comparisons()) {
        std::vector<std::string> row = at;
        row.push_back(Quoted(DescribeComparison(c)));
        append(&row, ComparisonColumns(c));
        append(&row, {"", "", ComparisonVerdictName(c)});
        budget += CsvLine(row);
      }
    }
  }
  return {final_rows, budget};
}

Status WriteTables(const pb::Report& report, const std::string& out) {
  std::string final_best =
      "treatment,ribbon,motors,runs,mean,sd,min,max,runs_never_viable,first_viable_generations\n";
  std::string curves = "treatment,generation,evaluations,mean,sd,min,max\n";
  std::string lengths = "treatment,segments,runs\n";
  for (const pb::TreatmentResult& t : report.treatments()) {
    final_best += t.name() + ",\"" + t.ribbon() + "\"," + std::to_string(t.motors()) + "," +
                  std::to_string(t.final_best().n()) + "," + RoundTrip(t.final_best().mean()) +
                  "," + RoundTrip(t.final_best().sd()) + "," + RoundTrip(t.final_best().min()) +
                  "," + RoundTrip(t.final_best().max()) + ",";
    std::string first_viable;
    int never = 0;
    for (const pb::RunResult& run : t.runs()) {
      if (!run.has_first_viable_generation()) {
        ++never;
        continue;
      }
      first_viable +=
          (first_viable.empty() ? "" : " ") + std::to_string(run.first_viable_generation());
    }
    final_best += std::to_string(never) + "," + first_viable + "\n";
    for (int g = 0; g < t.curve().mean_size(); ++g) {
      curves += t.name() + "," + std::to_string(g) + "," + RoundTrip(t.curve().evaluations(g)) +
                "," + RoundTrip(t.curve().mean(g)) + "," + RoundTrip(t.curve().sd(g)) + "," +
                RoundTrip(t.curve().min(g)) + "," + RoundTrip(t.curve().max(g)) + "\n";
    }
    for (const pb::LengthCount& l : t.lengths()) {
      lengths +=
          t.name() + "," + std::to_string(l.segments()) + "," + std::to_string(l.runs()) + "\n";
    }
  }
  std::string comparisons =
      "first,second,difference_of_means,student_t,student_df,student_p,welch_t,welch_df,welch_p,"
      "ci_low,ci_high,mann_whitney_u,mann_whitney_p,a12\n";
  for (const pb::Comparison& c : report.comparisons()) {
    comparisons += c.first() + "," + c.second() + "," + RoundTrip(c.difference_of_means());
    if (c.testable()) {
      for (double v :
           {c.student_t(), c.student_df(), c.student_p(), c.welch_t(), c.welch_df(), c.welch_p()}) {
        comparisons += "," + RoundTrip(v);
      }
    } else {
      comparisons += ",,,,,,";
    }
    comparisons += "," + OptionalCsv(c.has_ci_low(), c.ci_low()) + "," +
                   OptionalCsv(c.has_ci_high(), c.ci_high()) + "," +
                   OptionalCsv(c.has_mann_whitney_u(), c.mann_whitney_u()) + "," +
                   OptionalCsv(c.has_mann_whitney_p(), c.mann_whitney_p()) + "," +
                   OptionalCsv(c.has_a12(), c.a12());
    comparisons += "\n";
  }
  std::vector<std::pair<std::string, std::string>> files = {
      {"final-best.csv", final_best},
      {"curves.csv", curves},
      {"comparisons.csv", comparisons},
      {"lengths.csv", lengths},
      {"report.json", ToJsonLine(report) + "\n"}};
  if (report.has_claims()) {
    auto [claims, budget] = ClaimTables(report.claims());
    files.emplace_back("claims.csv", std::move(claims));
    files.emplace_back("claims-budget.csv", std::move(budget));
  }
  for (const auto& [name, text] : files) {
    if (auto written = WriteFileAtomically(out + "/" + name, text); !written) return written;
  }
  return Status::Ok();
}

// Writes each script beside its SVG and renders them all with one gnuplot process.
Status Render(const std::vector<FigureScript>& scripts, const std::string& dir,
              const std::string& gnuplot) {
  std::vector<std::string> argv = {gnuplot};
  for (const FigureScript& s : scripts) {
    if (auto written = WriteFileAtomically(dir + "/" + s.name + ".gp", s.script); !written)
      return written;
    argv.push_back(s.name + ".gp");
  }
  return RunTool(argv, dir, dir + "/gnuplot.log");
}

// The ribbon options of `ribo-worker replay GENOME` for a treatment.
std::vector<std::string> RibbonArguments(const RibbonLayout& layout) {
  std::vector<std::string> argv;
  if (layout.variable) {
    argv.insert(argv.end(), {"--variable", std::to_string(layout.variable->min_segments) + ":" +
                                               std::to_string(layout.variable->max_segments)});
  } else {
    argv.insert(argv.end(), {"--segments", std::to_string(layout.segments)});
  }
  if (layout.folding == FoldingMode::kSelfAvoiding)
    argv.insert(argv.end(), {"--folding", "self-avoiding"});
  return argv;
}

// The ground a treatment walks on, unless it is the plane.
std::optional<Terrain> GroundOf(const SweepPlan& plan, const std::string& treatment) {
  for (const TreatmentPlan& t : plan.treatments) {
    if (t.name != treatment) continue;
    const Result<PhysicsConfig> physics = PhysicsFromProto(t.simulation);
    if (physics && physics->terrain.kind != TerrainKind::kFlat) return Terrain(physics->terrain);
  }
  return std::nullopt;
}

// The command line of `ribo-worker replay` for one run's best robot, with its treatment's
// ribbon and every simulation setting passed as options; the output options are the caller's.
// The robot is its fold pattern, or with the co-evolved controller its genome (written to
// `genome_file`), since a pattern does not say the drives.
Result<std::vector<std::string>> ReplayArguments(
    const ReportOptions& options, const SweepPlan& plan,
    const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints, const pb::Report& report,
    const std::string& treatment_name, std::uint32_t run_index, const std::string& genome_file) {
  const TreatmentPlan* treatment = nullptr;
  for (const TreatmentPlan& t : plan.treatments) {
    if (t.name == treatment_name) treatment = &t;
  }
  const pb::TreatmentResult* result = FindTreatment(report, treatment_name);
  if (!treatment || !result) return Error{"no robot to replay"};
  const pb::RunResult* run = nullptr;
  for (const pb::RunResult& r : result->runs()) {
    if (r.run() == run_index) run = &r;
  }
  if (!run) return Error{"no robot to replay"};
  std::vector<std::string> argv = {options.worker_binary, "replay"};
  if (treatment->controller == Controller::kCppnPhase) {
    const pb::RunCheckpoint* checkpoint = nullptr;
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      const bool same = plan.treatments[plan.runs[i].treatment].name == treatment->name &&
                        plan.runs[i].run == run->run();
      if (same && checkpoints.contains(static_cast<std::uint32_t>(i)))
        checkpoint = &checkpoints.at(static_cast<std::uint32_t>(i));
    }
    if (!checkpoint || !checkpoint->has_best_genome()) return Error{"no genome to replay"};
    std::string genome;
    google::protobuf::TextFormat::PrintToString(checkpoint->best_genome(), &genome);
    const std::string absolute = std::filesystem::absolute(genome_file);
    if (auto written = WriteFileAtomically(absolute, genome); !written) return written.failure();
    argv.push_back(absolute);
    for (std::string& a : RibbonArguments(treatment->layout)) argv.push_back(std::move(a));
  } else {
    argv.insert(argv.end(), {"--folds", run->best_robot().fold_pattern()});
  }
  argv.insert(argv.end(), {"--spacing", std::to_string(treatment->layout.motor_spacing)});
  if (treatment->layout.collisions == CollisionMode::kOff) argv.emplace_back("--no-collisions");
  const auto* reflection = pb::SimulationSpec::GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  reflection->ListFields(treatment->simulation, &fields);
  for (const auto* field : fields) {
    std::string flag = "--" + field->name();
    std::replace(flag.begin(), flag.end(), '_', '-');
    std::string value;
    google::protobuf::TextFormat::PrintFieldValueToString(treatment->simulation, field, -1, &value);
    argv.push_back(flag);
    argv.push_back(value);
  }
  return argv;
}

// `ribo-worker replay` of the sweep's best robot, as JSON for the 3D view.
Result<std::string> RecordReplay(const ReportOptions& options, const SweepPlan& plan,
                                 const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints,
                                 const pb::Report& report, const std::string& out) {
  Result<std::vector<std::string>> argv =
      ReplayArguments(options, plan, checkpoints, report, report.replay_treatment(),
                      report.replay_run(), out + "/replay-genome.txtpb");
  if (!argv) return argv.failure();
  argv->insert(argv->end(), {"--every", std::to_string(options.replay_every), "--out",
                             std::filesystem::absolute(out + "/replay.json")});
  if (auto ran = RunTool(*argv, out, out + "/replay.log"); !ran) return ran.failure();
  return ReadFile(out + "/replay.json");
}

// A video of every run's best robot (videos/NAME.mp4) and a short looping thumbnail of it for
// the gallery (gallery/NAME.gif: the whole walk at three times the speed, from a still camera,
// which keeps the GIF small). Returns the gallery names that have them.
Result<std::set<std::string>> RecordVideos(
    const ReportOptions& options, const SweepPlan& plan,
    const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints, const pb::Report& report,
    const std::string& out) {
  std::vector<std::pair<std::string, std::uint32_t>> robots;
  for (const pb::TreatmentResult& t : report.treatments()) {
    for (const pb::RunResult& run : t.runs()) {
      if (run.has_best_robot()) robots.emplace_back(t.name(), run.run());
    }
  }
  std::set<std::string> done;
  for (const auto& [treatment, run] : robots) {
    const std::string name = GalleryName(treatment, run);
    Result<std::vector<std::string>> argv =
        ReplayArguments(options, plan, checkpoints, report, treatment, run,
                        out + "/videos/" + name + "-genome.txtpb");
    if (!argv) return argv.failure().Within(treatment + " run " + std::to_string(run) + ": ");
    std::vector<std::string> video = *argv;
    video.insert(video.end(),
                 {"--video", std::filesystem::absolute(out + "/videos/" + name + ".mp4")});
    std::vector<std::string> thumbnail = *argv;
    thumbnail.insert(
        thumbnail.end(),
        {"--video", std::filesystem::absolute(out + "/gallery/" + name + ".gif"), "--video-size",
         "240x180", "--video-fps", "10", "--video-speed", "3", "--video-camera", "still"});
    for (const auto& command : {video, thumbnail}) {
      if (auto ran = RunTool(command, out, out + "/videos/video.log"); !ran)
        return ran.failure().Within(treatment + " run " + std::to_string(run) + ": ");
    }
    done.insert(name);
    if (options.video_progress) options.video_progress(done.size(), robots.size());
  }
  return done;
}

}  // namespace

std::string DefaultClaimsFile() {
  return FindBesideExecutable(
             {"claims/ribosomal-robots.txtpb", "../share/ribo/claims/ribosomal-robots.txtpb"})
      .value_or("claims/ribosomal-robots.txtpb beside ribo-master");
}

std::string DefaultViewerScript() {
  return FindBesideExecutable({"report-viewer.js", "../share/ribo/report-viewer.js"})
      .value_or("report-viewer.js beside ribo-master");
}

namespace {

// Every rescore of the sweep (DIR/rescore/NAME.csv with NAME.txtpb beside it): "model" first,
// then in name order. Its treatments are named `prefix` + their name in the report.
Status AddPhysicsChecks(const std::string& sweep_dir, const std::string& prefix,
                        pb::Report* report) {
  const std::string dir = sweep_dir + "/rescore";
  std::error_code error;
  if (!fs::is_directory(dir, error)) return Status::Ok();
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (entry.path().extension() == ".csv") names.push_back(entry.path().stem().string());
  }
  if (error) return Failure(dir + ": " + error.message());
  // The sweep's own model first, then the others by name.
  std::sort(names.begin(), names.end(), [](const std::string& x, const std::string& y) {
    return std::make_pair(x != "model", x) < std::make_pair(y != "model", y);
  });
  for (const std::string& name : names) {
    const std::string csv_path = dir + "/" + name + ".csv";
    Result<std::string> csv = ReadFile(csv_path);
    if (!csv) return csv.failure();
    std::string settings;
    if (Result<std::string> text = ReadFile(dir + "/" + name + ".txtpb"); text) {
      // The settings without the file's comment lines.
      std::istringstream lines(*text);
      for (std::string line; std::getline(lines, line);) {
        if (!line.empty() && line[0] != '#') settings += line + "\n";
      }
    }
    if (Status added = AddPhysicsCheck(name, *csv, csv_path, settings, report, prefix); !added) {
      return added;
    }
  }
  return Status::Ok();
}

}  // namespace

Result<std::string> WriteReport(const ReportOptions& options) {
  const auto say = [&options](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  if (options.sweep_dirs.empty()) return Error{"no sweep to report"};
  std::vector<SweepToJoin> read;
  std::vector<pb::SweepProvenance> provenance;
  for (const std::string& dir : options.sweep_dirs) {
    Result<SweepOnDisk> sweep = ReadSweepDir(dir);
    if (!sweep) return sweep.failure();
    provenance.push_back(Provenance(sweep->dir, sweep->plan));
    read.push_back({dir, std::move(sweep->plan), std::move(sweep->checkpoints)});
  }
  Result<JoinedSweeps> sweeps = JoinSweeps(std::move(read));
  if (!sweeps) return sweeps.failure();
  const SweepPlan& plan = sweeps->plan;
  const auto& checkpoints = sweeps->checkpoints;
  pb::Report report = BuildReport(plan, checkpoints);
  for (pb::SweepProvenance& p : provenance) *report.add_sweeps() = std::move(p);
  if (const std::optional<std::string> progress = InProgress(report)) {
    say("warning: " + *progress + "; the numbers are of the runs so far");
  }
  report.set_written_by(options.version);
  for (std::size_t i = 0; i < options.sweep_dirs.size(); ++i) {
    if (Status added = AddPhysicsChecks(options.sweep_dirs[i], sweeps->prefixes[i], &report);
        !added) {
      return added.failure();
    }
  }
  if (!options.claims_file.empty()) {
    Result<std::string> claims_text = ReadFile(options.claims_file);
    if (!claims_text) return claims_text.failure().Within("--claims: ");
    Result<ClaimsPlan> claims = ParseClaims(*claims_text, options.claims_file);
    if (!claims) return claims.failure();
    *report.mutable_claims() = CheckClaims(*claims, plan, report);
    if (!options.claims_name.empty()) report.mutable_claims()->set_file(options.claims_name);
  }

  const std::string out =
      options.out_dir.empty() ? options.sweep_dirs.front() + "/report" : options.out_dir;
  std::error_code error;
  std::vector<std::string> dirs = {out, out + "/figures", out + "/gallery"};
  if (options.videos) dirs.push_back(out + "/videos");
  for (const std::string& d : dirs) {
    fs::create_directories(d, error);
    if (error) return Failure(d + ": " + error.message());
  }
  if (auto tables = WriteTables(report, out); !tables) return tables.failure();
  say("numbers: " + out + "/report.json and CSV files");

  const std::vector<FigureScript> charts = ChartScripts(report);
  if (auto rendered = Render(charts, out + "/figures", options.gnuplot); !rendered)
    return rendered.failure();
  say("figures: " + std::to_string(charts.size()) + " charts in " + out + "/figures");

  std::vector<FigureScript> robots;
  for (const pb::TreatmentResult& t : report.treatments()) {
    const std::optional<Terrain> ground = GroundOf(plan, t.name());
    for (const pb::RunResult& run : t.runs()) {
      if (!run.has_best_robot()) continue;
      robots.push_back(RobotScript(run.best_robot(), GalleryName(t.name(), run.run()),
                                   t.name() + " run " + std::to_string(run.run()),
                                   run.best_robot().segments(), 320, 260,
                                   ground ? &*ground : nullptr));
    }
  }
  // Each MAP-Elites cell's robot, which its heat map links to.
  for (const pb::TreatmentResult& t : report.treatments()) {
    const std::optional<Terrain> ground = GroundOf(plan, t.name());
    for (const pb::GridCell& cell : t.search().grid()) {
      if (!cell.has_robot()) continue;
      robots.push_back(RobotScript(
          cell.robot(), GridCellName(t.name(), cell.height_bin(), cell.fold_bin()),
          t.name() + " cell " + std::to_string(cell.height_bin()) + "," +
              std::to_string(cell.fold_bin()) + " (run " + std::to_string(cell.run()) + ")",
          cell.robot().segments(), 320, 260, ground ? &*ground : nullptr));
    }
  }
  PageParts parts;
  const pb::TreatmentResult* best = FindTreatment(report, report.replay_treatment());
  if (best) {
    for (const pb::RunResult& run : best->runs()) {
      if (run.run() != report.replay_run()) continue;
      FigureScript folding = FoldingScript(run.best_robot(), "fig9-folding", 5);
      if (auto rendered = Render({folding}, out + "/figures", options.gnuplot); !rendered)
        return rendered.failure();
      parts.folding_image = "figures/fig9-folding.svg";
    }
  }
  if (!robots.empty()) {
    if (auto rendered = Render(robots, out + "/gallery", options.gnuplot); !rendered)
      return rendered.failure();
  }
  say("robots: " + std::to_string(robots.size()) + " drawings in " + out + "/gallery");
  if (options.videos) {
    Result<std::set<std::string>> videos = RecordVideos(options, plan, checkpoints, report, out);
    if (!videos) return videos.failure().Within("videos: ");
    parts.videos = *videos;
    say("videos: " + std::to_string(parts.videos.size()) + " in " + out +
        "/videos, thumbnails in " + out + "/gallery");
  }

  for (const FigureScript& chart : charts) {
    Result<std::string> svg = ReadFile(out + "/figures/" + chart.name + ".svg");
    if (!svg) return svg.failure();
    parts.chart_svgs[chart.name] = *svg;
    parts.chart_titles[chart.name] = chart.title;
  }
  if (options.replay && best) {
    Result<std::string> trajectory = RecordReplay(options, plan, checkpoints, report, out);
    if (!trajectory) return trajectory.failure().Within("replay: ");
    parts.trajectory_json = *trajectory;
    Result<std::string> viewer = ReadFile(options.viewer_script);
    if (!viewer) {
      return Error{options.viewer_script +
                   ": the 3D viewer script is missing (the build makes it with npm; see README)"};
    }
    parts.viewer_script = *viewer;
    say("replay: " + report.replay_treatment() + " run " + std::to_string(report.replay_run()) +
        " recorded in " + out + "/replay.json");
  }
  const std::string page = out + "/index.html";
  if (auto written = WriteFileAtomically(page, RenderPage(report, parts)); !written)
    return written.failure();
  return page;
}

}  // namespace ribo
