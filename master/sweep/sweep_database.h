// SweepDatabase: a sweep's results in one SQLite file (DIR/results.sqlite), for the tools
// researchers use (pandas, R, the sqlite3 shell). It holds what the run CSVs, summary.csv and the
// best genomes hold, keyed by treatment and run, plus what only the log said (each generation's
// cache hits and worker seconds), and the sweep's provenance. The schema and its version:
// docs/reference/database.md.
//
// It is written from the same records as the files: each generation in one transaction, so a
// reader (the journal is WAL, so it may read while the master writes) sees whole generations.
// It is derived from the checkpoints: opening it for a sweep adds every generation the
// checkpoints hold and the file lacks (a master killed between a checkpoint and its row, or a
// sweep made before the database existed), and a row written twice is written once.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/util/result.h"
#include "master/sweep/sweep_plan.h"
#include "ribo/v1/sweep.pb.h"

struct sqlite3;

namespace ribo {

inline constexpr int kDatabaseSchemaVersion = 1;

// What a generation cost, which no checkpoint keeps (absent in a database rebuilt from them).
struct GenerationCost {
  std::uint64_t cache_lookups = 0;
  std::uint64_t cache_hits = 0;
  double worker_seconds = 0.0;
};

class SweepDatabase {
 public:
  // Opens (creating) the database at `path` for the sweep: its tables, the sweep's row (with its
  // file's text and `provenance`), its treatments' settings and runs, and every generation of
  // `checkpoints` not yet in it. Fails naming the file when it holds a schema of another
  // version.
  static Result<SweepDatabase> Open(
      const std::string& path, const SweepPlan& plan, const std::string& sweep_text,
      const ::ribo::v1::SweepProvenance& provenance,
      const std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>& checkpoints);
  SweepDatabase(SweepDatabase&& other) noexcept;
  SweepDatabase& operator=(SweepDatabase&& other) noexcept;
  ~SweepDatabase();

  // The run's newest generation (its checkpoint's last record), its state and its champion, in
  // one transaction.
  Status WriteGeneration(std::uint32_t run, const ::ribo::v1::RunCheckpoint& checkpoint,
                         const std::optional<GenerationCost>& cost);
  // What summary.csv holds: `final_best` by run index, as SweepDir::WriteSummary takes it.
  Status WriteSummary(const std::vector<std::optional<double>>& final_best);

 private:
  SweepDatabase(std::string path, const SweepPlan& plan);
  Status Exec(const std::string& sql);
  Status CreateSchema();
  Status WriteSweep(const std::string& sweep_text, const ::ribo::v1::SweepProvenance& provenance);
  Status WriteTreatments();
  Status WriteRun(std::uint32_t run, const ::ribo::v1::RunCheckpoint* checkpoint);
  Status WriteRecord(std::uint32_t run, const ::ribo::v1::RunCheckpoint& checkpoint, int index,
                     const std::optional<GenerationCost>& cost, bool replace);

  std::string path_;
  const SweepPlan* plan_;
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  std::unique_ptr<sqlite3, Closer> db_;
};

}  // namespace ribo
