#include "emaphm/workflow/campaign_store.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "emaphm/core/error.h"

namespace emaphm::workflow {

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE campaign(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE runs(
  id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, failure_mode TEXT NOT NULL,
  level INTEGER NOT NULL, severity REAL NOT NULL, envelope TEXT NOT NULL,
  envelope_index INTEGER NOT NULL, replicate INTEGER NOT NULL, seed TEXT NOT NULL,
  parameters TEXT NOT NULL, status TEXT NOT NULL, message TEXT NOT NULL,
  wall_s REAL, simulate_s REAL, diagnose_s REAL, onset_s REAL, expected_output TEXT NOT NULL,
  truth_severity REAL, simulated_s REAL, detected INTEGER NOT NULL, detection_delay_s REAL,
  isolated_output TEXT NOT NULL, isolated_correct INTEGER NOT NULL, isolation_delay_s REAL,
  estimated_severity REAL, estimated_sigma REAL, false_alarms INTEGER NOT NULL,
  fault_free_s REAL NOT NULL);
CREATE TABLE detections(
  run_id INTEGER NOT NULL REFERENCES runs(id), seq INTEGER NOT NULL, output TEXT NOT NULL,
  first_exceed_s REAL, confirmed_s REAL, cleared_s REAL, confidence REAL, severity REAL,
  severity_sigma REAL, PRIMARY KEY(run_id, seq));
)sql";

[[noreturn]] void Fail(sqlite3* db, const std::string& what) {
  throw std::runtime_error(fmt::format("campaign store: {}: {}", what, sqlite3_errmsg(db)));
}

void Exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err != nullptr ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error(fmt::format("campaign store: {}", msg));
  }
}

// A prepared statement with 1-based binds and 0-based column reads.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) Fail(db, sql);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& Bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& Bind(int i, double v) {
    if (std::isfinite(v)) {
      sqlite3_bind_double(s_, i, v);
    } else {
      sqlite3_bind_null(s_, i);
    }
    return *this;
  }
  Stmt& BindInt(int i, int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  bool Step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) Fail(db_, "step");
    return false;
  }
  void Run() {
    (void)Step();
    sqlite3_reset(s_);
  }
  [[nodiscard]] int64_t Int(int c) const { return sqlite3_column_int64(s_, c); }
  [[nodiscard]] double Real(int c) const {
    return sqlite3_column_type(s_, c) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(s_, c);
  }
  [[nodiscard]] std::string Text(int c) const {
    const auto* p = sqlite3_column_text(s_, c);
    return p == nullptr ? "" : reinterpret_cast<const char*>(p);
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

sqlite3* OpenDb(const std::string& path, int flags) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close_v2(db);
    throw InputError(fmt::format("{}: cannot open campaign store: {}", path, msg));
  }
  sqlite3_busy_timeout(db, 5000);
  return db;
}

std::string MetaOf(sqlite3* db, const std::string& key) {
  Stmt s(db, "SELECT value FROM campaign WHERE key = ?");
  s.Bind(1, key);
  return s.Step() ? s.Text(0) : "";
}

// Closes `db` and throws when it holds no campaign table (not a store, or one still being
// created by another process). The statement is finalized before the close: sqlite3_close on a
// connection with a live statement fails with SQLITE_BUSY and leaks the connection.
void CheckIsStore(sqlite3* db, const std::string& path) {
  bool ok = false;
  try {
    Stmt s(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'campaign'");
    ok = s.Step() && s.Int(0) == 1;
  } catch (const std::runtime_error&) {
    ok = false;  // "file is not a database" surfaces when the statement is prepared
  }
  if (!ok) {
    sqlite3_close_v2(db);
    throw InputError(fmt::format("{}: not a campaign store", path));
  }
}

}  // namespace

CampaignStore::CampaignStore(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
CampaignStore::CampaignStore(CampaignStore&& o) noexcept
    : db_(std::exchange(o.db_, nullptr)), path_(std::move(o.path_)) {}
CampaignStore& CampaignStore::operator=(CampaignStore&& o) noexcept {
  if (this != &o) {
    sqlite3_close_v2(db_);
    db_ = std::exchange(o.db_, nullptr);
    path_ = std::move(o.path_);
  }
  return *this;
}
CampaignStore::~CampaignStore() { sqlite3_close_v2(db_); }

CampaignStore CampaignStore::Create(const std::string& path, const CampaignSpec& spec,
                                    int64_t planned) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    std::error_code ec;
    std::filesystem::remove(path + suffix, ec);
  }
  sqlite3* db = OpenDb(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX);
  CampaignStore store(db, path);
  Exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  Exec(db, "BEGIN");
  Exec(db, kSchema);
  Stmt ins(db, "INSERT INTO campaign(key, value) VALUES (?, ?)");
  nlohmann::json outputs = nlohmann::json::array();
  for (const DiagnosisOutputLink& l : spec.outputs) {
    outputs.push_back({{"output", l.output},
                       {"failure_modes", l.failure_modes},
                       {"algorithm", l.algorithm},
                       {"scale", l.severity.scale},
                       {"offset", l.severity.offset}});
  }
  const std::pair<const char*, std::string> meta[] = {
      {"outputs", outputs.dump()},
      {"spec_text", spec.text},   {"spec_hash", spec.hash},
      {"spec_file", spec.file},   {"name", spec.name},
      {"version", EMAPHM_VERSION}, {"planned_runs", std::to_string(planned)}};
  for (const auto& [k, v] : meta) ins.Bind(1, k).Bind(2, v).Run();
  Exec(db, "COMMIT");
  return store;
}

CampaignStore CampaignStore::OpenForResume(const std::string& path, const CampaignSpec& spec) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(fmt::format("{}: --resume: no such campaign store", path));
  }
  sqlite3* db = OpenDb(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX);
  CheckIsStore(db, path);
  CampaignStore store(db, path);
  const std::string hash = MetaOf(db, "spec_hash");
  if (hash != spec.hash) {
    throw InputError(fmt::format(
        "{}: --resume: the store was written by another campaign spec (hash {}, this spec {}): "
        "run without --resume to start afresh",
        path, hash, spec.hash));
  }
  Exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  return store;
}

CampaignStore CampaignStore::OpenReadOnly(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(fmt::format("{}: no such campaign store", path));
  }
  sqlite3* db = OpenDb(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX);
  CheckIsStore(db, path);
  return CampaignStore(db, path);
}

std::string CampaignStore::Meta(const std::string& key) const { return MetaOf(db_, key); }

std::vector<DiagnosisOutputLink> CampaignStore::Outputs() const {
  std::vector<DiagnosisOutputLink> out;
  const std::string text = Meta("outputs");
  if (text.empty()) return out;
  for (const auto& j : nlohmann::json::parse(text)) {
    DiagnosisOutputLink l;
    l.output = j.at("output").get<std::string>();
    l.failure_modes = j.at("failure_modes").get<std::vector<std::string>>();
    l.algorithm = j.at("algorithm").get<std::string>();
    l.severity = {j.at("scale").get<double>(), j.at("offset").get<double>()};
    out.push_back(std::move(l));
  }
  return out;
}

std::vector<int64_t> CampaignStore::CompletedRuns() const {
  Stmt s(db_, "SELECT id FROM runs ORDER BY id");
  std::vector<int64_t> out;
  while (s.Step()) out.push_back(s.Int(0));
  return out;
}

void CampaignStore::Write(const RunRecord& r) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : r.run.parameters) params[k] = v;
  Exec(db_, "BEGIN");
  try {
    Stmt s(db_,
           "INSERT INTO runs VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
           "?, ?, ?, ?, ?, ?, ?, ?)");
    s.BindInt(1, r.run.id).Bind(2, r.run.name).Bind(3, r.run.failure_mode).BindInt(4, r.run.level);
    s.Bind(5, r.run.severity).Bind(6, r.envelope).BindInt(7, r.run.envelope);
    s.BindInt(8, r.run.replicate).Bind(9, std::to_string(r.run.seed)).Bind(10, params.dump());
    s.Bind(11, std::string(EnumName(r.status))).Bind(12, r.message).Bind(13, r.wall_s);
    s.Bind(14, r.simulate_s).Bind(15, r.diagnose_s).Bind(16, r.onset_s).Bind(17, r.expected_output);
    s.Bind(18, r.truth_severity).Bind(19, r.simulated_s).BindInt(20, r.detected ? 1 : 0);
    s.Bind(21, r.detection_delay_s).Bind(22, r.isolated_output).BindInt(23, r.isolated_correct);
    s.Bind(24, r.isolation_delay_s).Bind(25, r.estimated_severity).Bind(26, r.estimated_sigma);
    s.BindInt(27, r.false_alarms).Bind(28, r.fault_free_s);
    s.Run();
    Stmt d(db_, "INSERT INTO detections VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < r.detections.size(); ++i) {
      const Detection& e = r.detections[i];
      d.BindInt(1, r.run.id).BindInt(2, static_cast<int64_t>(i)).Bind(3, e.output);
      d.Bind(4, e.first_exceed_s).Bind(5, e.confirmed_s).Bind(6, e.cleared_s);
      d.Bind(7, e.confidence).Bind(8, e.severity).Bind(9, e.severity_sigma).Run();
    }
    Exec(db_, "COMMIT");
  } catch (...) {
    Exec(db_, "ROLLBACK");
    throw;
  }
}

std::vector<RunRecord> CampaignStore::ReadRuns() const {
  std::vector<RunRecord> out;
  Stmt s(db_, "SELECT * FROM runs ORDER BY id");
  while (s.Step()) {
    RunRecord r;
    r.run.id = s.Int(0);
    r.run.name = s.Text(1);
    r.run.failure_mode = s.Text(2);
    r.run.level = static_cast<int>(s.Int(3));
    r.run.severity = s.Real(4);
    r.envelope = s.Text(5);
    r.run.envelope = static_cast<int>(s.Int(6));
    r.run.replicate = static_cast<int>(s.Int(7));
    r.run.seed = std::stoull(s.Text(8));
    const nlohmann::json params = nlohmann::json::parse(s.Text(9));
    for (const auto& [k, v] : params.items()) {
      r.run.parameters.emplace_back(k, v.get<double>());
    }
    r.status = ParseEnumName<RunStatus>(s.Text(10)).value_or(RunStatus::kError);
    r.message = s.Text(11);
    r.wall_s = s.Real(12);
    r.simulate_s = s.Real(13);
    r.diagnose_s = s.Real(14);
    r.onset_s = s.Real(15);
    r.expected_output = s.Text(16);
    r.truth_severity = s.Real(17);
    r.simulated_s = s.Real(18);
    r.detected = s.Int(19) != 0;
    r.detection_delay_s = s.Real(20);
    r.isolated_output = s.Text(21);
    r.isolated_correct = s.Int(22) != 0;
    r.isolation_delay_s = s.Real(23);
    r.estimated_severity = s.Real(24);
    r.estimated_sigma = s.Real(25);
    r.false_alarms = static_cast<int>(s.Int(26));
    r.fault_free_s = s.Real(27);
    out.push_back(std::move(r));
  }
  Stmt d(db_, "SELECT * FROM detections ORDER BY run_id, seq");
  std::size_t k = 0;
  while (d.Step()) {
    const int64_t id = d.Int(0);
    while (k < out.size() && out[k].run.id < id) ++k;
    if (k == out.size() || out[k].run.id != id) continue;
    out[k].detections.push_back({d.Text(2), d.Real(3), d.Real(4), d.Real(5), d.Real(6), d.Real(7),
                                 d.Real(8)});
  }
  return out;
}

std::string ResultTablesText(const std::vector<RunRecord>& runs) {
  std::string o;
  for (const RunRecord& r : runs) {
    o += fmt::format("{} {} {} {} {:.17g} {} {} {} {} {} [{}] {:.17g} {} {:.17g} {:.17g} {} {:.17g} "
                     "{} {} {:.17g} {:.17g} {:.17g} {} {:.17g}\n",
                     r.run.id, r.run.name, r.run.failure_mode, r.run.level, r.run.severity,
                     r.envelope, r.run.replicate, r.run.seed, EnumName(r.status), r.message,
                     [&] {
                       std::string p;
                       for (const auto& [k, v] : r.run.parameters) p += fmt::format("{}={:.17g} ", k, v);
                       return p;
                     }(),
                     r.onset_s, r.expected_output, r.truth_severity, r.simulated_s, r.detected,
                     r.detection_delay_s, r.isolated_output, r.isolated_correct,
                     r.isolation_delay_s, r.estimated_severity, r.estimated_sigma, r.false_alarms,
                     r.fault_free_s);
    for (const Detection& d : r.detections) {
      o += fmt::format("  {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", d.output,
                       d.first_exceed_s, d.confirmed_s, d.cleared_s, d.confidence, d.severity,
                       d.severity_sigma);
    }
  }
  return o;
}

}  // namespace emaphm::workflow
