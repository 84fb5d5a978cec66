// Files of a sweep directory.
#include "master/sweep/sweep_dir.h"

#include <fcntl.h>
#include <google/protobuf/text_format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/util/number_text.h"

namespace ribo {

namespace fs = std::filesystem;
namespace pb = ::ribo::v1;

namespace {

std::string Errno(const std::string& what, const std::string& path) {
  return path + ": " + what + ": " + std::strerror(errno);
}

std::string CheckpointPath(const std::string& dir, std::uint32_t run) {
  char name[32];
  std::snprintf(name, sizeof(name), "run-%04u.pb", run);
  return dir + "/state/" + name;
}

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Failure(Errno("cannot create", tmp));
  std::size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      return Failure(Errno("write failed", tmp));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    return Failure(Errno("fsync failed", tmp));
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) return Failure(Errno("rename failed", path));
  const std::string parent = fs::path(path).parent_path().string();
  const int dir = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return Status::Ok();
}

Result<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open file"};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Result<SweepDir> SweepDir::Create(const std::string& dir, const std::string& sweep_text) {
  std::error_code error;
  if (Holds(dir)) {
    return Error{dir + ": already holds a sweep; use `ribo-master resume " + dir +
                 "`, or `run --resume-if-exists`"};
  }
  fs::create_directories(dir + "/state", error);
  if (error) return Failure(dir + ": cannot create: " + error.message());
  fs::create_directories(dir + "/runs", error);
  if (error) return Failure(dir + "/runs: cannot create: " + error.message());
  if (Status written = WriteFileAtomically(dir + "/state/model",
                                           std::to_string(pb::MODEL_VERSION_CURRENT) + "\n");
      !written) {
    return written.failure();
  }
  if (Status written = WriteFileAtomically(dir + "/sweep.txtpb", sweep_text); !written) {
    return written.failure();
  }
  return SweepDir(dir);
}

bool SweepDir::Holds(const std::string& dir) { return fs::exists(dir + "/sweep.txtpb"); }

Result<std::uint32_t> SweepDir::Model() const {
  // The models before the record (1 and 2) share their defaults; 2 stands for both.
  constexpr std::uint32_t kBeforeTheRecord = 2;
  const std::string path = dir_ + "/state/model";
  if (!fs::exists(path)) return kBeforeTheRecord;
  Result<std::string> text = ReadFile(path);
  if (!text) return text.failure();
  unsigned model = 0;
  char tail = 0;
  if (std::sscanf(text->c_str(), "%u%c", &model, &tail) != 2 || tail != '\n' || model == 0) {
    return Error{path + ": not a model version (a number and a newline)"};
  }
  if (model > static_cast<unsigned>(pb::MODEL_VERSION_CURRENT)) {
    return Error{dir_ + " was begun under model " + std::to_string(model) +
                 ", which this build (model " + std::to_string(pb::MODEL_VERSION_CURRENT) +
                 ") does not compute: use a newer build"};
  }
  return static_cast<std::uint32_t>(model);
}

Result<SweepDir> SweepDir::Open(const std::string& dir) {
  if (!Holds(dir)) return Error{dir + ": not a sweep directory (no sweep.txtpb)"};
  // A sweep file alone (copied there, say) is not a sweep's output: `run` makes state/ with it.
  if (!fs::is_directory(dir + "/state")) {
    return Error{dir + ": not a sweep's output directory (a sweep.txtpb but no state/); " +
                 "`ribo-master run FILE --out DIR` starts a sweep"};
  }
  return SweepDir(dir);
}

Result<std::string> SweepDir::SweepText() const { return ReadFile(dir_ + "/sweep.txtpb"); }

Result<std::uint64_t> SweepDir::LockAndBumpEpoch() {
  const std::string lock_path = dir_ + "/state/lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Failure(Errno("cannot open", lock_path));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = {};
    const ssize_t n = ::pread(fd, holder, sizeof(holder) - 1, 0);
    ::close(fd);
    // The directory asked for is taken: bad input, like one that already holds a sweep.
    return Error{dir_ + ": another master is running this sweep" +
                 (n > 0 ? std::string(" (pid ") + holder + ")" : std::string())};
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    ::close(fd);
    return Failure(Errno("cannot write", lock_path));
  }
  lock_fd_ = std::shared_ptr<int>(new int(fd), [](const int* p) {
    ::close(*p);
    delete p;
  });

  std::uint64_t epoch = 0;
  if (Result<std::string> text = ReadFile(dir_ + "/state/epoch"); text) {
    epoch = std::strtoull(text->c_str(), nullptr, 10);
  }
  ++epoch;
  if (Status written = WriteFileAtomically(dir_ + "/state/epoch", std::to_string(epoch) + "\n");
      !written) {
    return written.failure();
  }
  return epoch;
}

Result<std::map<std::uint32_t, pb::RunCheckpoint>> SweepDir::LoadCheckpoints() const {
  std::map<std::uint32_t, pb::RunCheckpoint> checkpoints;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir_ + "/state", error)) {
    const std::string name = entry.path().filename().string();
    unsigned run = 0;
    char tail[8] = {};
    if (std::sscanf(name.c_str(), "run-%u.%2s", &run, tail) != 2 || std::string(tail) != "pb" ||
        name.size() != std::strlen("run-0000.pb")) {
      continue;
    }
    Result<std::string> bytes = ReadFile(entry.path().string());
    if (!bytes) return bytes.failure();
    pb::RunCheckpoint checkpoint;
    if (!checkpoint.ParseFromString(*bytes))
      return Error{entry.path().string() + ": not a run checkpoint"};
    checkpoints.emplace(run, std::move(checkpoint));
  }
  if (error) return Failure(dir_ + "/state: " + error.message());
  return checkpoints;
}

Status SweepDir::RecordMaster(std::uint64_t epoch, const std::string& version) const {
  std::string text;
  for (const std::string& line : Masters()) text += line + "\n";
  return WriteFileAtomically(dir_ + "/state/masters",
                             text + std::to_string(epoch) + " " + version + "\n");
}

std::vector<std::string> SweepDir::Masters() const {
  std::vector<std::string> lines;
  Result<std::string> text = ReadFile(dir_ + "/state/masters");
  if (!text) return lines;
  std::istringstream in(*text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

Result<SweepOnDisk> ReadSweepDir(const std::string& dir) {
  Result<SweepDir> opened = SweepDir::Open(dir);
  if (!opened) return opened.failure();
  Result<std::string> text = opened->SweepText();
  if (!text) return text.failure();
  Result<std::uint32_t> model = opened->Model();
  if (!model) return model.failure();
  Result<SweepPlan> plan = ParseSweep(*text, opened->path() + "/sweep.txtpb", *model);
  if (!plan) return plan.failure();
  Result<std::map<std::uint32_t, pb::RunCheckpoint>> checkpoints = opened->LoadCheckpoints();
  if (!checkpoints) return checkpoints.failure();
  return SweepOnDisk{std::move(opened).value(), std::move(plan).value(),
                     std::move(checkpoints).value()};
}

pb::SweepProvenance Provenance(const SweepDir& dir, const SweepPlan& plan) {
  pb::SweepProvenance out;
  out.set_name(plan.name);
  out.set_dir(dir.path());
  out.set_sweep_id(plan.sweep_id);
  out.set_base_seed(plan.base_seed);
  out.set_generations(plan.generations);
  if (Result<std::uint32_t> model = dir.Model(); model) out.set_model_version(*model);
  for (const std::string& line : dir.Masters()) out.add_masters(line);
  return out;
}

std::string RunCsv(const pb::RunCheckpoint& checkpoint) {
  // The search modes beyond the paper add their archive's columns; the paper's has none.
  const pb::Search search = checkpoint.neat().config().search();
  // Each row names its run (treatment, index, seed), so that concatenated CSVs stay apart.
  std::string csv =
      "treatment,run,seed,generation,evaluations,best_fitness,mean_fitness,species,"
      "fold_collision_share,best_hidden_nodes,best_connections,best_segments";
  if (search == pb::NOVELTY) csv += ",archive_size";
  if (search == pb::MAP_ELITES) csv += ",archive_size,coverage,qd_score";
  csv += "\n";
  const std::string run = checkpoint.treatment() + "," + std::to_string(checkpoint.run()) + "," +
                          std::to_string(checkpoint.seed()) + ",";
  for (const pb::GenerationRecord& r : checkpoint.generations()) {
    csv += run + std::to_string(r.generation()) + "," + std::to_string(r.evaluations()) + "," +
           RoundTrip(r.best_fitness()) + "," + RoundTrip(r.mean_fitness()) + "," +
           std::to_string(r.species()) + "," + RoundTrip(r.fold_collision_share()) + "," +
           std::to_string(r.best_hidden_nodes()) + "," + std::to_string(r.best_connections()) +
           "," + std::to_string(r.best_segments());
    if (search != pb::OBJECTIVE) csv += "," + std::to_string(r.archive_size());
    if (search == pb::MAP_ELITES)
      csv += "," + RoundTrip(r.coverage()) + "," + RoundTrip(r.qd_score());
    csv += "\n";
  }
  return csv;
}

Status SweepDir::WriteGeneration(const SweepPlan& plan, std::uint32_t run,
                                 const pb::RunCheckpoint& checkpoint) const {
  if (Status ok = WriteFileAtomically(CheckpointPath(dir_, run), checkpoint.SerializeAsString());
      !ok) {
    return ok;
  }
  const RunId id = plan.runs[run];
  const std::string base = dir_ + "/runs/" + RunName(plan, id);
  std::error_code error;
  fs::create_directories(fs::path(base).parent_path(), error);
  if (error) return Failure(base + ": cannot create its directory: " + error.message());
  if (Status ok = WriteFileAtomically(base + ".csv", RunCsv(checkpoint)); !ok) return ok;
  if (!checkpoint.has_best_genome()) return Status::Ok();
  std::string genome;
  google::protobuf::TextFormat::PrintToString(checkpoint.best_genome(), &genome);
  const std::string header = "# Best genome of " + RunName(plan, id) + ": fitness " +
                             RoundTrip(checkpoint.best_fitness()) + ", " +
                             std::to_string(checkpoint.best_segments()) + " segments, " +
                             std::to_string(checkpoint.best_motors()) + " motors\n# folds " +
                             checkpoint.best_fold_pattern() + "\n";
  return WriteFileAtomically(base + ".best.txtpb", header + genome);
}

Status SweepDir::WriteSummary(const SweepPlan& plan,
                              const std::vector<std::optional<double>>& final_best) const {
  std::string csv =
      "treatment,segments,motor_spacing,collisions,runs,runs_finished,mean_best_fitness,sd_best_"
      "fitness,base_seed\n";
  for (const SummaryRow& row : SummaryRows(plan, final_best)) {
    const TreatmentPlan& treatment = *row.treatment;
    const std::string segments =
        treatment.layout.variable ? std::to_string(treatment.layout.variable->min_segments) + "-" +
                                        std::to_string(treatment.layout.variable->max_segments)
                                  : std::to_string(treatment.layout.segments);
    csv += treatment.name + "," + segments + "," + std::to_string(treatment.layout.motor_spacing) +
           "," + (treatment.layout.collisions == CollisionMode::kOn ? "on" : "off") + "," +
           std::to_string(treatment.runs) + "," + std::to_string(row.runs_finished) + "," +
           RoundTrip(row.mean) + "," + RoundTrip(row.sd) + "," + std::to_string(plan.base_seed) +
           "\n";
  }
  return WriteFileAtomically(dir_ + "/summary.csv", csv);
}

Status SweepDir::WriteEndpoint(const std::string& endpoint) const {
  return WriteFileAtomically(dir_ + "/endpoint", endpoint + "\n");
}

Result<std::string> SweepDir::ReadEndpoint() const {
  Result<std::string> text = ReadFile(dir_ + "/endpoint");
  if (!text) return text;
  std::string endpoint = *text;
  while (!endpoint.empty() && (endpoint.back() == '\n' || endpoint.back() == ' '))
    endpoint.pop_back();
  return endpoint;
}

}  // namespace ribo
