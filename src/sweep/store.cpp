// SPDX-License-Identifier: MIT
#include "frictionlab/sweep/store.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "frictionlab/core/error.hpp"
#include "frictionlab/sweep/spec.hpp"
#include "frictionlab/version.hpp"

namespace frictionlab::sweep {

namespace fs = std::filesystem;
namespace {

// A prepared statement, finalized when it goes out of scope.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw std::runtime_error(fmt::format("sqlite: {}: {}", sql, sqlite3_errmsg(db)));
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& text(int i, const std::string& v) {
    check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& integer(int i, long long v) {
    check(sqlite3_bind_int64(s_, i, v));
    return *this;
  }
  Stmt& real(int i, double v) {
    check(std::isfinite(v) ? sqlite3_bind_double(s_, i, v) : sqlite3_bind_null(s_, i));
    return *this;
  }
  bool step() {  // true: a row is ready
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(fmt::format("sqlite: {}", sqlite3_errmsg(db_)));
  }
  void run() {
    step();
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  long long col_int(int i) { return sqlite3_column_int64(s_, i); }
  double col_real(int i) {
    return sqlite3_column_type(s_, i) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN() : sqlite3_column_double(s_, i);
  }
  std::string col_text(int i) {
    const auto* p = sqlite3_column_text(s_, i);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(s_, i))) : "";
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) throw std::runtime_error(fmt::format("sqlite bind: {}", sqlite3_errmsg(db_)));
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

void exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string m = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error(fmt::format("sqlite: {}: {}", sql, m));
  }
}

const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cases(idx INTEGER PRIMARY KEY, seed INTEGER NOT NULL, overrides TEXT NOT NULL,
  status TEXT NOT NULL CHECK(status IN ('ok', 'failed')), message TEXT NOT NULL, wall_s REAL,
  host TEXT NOT NULL, rank INTEGER NOT NULL, finished_utc TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS metrics(idx INTEGER NOT NULL REFERENCES cases(idx), name TEXT NOT NULL, value REAL,
  PRIMARY KEY(idx, name)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS traces(idx INTEGER PRIMARY KEY REFERENCES cases(idx), csv TEXT NOT NULL);
)";

// Checked identifier for the wide view (see store.hpp): plain names only, double-quoted.
std::string ident(const std::string& name) {
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.';
    if (!ok) throw std::logic_error("sweep store: not a plain column name: " + name);
  }
  return "\"" + name + "\"";
}

std::string wide_view_sql(const Store::Meta& meta) {
  const auto keys = nlohmann::json::parse(meta.at("keys"));
  const auto metrics = nlohmann::json::parse(meta.at("metrics"));
  std::string sql = "CREATE VIEW IF NOT EXISTS wide AS SELECT c.idx AS idx, c.seed AS seed, c.status AS status, c.message AS message";
  for (const auto& k : keys) {
    const std::string key = k.get<std::string>();
    // json_extract's path quotes the key, which holds dots: $."a.b.c"
    sql += fmt::format(", json_extract(c.overrides, '$.{}') AS {}", ident(key), ident(key));
  }
  for (const auto& m : metrics) {
    const std::string name = m.get<std::string>();
    sql += fmt::format(", (SELECT value FROM metrics WHERE metrics.idx = c.idx AND metrics.name = '{}') AS {}",
                       ident(name).substr(1, name.size()), ident(name));
  }
  sql += ", c.wall_s AS wall_s, c.host AS host, c.rank AS rank FROM cases c";
  return sql;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

WriterLock::WriterLock(const std::filesystem::path& db) {
  const std::string path = db.string() + ".lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InvalidParameter(fmt::format("{}: cannot create the lock file", path));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw InvalidParameter(fmt::format("{} is being written by another sweep process (pid {}; lock {}): one writer per database",
                                       db.string(), n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "?", path));
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

WriterLock::~WriterLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock; the file stays (removing it would race a new writer)
}

struct Store::Impl {
  sqlite3* db = nullptr;
  ~Impl() {
    if (db) sqlite3_close_v2(db);
  }
};

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

namespace {

std::unique_ptr<Store::Impl> open_db(const std::filesystem::path& path, int flags) {
  auto impl = std::make_unique<Store::Impl>();
  if (sqlite3_open_v2(path.c_str(), &impl->db, flags, nullptr) != SQLITE_OK)
    throw InvalidParameter(fmt::format("{}: cannot open the database: {}", path.string(),
                                       impl->db ? sqlite3_errmsg(impl->db) : "out of memory"));
  sqlite3_busy_timeout(impl->db, 10000);
  return impl;
}

Store::Meta read_meta(sqlite3* db) {
  Store::Meta m;
  Stmt q(db, "SELECT key, value FROM meta");
  while (q.step()) m[q.col_text(0)] = q.col_text(1);
  return m;
}

}  // namespace

Store Store::open_for(const std::filesystem::path& path, const Meta& meta, Journal journal) {
  const bool existed = std::filesystem::exists(path);
  if (existed) {
    Store probe = open_read(path);  // refuses a file that is not a sweep database
    const Meta& old = probe.meta();
    if (old.at("spec_hash") != meta.at("spec_hash"))
      throw InvalidParameter(fmt::format("{} belongs to another sweep (spec {} hash {}, this spec {} hash {}); use another --db",
                                         path.string(), old.count("spec_source") ? old.at("spec_source") : "?",
                                         old.at("spec_hash"), meta.at("spec_source"), meta.at("spec_hash")));
    if (old.at("shard") != meta.at("shard"))
      throw InvalidParameter(fmt::format("{} holds shard {} of this sweep, not {}", path.string(), old.at("shard"),
                                         meta.at("shard")));
  }
  Store s(open_db(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE));
  sqlite3* db = s.impl_->db;
  exec(db, journal == Journal::wal ? "PRAGMA journal_mode=WAL" : "PRAGMA journal_mode=DELETE");
  exec(db, journal == Journal::wal ? "PRAGMA synchronous=NORMAL" : "PRAGMA synchronous=FULL");
  exec(db, "BEGIN IMMEDIATE");
  try {
    exec(db, kSchema);
    Stmt ins(db, "INSERT OR IGNORE INTO meta(key, value) VALUES(?, ?)");
    for (const auto& [k, v] : meta) ins.text(1, k).text(2, v).run();
    exec(db, wide_view_sql(meta).c_str());
    exec(db, "COMMIT");
  } catch (...) {
    exec(db, "ROLLBACK");
    throw;
  }
  s.meta_ = read_meta(db);
  return s;
}

Store Store::open_read(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InvalidParameter(fmt::format("{}: no such database", path.string()));
  Store s(open_db(path, SQLITE_OPEN_READWRITE));  // read-write: a WAL database needs its -shm
  try {
    s.meta_ = read_meta(s.impl_->db);
  } catch (const std::runtime_error& e) {
    throw InvalidParameter(fmt::format("{} is not a sweep database ({})", path.string(), e.what()));
  }
  for (const char* k : {"spec_hash", "shard", "case_count", "keys", "metrics", "spec"})
    if (!s.meta_.count(k)) throw InvalidParameter(fmt::format("{} is not a sweep database (no {} in meta)", path.string(), k));
  return s;
}

std::set<std::size_t> Store::finished() const {
  std::set<std::size_t> done;
  Stmt q(impl_->db, "SELECT idx FROM cases");
  while (q.step()) done.insert(static_cast<std::size_t>(q.col_int(0)));
  return done;
}

namespace {

// A trace file into traces(idx, csv) without holding it in memory: a zeroblob of its size, then
// SQLite's incremental blob I/O, 1 MiB at a time.
void insert_trace_file(sqlite3* db, std::size_t index, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (!in || ec) throw std::runtime_error(fmt::format("sweep: cannot read the trace of case {} ({})", index, file.string()));
  Stmt t(db, "INSERT OR IGNORE INTO traces(idx, csv) VALUES(?, zeroblob(?))");
  t.integer(1, static_cast<long long>(index)).integer(2, static_cast<long long>(size)).run();
  if (sqlite3_changes(db) == 0) return;
  sqlite3_blob* blob = nullptr;
  if (sqlite3_blob_open(db, "main", "traces", "csv", static_cast<sqlite3_int64>(index), 1, &blob) != SQLITE_OK) {
    sqlite3_blob_close(blob);
    throw std::runtime_error(fmt::format("sqlite: trace of case {}: {}", index, sqlite3_errmsg(db)));
  }
  std::vector<char> buffer(std::size_t{1} << 20);
  std::uintmax_t offset = 0;
  while (offset < size) {
    in.read(buffer.data(), static_cast<std::streamsize>(std::min<std::uintmax_t>(buffer.size(), size - offset)));
    const auto n = static_cast<int>(in.gcount());
    if (n <= 0 || sqlite3_blob_write(blob, buffer.data(), n, static_cast<int>(offset)) != SQLITE_OK) {
      const std::string why = n <= 0 ? "the file ended early" : sqlite3_errmsg(db);
      sqlite3_blob_close(blob);
      throw std::runtime_error(fmt::format("sweep: cannot store the trace of case {} ({}): {}", index, file.string(), why));
    }
    offset += static_cast<std::uintmax_t>(n);
  }
  if (sqlite3_blob_close(blob) != SQLITE_OK)
    throw std::runtime_error(fmt::format("sqlite: trace of case {}: {}", index, sqlite3_errmsg(db)));
}

void remove_trace_files(const std::vector<CaseRow>& rows) noexcept {
  for (const auto& r : rows) {
    std::error_code ec;
    if (!r.trace_file.empty()) fs::remove(r.trace_file, ec);
  }
}

}  // namespace

std::size_t Store::insert(const std::vector<CaseRow>& rows) {
  if (rows.empty()) return 0;
  sqlite3* db = impl_->db;
  exec(db, "BEGIN IMMEDIATE");
  std::size_t added = 0;
  try {
    Stmt c(db, "INSERT OR IGNORE INTO cases(idx, seed, overrides, status, message, wall_s, host, rank, finished_utc) "
               "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?)");
    Stmt m(db, "INSERT OR IGNORE INTO metrics(idx, name, value) VALUES(?, ?, ?)");
    Stmt t(db, "INSERT OR IGNORE INTO traces(idx, csv) VALUES(?, ?)");
    const std::string now = utc_now();
    for (const auto& r : rows) {
      c.integer(1, static_cast<long long>(r.index)).integer(2, static_cast<long long>(r.seed)).text(3, r.overrides_json);
      c.text(4, r.ok ? "ok" : "failed").text(5, r.message).real(6, r.wall_s).text(7, r.host).integer(8, r.rank).text(9, now);
      c.run();
      if (sqlite3_changes(db) == 0) continue;  // stored already: keep the first copy whole
      ++added;
      for (const auto& [name, value] : r.metrics) m.integer(1, static_cast<long long>(r.index)).text(2, name).real(3, value).run();
      if (!r.trace_csv.empty()) t.integer(1, static_cast<long long>(r.index)).text(2, r.trace_csv).run();
      if (!r.trace_file.empty()) insert_trace_file(db, r.index, r.trace_file);
    }
    exec(db, "COMMIT");
  } catch (...) {
    exec(db, "ROLLBACK");
    remove_trace_files(rows);
    throw;
  }
  remove_trace_files(rows);  // stored (or stored already): the database holds them now
  return added;
}

std::vector<CaseRow> Store::rows() const {
  std::vector<CaseRow> out;
  Stmt q(impl_->db, "SELECT idx, seed, overrides, status, message, wall_s, host, rank FROM cases ORDER BY idx");
  while (q.step()) {
    CaseRow r;
    r.index = static_cast<std::size_t>(q.col_int(0));
    r.seed = static_cast<std::uint64_t>(q.col_int(1));
    r.overrides_json = q.col_text(2);
    r.ok = q.col_text(3) == "ok";
    r.message = q.col_text(4);
    r.wall_s = q.col_real(5);
    r.host = q.col_text(6);
    r.rank = static_cast<int>(q.col_int(7));
    out.push_back(std::move(r));
  }
  // Metrics in the spec's order.
  const auto names = nlohmann::json::parse(meta_.at("metrics"));
  Stmt m(impl_->db, "SELECT idx, name, value FROM metrics ORDER BY idx");
  std::size_t k = 0;
  std::vector<std::map<std::string, double>> by_case(out.size());
  while (m.step()) {
    const auto idx = static_cast<std::size_t>(m.col_int(0));
    while (k < out.size() && out[k].index < idx) ++k;
    if (k < out.size() && out[k].index == idx) by_case[k][m.col_text(1)] = m.col_real(2);
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (const auto& n : names) {
      const std::string name = n.get<std::string>();
      const auto it = by_case[i].find(name);
      if (it != by_case[i].end()) out[i].metrics.emplace_back(name, it->second);
    }
  return out;
}

std::string Store::trace(std::size_t index) const {
  Stmt q(impl_->db, "SELECT csv FROM traces WHERE idx = ?");
  q.integer(1, static_cast<long long>(index));
  return q.step() ? q.col_text(0) : "";
}

bool Store::integrity_ok() const {
  Stmt q(impl_->db, "PRAGMA integrity_check");
  return q.step() && q.col_text(0) == "ok";
}

Store::Counts Store::counts() const {
  Counts c;
  Stmt q(impl_->db, "SELECT status, count(*) FROM cases GROUP BY status");
  while (q.step()) (q.col_text(0) == "ok" ? c.ok : c.failed) = static_cast<std::size_t>(q.col_int(1));
  return c;
}

Store::Meta meta_for(const Spec& spec, const std::string& shard) {
  Store::Meta m;
  m["spec"] = spec.text;
  m["spec_source"] = spec.source;
  m["spec_hash"] = spec.hash;
  m["canonical"] = spec.canonical.dump();
  m["version"] = std::string(kVersion);
  m["kind"] = spec.kind;
  m["case_count"] = std::to_string(spec.case_count());
  m["keys"] = nlohmann::json(spec.keys()).dump();
  m["metrics"] = nlohmann::json(spec.metrics).dump();
  m["shard"] = shard;
  return m;
}

}  // namespace frictionlab::sweep
