// SPDX-License-Identifier: MIT
#include "store.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <utility>

namespace tilth::calibration::campaign {
namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A prepared statement that finalises itself; bind() by 1-based position.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::filesystem::path& file) : db_(db), file_(file) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& bind(int i, const std::string& v) {
    if (sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK) fail("bind");
    return *this;
  }
  Statement& bind(int i, double v) {
    if (sqlite3_bind_double(stmt_, i, v) != SQLITE_OK) fail("bind");
    return *this;
  }
  Statement& bind(int i, std::int64_t v) {
    if (sqlite3_bind_int64(stmt_, i, v) != SQLITE_OK) fail("bind");
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
  }
  [[nodiscard]] std::string text(int column) const {
    const auto* p = sqlite3_column_text(stmt_, column);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))) : std::string();
  }
  [[nodiscard]] std::int64_t integer(int column) const { return sqlite3_column_int64(stmt_, column); }
  [[nodiscard]] double number(int column) const { return sqlite3_column_double(stmt_, column); }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw StoreError(fmt::format("{}: run store: {} failed: {}", file_.string(), what, sqlite3_errmsg(db_)));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  const std::filesystem::path& file_;
};

RunStatus parse_status(const std::string& s) {
  if (s == "queued") return RunStatus::queued;
  if (s == "running") return RunStatus::running;
  if (s == "done") return RunStatus::done;
  return RunStatus::failed;
}

constexpr const char* columns =
    "run_key, stage, label, experiment, parameters, scene_hash, seed, status, observables, message, attempts, wall_seconds, build";

StoredRun read_row(const Statement& s) {
  StoredRun r;
  r.run_key = s.text(0);
  r.stage = s.text(1);
  r.label = s.text(2);
  r.experiment = s.text(3);
  r.parameters = s.text(4);
  r.scene_hash = s.text(5);
  r.seed = static_cast<std::uint64_t>(s.integer(6));
  r.status = parse_status(s.text(7));
  r.observables = s.text(8);
  r.message = s.text(9);
  r.attempts = static_cast<int>(s.integer(10));
  r.wall_seconds = s.number(11);
  r.build = s.text(12);
  return r;
}

}  // namespace

const char* status_name(RunStatus status) {
  switch (status) {
    case RunStatus::queued: return "queued";
    case RunStatus::running: return "running";
    case RunStatus::done: return "done";
    case RunStatus::failed: return "failed";
  }
  return "failed";
}

RunStore::RunStore(const std::filesystem::path& file, std::string build) : file_(file), build_(std::move(build)) {
  // One process at a time: a second campaign or diagnosis on the same store would requeue the
  // first one's runs in flight and write the same scratch files. The lock goes with the process
  // (a killed campaign leaves none behind).
  const std::filesystem::path lock_file = file.string() + ".lock";
  lock_fd_ = open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw StoreError(fmt::format("{}: cannot open the store's lock: {}", lock_file.string(), std::strerror(errno)));
  if (flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    close(lock_fd_);
    if (why == EWOULDBLOCK)
      throw StoreError(fmt::format("{}: another tilth-calibrate is using this run store (a campaign or diagnosis still running?); "
                                   "wait for it or stop it, then run again",
                                   file.string()));
    throw StoreError(fmt::format("{}: cannot lock the store: {}", lock_file.string(), std::strerror(why)));
  }
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    close(lock_fd_);
    throw StoreError(fmt::format("{}: cannot open the run store: {}", file.string(), why));
  }
  sqlite3_busy_timeout(db_, 10000);
  // The destructor does not run for a constructor that throws: the handle and the lock are let
  // go here (a store that is not a database, or a read-only one, fails below).
  try {
    create_schema();
  } catch (...) {
    sqlite3_close(db_);
    close(lock_fd_);
    throw;
  }
}

void RunStore::create_schema() {
  // WAL: a commit is one append to the log, durable at the commit (synchronous=FULL), and
  // readers (a user looking at the store mid-campaign) never block the writer.
  execute("PRAGMA journal_mode=WAL");
  execute("PRAGMA synchronous=FULL");
  execute(
      "CREATE TABLE IF NOT EXISTS runs ("
      " run_key TEXT PRIMARY KEY, stage TEXT NOT NULL, label TEXT NOT NULL, experiment TEXT NOT NULL,"
      " parameters TEXT NOT NULL, scene_hash TEXT NOT NULL, seed INTEGER NOT NULL,"
      " status TEXT NOT NULL CHECK (status IN ('queued','running','done','failed')),"
      " observables TEXT NOT NULL DEFAULT '', message TEXT NOT NULL DEFAULT '',"
      " attempts INTEGER NOT NULL DEFAULT 0, wall_seconds REAL NOT NULL DEFAULT 0,"
      " queued_at REAL, started_at REAL, finished_at REAL)");
  execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  // Stores made before runs recorded their build gain the column, empty for their runs.
  bool has_build = false;
  {
    Statement info(db_, "PRAGMA table_info(runs)", file_);
    while (info.step()) has_build = has_build || info.text(1) == "build";
  }
  if (!has_build) execute("ALTER TABLE runs ADD COLUMN build TEXT NOT NULL DEFAULT ''");
}

void RunStore::claim_campaign(const std::string& name) {
  Statement s(db_, "SELECT value FROM meta WHERE key = 'campaign'", file_);
  if (s.step()) {
    const std::string owner = s.text(0);
    if (owner != name)
      throw StoreError(fmt::format("{}: this store holds the runs of campaign '{}', not '{}'; give the campaign another --out "
                                   "(or, to reuse its runs on purpose, a copy of the store)",
                                   file_.string(), owner, name));
    return;
  }
  Statement insert(db_, "INSERT INTO meta (key, value) VALUES ('campaign', ?)", file_);
  insert.bind(1, name);
  insert.step();
}

RunStore::~RunStore() {
  sqlite3_close(db_);
  close(lock_fd_);
}

// The write-ahead log folded into the database after each finished run: a campaign is stopped
// by a kill, never closed, and its runs would otherwise live only in runs.sqlite-wal until
// SQLite's automatic checkpoint (1000 pages, dozens of runs), so a copy or commit of
// runs.sqlite alone would lack them. Best effort: a reader holding the log only delays it.
void RunStore::checkpoint() const { sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr); }

void RunStore::execute(const std::string& sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string why = error ? error : "unknown error";
    sqlite3_free(error);
    throw StoreError(fmt::format("{}: run store: {}: {}", file_.string(), sql.substr(0, 40), why));
  }
}

std::optional<StoredRun> RunStore::find(const std::string& run_key) const {
  Statement s(db_, fmt::format("SELECT {} FROM runs WHERE run_key = ?", columns), file_);
  s.bind(1, run_key);
  if (!s.step()) return std::nullopt;
  return read_row(s);
}

// Each statement below runs in SQLite's implicit transaction: one state change, one commit.
void RunStore::enqueue(const StoredRun& run) {
  Statement s(db_,
              "INSERT OR IGNORE INTO runs (run_key, stage, label, experiment, parameters, scene_hash, seed, status, queued_at)"
              " VALUES (?, ?, ?, ?, ?, ?, ?, 'queued', ?)",
              file_);
  s.bind(1, run.run_key).bind(2, run.stage).bind(3, run.label).bind(4, run.experiment).bind(5, run.parameters);
  s.bind(6, run.scene_hash).bind(7, static_cast<std::int64_t>(run.seed)).bind(8, now_seconds());
  s.step();
}

void RunStore::mark_running(const std::string& run_key) {
  Statement s(db_, "UPDATE runs SET status = 'running', attempts = attempts + 1, started_at = ? WHERE run_key = ?", file_);
  s.bind(1, now_seconds()).bind(2, run_key);
  s.step();
}

void RunStore::mark_done(const std::string& run_key, const std::string& observables, double wall_seconds) {
  Statement s(db_,
              "UPDATE runs SET status = 'done', observables = ?, message = '', wall_seconds = ?, finished_at = ?, build = ?"
              " WHERE run_key = ?",
              file_);
  s.bind(1, observables).bind(2, wall_seconds).bind(3, now_seconds()).bind(4, build_).bind(5, run_key);
  s.step();
  checkpoint();
}

void RunStore::mark_failed(const std::string& run_key, const std::string& message, double wall_seconds) {
  // Never over a finished run: its observables stay.
  Statement s(db_,
              "UPDATE runs SET status = 'failed', message = ?, wall_seconds = ?, finished_at = ?, build = ? WHERE run_key = ? AND status != 'done'",
              file_);
  s.bind(1, message).bind(2, wall_seconds).bind(3, now_seconds()).bind(4, build_).bind(5, run_key);
  s.step();
  checkpoint();
}

void RunStore::mark_interrupted(const std::string& run_key) {
  Statement s(db_, "UPDATE runs SET status = 'queued' WHERE run_key = ? AND status = 'running'", file_);
  s.bind(1, run_key);
  s.step();
}

int RunStore::requeue_interrupted() {
  Statement s(db_, "UPDATE runs SET status = 'queued' WHERE status = 'running'", file_);
  s.step();
  return sqlite3_changes(db_);
}

int RunStore::requeue_failed() {
  Statement s(db_, "UPDATE runs SET status = 'queued', message = '' WHERE status = 'failed'", file_);
  s.step();
  return sqlite3_changes(db_);
}

std::vector<StoredRun> RunStore::all() const {
  Statement s(db_, fmt::format("SELECT {} FROM runs ORDER BY rowid", columns), file_);
  std::vector<StoredRun> runs;
  while (s.step()) runs.push_back(read_row(s));
  return runs;
}

}  // namespace tilth::calibration::campaign
