// SweepDir: a sweep's output directory. Results are written atomically (write, fsync, rename),
// so a master killed at any moment leaves every file either old or new, never torn.
//
//   DIR/sweep.txtpb                      the sweep file, as given
//   DIR/summary.csv                      per treatment: runs, mean and sd of final best fitness
//   DIR/runs/TREATMENT/run-NN.csv        one row per generation
//   DIR/runs/TREATMENT/run-NN.best.txtpb the best genome of the run
//   DIR/endpoint                         where the master listens (for workers started elsewhere)
//   DIR/state/run-NNNN.pb                checkpoints (ribo.v1.RunCheckpoint), by run index
//   DIR/state/epoch, DIR/state/lock      the master's incarnation; one master at a time
//   DIR/state/masters                    a line per master started: its epoch and version
//   DIR/state/model                      the model version the sweep was begun under
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/util/result.h"
#include "master/sweep/sweep_plan.h"
#include "master/sweep/sweep_summary.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

// Writes `contents` to `path` atomically: a temporary file beside it, fsync, rename, fsync of
// the directory.
Status WriteFileAtomically(const std::string& path, const std::string& contents);
Result<std::string> ReadFile(const std::string& path);

class SweepDir {
 public:
  // Creates DIR with the sweep file in it; fails when DIR already holds a sweep.
  static Result<SweepDir> Create(const std::string& dir, const std::string& sweep_text);
  // Opens an existing sweep directory.
  static Result<SweepDir> Open(const std::string& dir);
  // Whether dir holds a sweep (its sweep.txtpb).
  static bool Holds(const std::string& dir);

  const std::string& path() const { return dir_; }
  Result<std::string> SweepText() const;
  // The model version the sweep was begun under, which gives its file's unset fields their
  // meaning (ParseSweep). A sweep made before the record is of model 2: every earlier model had
  // its defaults. Fails for a model this build does not compute.
  Result<std::uint32_t> Model() const;

  // Takes the directory's lock for the life of this process; fails naming the holder when
  // another master has it. Also counts up and returns the master's epoch.
  Result<std::uint64_t> LockAndBumpEpoch();

  Result<std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>> LoadCheckpoints() const;

  // Adds "EPOCH VERSION" to DIR/state/masters: which builds worked on the sweep (provenance;
  // no result file depends on it).
  Status RecordMaster(std::uint64_t epoch, const std::string& version) const;
  // Its lines, oldest first; none for a sweep made before it was kept.
  std::vector<std::string> Masters() const;

  // The checkpoint, then the run's CSV and best genome.
  Status WriteGeneration(const SweepPlan& plan, std::uint32_t run,
                         const ::ribo::v1::RunCheckpoint& checkpoint) const;
  // `final_best` holds, by run index, the final best fitness of each finished run.
  Status WriteSummary(const SweepPlan& plan,
                      const std::vector<std::optional<double>>& final_best) const;
  Status WriteEndpoint(const std::string& endpoint) const;
  Result<std::string> ReadEndpoint() const;

 private:
  explicit SweepDir(std::string dir) : dir_(std::move(dir)) {}
  std::string dir_;
  std::shared_ptr<int> lock_fd_;  // Held open while locked; closing releases the lock.
};

// A sweep directory read as it stands, without its lock: for readers beside a running master
// (`ribo-master report`, `ribo-master status`).
struct SweepOnDisk {
  SweepDir dir;
  SweepPlan plan;  // Of DIR/sweep.txtpb.
  std::map<std::uint32_t, ::ribo::v1::RunCheckpoint> checkpoints;
};
Result<SweepOnDisk> ReadSweepDir(const std::string& dir);

// The sweep's name, directory, id, base seed, generations and the masters that worked on it.
::ribo::v1::SweepProvenance Provenance(const SweepDir& dir, const SweepPlan& plan);

// The CSV of a run's generation records, header included.
std::string RunCsv(const ::ribo::v1::RunCheckpoint& checkpoint);

}  // namespace ribo
