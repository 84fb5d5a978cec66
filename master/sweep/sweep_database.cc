// SQLite through its C API: a statement class, the schema, and the rows from plans and
// checkpoints. Every value is bound, never spliced into SQL; column names come from the schema's
// descriptors alone.
#include "master/sweep/sweep_database.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>
#include <sqlite3.h>

#include <algorithm>
#include <exception>
#include <functional>
#include <set>
#include <utility>

#include "common/net/envelope.h"
#include "master/neat/neat_proto.h"
#include "master/sweep/sweep_dir.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// One prepared statement; its values are bound in order, from 1.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK) {
      error_ = sqlite3_errmsg(db);
    }
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(std::int64_t v) {
    if (statement_) sqlite3_bind_int64(statement_, ++index_, v);
    return *this;
  }
  Statement& Bind(double v) {
    if (statement_) sqlite3_bind_double(statement_, ++index_, v);
    return *this;
  }
  Statement& Bind(const std::string& v) {
    if (statement_)
      sqlite3_bind_text(statement_, ++index_, v.data(), static_cast<int>(v.size()),
                        SQLITE_TRANSIENT);
    return *this;
  }
  Statement& Null() {
    if (statement_) sqlite3_bind_null(statement_, ++index_);
    return *this;
  }
  template <typename T>
  Statement& Maybe(bool has, T v) {
    return has ? Bind(v) : Null();
  }

  // Runs it to the end; the rows of a query are passed to `row`.
  Status Run(const std::function<void(sqlite3_stmt*)>& row = nullptr) {
    if (!statement_) return Failure("SQLite: " + error_);
    for (;;) {
      const int step = sqlite3_step(statement_);
      if (step == SQLITE_DONE) break;
      if (step != SQLITE_ROW) return Failure(std::string("SQLite: ") + sqlite3_errmsg(db_));
      if (row) row(statement_);
    }
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
    index_ = 0;
    return Status::Ok();
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* statement_ = nullptr;
  std::string error_;
  int index_ = 0;
};

std::string Quoted(const std::string& name) { return "\"" + name + "\""; }

// A setting as a column: its path ("ribbon.variable.min_segments") and value.
struct Setting {
  std::string column;
  enum class Kind : std::uint8_t { kInteger, kReal, kText, kNull } kind = Kind::kText;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string text;
};

// Every field of `message`, set or at its default, nested messages flattened into their fields:
// the treatment's whole model, column by column. Repeated fields are their text form. The fields
// of a nested message that is absent (a fixed ribbon's `variable`) are NULL: `present` false.
void Flatten(const Message& message, const std::string& prefix, int depth, bool present,
             std::vector<Setting>* out) {
  const Reflection* r = message.GetReflection();
  const google::protobuf::Descriptor* d = message.GetDescriptor();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    Setting s;
    s.column = prefix + f->name();
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated()) {
      if (depth < 4) {
        Flatten(r->GetMessage(message, f), s.column + ".", depth + 1,
                present && r->HasField(message, f), out);
      }
      continue;
    }
    if (!present) {
      s.kind = Setting::Kind::kNull;
      out->push_back(std::move(s));
      continue;
    }
    if (f->is_repeated()) {
      for (int k = 0; k < r->FieldSize(message, f); ++k) {
        std::string value;
        google::protobuf::TextFormat::PrintFieldValueToString(message, f, k, &value);
        s.text += (k ? " " : "") + value;
      }
      out->push_back(std::move(s));
      continue;
    }
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_MESSAGE:  // Handled above.
        continue;
      case FieldDescriptor::CPPTYPE_INT32:
        s.kind = Setting::Kind::kInteger;
        s.integer = r->GetInt32(message, f);
        break;
      case FieldDescriptor::CPPTYPE_INT64:
        s.kind = Setting::Kind::kInteger;
        s.integer = r->GetInt64(message, f);
        break;
      case FieldDescriptor::CPPTYPE_UINT32:
        s.kind = Setting::Kind::kInteger;
        s.integer = r->GetUInt32(message, f);
        break;
      case FieldDescriptor::CPPTYPE_UINT64:
        // SQLite's integers are signed: seeds and the like as decimal text.
        s.text = std::to_string(r->GetUInt64(message, f));
        break;
      case FieldDescriptor::CPPTYPE_DOUBLE:
        s.kind = Setting::Kind::kReal;
        s.real = r->GetDouble(message, f);
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        s.kind = Setting::Kind::kReal;
        s.real = r->GetFloat(message, f);
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        s.kind = Setting::Kind::kInteger;
        s.integer = r->GetBool(message, f) ? 1 : 0;
        break;
      case FieldDescriptor::CPPTYPE_ENUM:
        s.text = r->GetEnum(message, f)->name();
        break;
      case FieldDescriptor::CPPTYPE_STRING:
        s.text = r->GetString(message, f);
        break;
    }
    out->push_back(std::move(s));
  }
}

std::vector<Setting> SettingsOf(const TreatmentPlan& t) {
  std::vector<Setting> settings;
  Flatten(t.ribbon, "ribbon.", 0, true, &settings);
  Flatten(t.simulation, "simulation.", 0, true, &settings);
  Flatten(NeatConfigToProto(t.neat), "neat.", 0, true, &settings);
  return settings;
}

constexpr char kSchema[] = R"sql(
CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS sweep (
  sweep_id TEXT PRIMARY KEY, name TEXT, base_seed TEXT, generations INTEGER,
  ribo_version TEXT, model_version INTEGER, protocol INTEGER, sweep_file TEXT);
CREATE TABLE IF NOT EXISTS master (epoch INTEGER PRIMARY KEY, version TEXT);
CREATE TABLE IF NOT EXISTS run (
  run_index INTEGER PRIMARY KEY, treatment TEXT NOT NULL, run INTEGER NOT NULL, seed TEXT,
  state TEXT NOT NULL, generations_done INTEGER NOT NULL, UNIQUE (treatment, run));
CREATE TABLE IF NOT EXISTS generation (
  treatment TEXT NOT NULL, run INTEGER NOT NULL, generation INTEGER NOT NULL,
  evaluations INTEGER, best_fitness REAL, mean_fitness REAL, species INTEGER,
  fold_collision_share REAL, best_hidden_nodes INTEGER, best_connections INTEGER,
  best_segments INTEGER, archive_size INTEGER, coverage REAL, qd_score REAL,
  cache_lookups INTEGER, cache_hits INTEGER, worker_seconds REAL,
  PRIMARY KEY (treatment, run, generation));
CREATE TABLE IF NOT EXISTS champion (
  treatment TEXT NOT NULL, run INTEGER NOT NULL, fitness REAL, segments INTEGER,
  motors INTEGER, fold_pattern TEXT, genome TEXT, PRIMARY KEY (treatment, run));
CREATE TABLE IF NOT EXISTS summary (
  treatment TEXT PRIMARY KEY, runs INTEGER, runs_finished INTEGER, mean_best_fitness REAL,
  sd_best_fitness REAL);
)sql";

}  // namespace

void SweepDatabase::Closer::operator()(sqlite3* db) const { sqlite3_close(db); }

SweepDatabase::SweepDatabase(std::string path, const SweepPlan& plan)
    : path_(std::move(path)), plan_(&plan) {}
SweepDatabase::SweepDatabase(SweepDatabase&& other) noexcept = default;
SweepDatabase& SweepDatabase::operator=(SweepDatabase&& other) noexcept = default;
SweepDatabase::~SweepDatabase() = default;

Status SweepDatabase::Exec(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &message) == SQLITE_OK)
    return Status::Ok();
  const std::string error = message ? message : "unknown error";
  sqlite3_free(message);
  return Failure(path_ + ": " + error);
}

Status SweepDatabase::CreateSchema() {
  if (Status made = Exec(kSchema); !made) return made;
  std::optional<std::int64_t> version;
  Statement read(db_.get(), "SELECT version FROM schema_version");
  if (Status ran = read.Run([&](sqlite3_stmt* row) { version = sqlite3_column_int64(row, 0); });
      !ran) {
    return ran.failure().Within(path_ + ": ");
  }
  if (!version) {
    return Statement(db_.get(), "INSERT INTO schema_version VALUES (?)")
        .Bind(std::int64_t{kDatabaseSchemaVersion})
        .Run();
  }
  if (*version != kDatabaseSchemaVersion) {
    return Error{path_ + ": a database of schema version " + std::to_string(*version) +
                 "; this build writes version " + std::to_string(kDatabaseSchemaVersion) +
                 " (rebuild it with `ribo-master export DIR --sqlite FILE`)"};
  }
  return Status::Ok();
}

Status SweepDatabase::WriteSweep(const std::string& sweep_text,
                                 const pb::SweepProvenance& provenance) {
  const std::string version = provenance.masters().empty() ? "" : *provenance.masters().rbegin();
  // One row, the sweep file as it is now: an extended sweep (`resume --generations`) has a new
  // file and id, and the same runs. The directory's lock keeps other sweeps out.
  if (Status cleared = Exec("DELETE FROM sweep"); !cleared) return cleared;
  if (Status written =
          Statement(db_.get(), "INSERT OR REPLACE INTO sweep VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
              .Bind(plan_->sweep_id)
              .Bind(plan_->name)
              .Bind(std::to_string(plan_->base_seed))
              .Bind(std::int64_t{plan_->generations})
              .Bind(version.substr(version.find(' ') + 1))
              // The model the sweep is of: the one it was begun under (SweepDir::Model).
              .Bind(std::int64_t{provenance.has_model_version() ? provenance.model_version()
                                                                : kModelVersion})
              .Bind(std::int64_t{kProtocolVersion})
              .Bind(sweep_text)
              .Run();
      !written) {
    return written;
  }
  Statement master(db_.get(), "INSERT OR REPLACE INTO master VALUES (?, ?)");
  for (const std::string& line : provenance.masters()) {
    const std::size_t space = line.find(' ');
    if (space == std::string::npos) continue;
    std::int64_t epoch = 0;
    try {
      epoch = std::stoll(line.substr(0, space));
    } catch (const std::exception&) {
      continue;  // A line of no master.
    }
    if (Status ok = master.Bind(epoch).Bind(line.substr(space + 1)).Run(); !ok) return ok;
  }
  return Status::Ok();
}

// One row a treatment, a column a setting; the columns come from the schema's messages, so a
// database gains a column when a build adds a setting.
Status SweepDatabase::WriteTreatments() {
  std::vector<std::vector<Setting>> rows;
  for (const TreatmentPlan& t : plan_->treatments) rows.push_back(SettingsOf(t));
  if (Status made = Exec("CREATE TABLE IF NOT EXISTS treatment (name TEXT PRIMARY KEY, "
                         "runs INTEGER)");
      !made) {
    return made;
  }
  std::set<std::string> have;
  Statement columns(db_.get(), "SELECT name FROM pragma_table_info('treatment')");
  if (Status ran = columns.Run([&](sqlite3_stmt* row) {
        have.insert(reinterpret_cast<const char*>(sqlite3_column_text(row, 0)));
      });
      !ran) {
    return ran;
  }
  if (rows.empty()) return Status::Ok();
  std::string names = "name, runs";
  std::string marks = "?, ?";
  for (const Setting& s : rows.front()) {
    if (!have.contains(s.column)) {
      if (Status added = Exec("ALTER TABLE treatment ADD COLUMN " + Quoted(s.column)); !added)
        return added;
    }
    names += ", " + Quoted(s.column);
    marks += ", ?";
  }
  Statement insert(db_.get(),
                   "INSERT OR REPLACE INTO treatment (" + names + ") VALUES (" + marks + ")");
  for (std::size_t t = 0; t < rows.size(); ++t) {
    insert.Bind(plan_->treatments[t].name).Bind(std::int64_t{plan_->treatments[t].runs});
    for (const Setting& s : rows[t]) {
      switch (s.kind) {
        case Setting::Kind::kInteger:
          insert.Bind(s.integer);
          break;
        case Setting::Kind::kReal:
          insert.Bind(s.real);
          break;
        case Setting::Kind::kText:
          insert.Bind(s.text);
          break;
        case Setting::Kind::kNull:
          insert.Null();
          break;
      }
    }
    if (Status ok = insert.Run(); !ok) return ok;
  }
  return Status::Ok();
}

Status SweepDatabase::WriteRun(std::uint32_t run, const pb::RunCheckpoint* checkpoint) {
  const RunId& id = plan_->runs[run];
  const TreatmentPlan& t = plan_->treatments[id.treatment];
  const auto done = static_cast<std::int64_t>(
      checkpoint ? std::min<std::size_t>(static_cast<std::size_t>(checkpoint->generations_size()),
                                         plan_->generations)
                 : 0);
  const std::string state = done == 0                                  ? "not started"
                            : done == std::int64_t{plan_->generations} ? "finished"
                                                                       : "running";
  if (Status ok = Statement(db_.get(), "INSERT OR REPLACE INTO run VALUES (?, ?, ?, ?, ?, ?)")
                      .Bind(std::int64_t{run})
                      .Bind(t.name)
                      .Bind(std::int64_t{id.run})
                      .Bind(std::to_string(RunSeed(*plan_, id)))
                      .Bind(state)
                      .Bind(done)
                      .Run();
      !ok) {
    return ok;
  }
  if (!checkpoint || !checkpoint->has_best_genome()) return Status::Ok();
  std::string genome;
  google::protobuf::TextFormat::PrintToString(checkpoint->best_genome(), &genome);
  return Statement(db_.get(), "INSERT OR REPLACE INTO champion VALUES (?, ?, ?, ?, ?, ?, ?)")
      .Bind(t.name)
      .Bind(std::int64_t{id.run})
      .Bind(checkpoint->best_fitness())
      .Bind(std::int64_t{checkpoint->best_segments()})
      .Bind(std::int64_t{checkpoint->best_motors()})
      .Bind(checkpoint->best_fold_pattern())
      .Bind(genome)
      .Run();
}

// Record `index` of the run's checkpoint. `replace`: the master's own write, with its cost; else
// a row from a checkpoint, which keeps a row already there (and the cost it holds).
Status SweepDatabase::WriteRecord(std::uint32_t run, const pb::RunCheckpoint& checkpoint, int index,
                                  const std::optional<GenerationCost>& cost, bool replace) {
  const pb::GenerationRecord& r = checkpoint.generations(index);
  const pb::Search search = checkpoint.neat().config().search();
  const bool archive = search != pb::OBJECTIVE;
  const bool grid = search == pb::MAP_ELITES;
  const RunId& id = plan_->runs[run];
  Statement insert(db_.get(), std::string(replace ? "INSERT OR REPLACE" : "INSERT OR IGNORE") +
                                  " INTO generation VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                                  "?, ?, ?, ?, ?)");
  return insert.Bind(plan_->treatments[id.treatment].name)
      .Bind(std::int64_t{id.run})
      .Bind(std::int64_t{r.generation()})
      .Bind(static_cast<std::int64_t>(r.evaluations()))
      .Bind(r.best_fitness())
      .Bind(r.mean_fitness())
      .Bind(std::int64_t{r.species()})
      .Bind(r.fold_collision_share())
      .Bind(std::int64_t{r.best_hidden_nodes()})
      .Bind(std::int64_t{r.best_connections()})
      .Bind(std::int64_t{r.best_segments()})
      .Maybe(archive, std::int64_t{r.archive_size()})
      .Maybe(grid, r.coverage())
      .Maybe(grid, r.qd_score())
      .Maybe(cost.has_value(), static_cast<std::int64_t>(cost ? cost->cache_lookups : 0))
      .Maybe(cost.has_value(), static_cast<std::int64_t>(cost ? cost->cache_hits : 0))
      .Maybe(cost.has_value(), cost ? cost->worker_seconds : 0.0)
      .Run();
}

Result<SweepDatabase> SweepDatabase::Open(
    const std::string& path, const SweepPlan& plan, const std::string& sweep_text,
    const pb::SweepProvenance& provenance,
    const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints) {
  SweepDatabase db(path, plan);
  sqlite3* handle = nullptr;
  const int opened =
      sqlite3_open_v2(path.c_str(), &handle, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  db.db_.reset(handle);
  if (opened != SQLITE_OK) {
    return Failure(path + ": cannot open: " +
                   (handle ? sqlite3_errmsg(handle) : std::string("out of memory")));
  }
  sqlite3_busy_timeout(handle, 10000);  // A reader's lock is brief.
  // WAL: readers read while the master writes; NORMAL: a power cut may lose the last
  // transactions, which the next start adds again from the checkpoints.
  if (Status ok = db.Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;"); !ok)
    return ok.failure();
  if (Status ok = db.Exec("BEGIN IMMEDIATE"); !ok) return ok.failure();
  Status filled = db.CreateSchema();
  if (filled) filled = db.WriteSweep(sweep_text, provenance);
  if (filled) filled = db.WriteTreatments();
  for (std::uint32_t run = 0; filled && run < plan.runs.size(); ++run) {
    const auto it = checkpoints.find(run);
    const pb::RunCheckpoint* checkpoint = it == checkpoints.end() ? nullptr : &it->second;
    filled = db.WriteRun(run, checkpoint);
    if (!checkpoint) continue;
    const int records =
        std::min(checkpoint->generations_size(), static_cast<int>(plan.generations));
    for (int g = 0; filled && g < records; ++g) {
      filled = db.WriteRecord(run, *checkpoint, g, std::nullopt, false);
    }
  }
  // A summary is of a done sweep; one extended since (`resume --generations`) has none yet.
  if (filled)
    filled = db.Exec(
        "DELETE FROM summary WHERE EXISTS "
        "(SELECT 1 FROM run WHERE state != 'finished')");
  if (!filled) {
    (void)db.Exec("ROLLBACK");
    return filled.failure();
  }
  if (Status ok = db.Exec("COMMIT"); !ok) return ok.failure();
  return db;
}

Status SweepDatabase::WriteGeneration(std::uint32_t run, const pb::RunCheckpoint& checkpoint,
                                      const std::optional<GenerationCost>& cost) {
  if (run >= plan_->runs.size() || checkpoint.generations().empty()) return Status::Ok();
  if (Status ok = Exec("BEGIN IMMEDIATE"); !ok) return ok;
  Status written = WriteRecord(run, checkpoint, checkpoint.generations_size() - 1, cost, true);
  if (written) written = WriteRun(run, &checkpoint);
  if (!written) {
    (void)Exec("ROLLBACK");
    return written;
  }
  return Exec("COMMIT");
}

Status SweepDatabase::WriteSummary(const std::vector<std::optional<double>>& final_best) {
  if (Status ok = Exec("BEGIN IMMEDIATE"); !ok) return ok;
  Statement insert(db_.get(), "INSERT OR REPLACE INTO summary VALUES (?, ?, ?, ?, ?)");
  for (const SummaryRow& row : SummaryRows(*plan_, final_best)) {
    if (Status ok = insert.Bind(row.treatment->name)
                        .Bind(std::int64_t{row.treatment->runs})
                        .Bind(std::int64_t{row.runs_finished})
                        .Bind(row.mean)
                        .Bind(row.sd)
                        .Run();
        !ok) {
      (void)Exec("ROLLBACK");
      return ok;
    }
  }
  return Exec("COMMIT");
}

}  // namespace ribo
