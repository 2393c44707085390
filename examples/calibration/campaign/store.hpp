// SPDX-License-Identifier: MIT
#pragma once
// The campaign's run store: one SQLite database (WAL journal) with one row per simulation,
// keyed by scene hash and seed. Every state change (queued -> running -> done | failed) is
// one transaction, so a campaign killed at any moment finds each run either finished (with
// its observables) or not, never half-written. A run found "running" on opening was in
// flight when the campaign died and is redone. One process uses a store at a time (a lock
// file beside it, runs.sqlite.lock, held while the store is open).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;

namespace tilth::calibration::campaign {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class RunStatus { queued, running, done, failed };
[[nodiscard]] const char* status_name(RunStatus status);

struct StoredRun {
  std::string run_key;      // scene_hash/seed
  std::string stage;        // "screening", "steepest", ...
  std::string label;        // "screening run 3", ...
  std::string experiment;
  std::string parameters;   // the requested settings, "key=value" lines
  std::string scene_hash;
  std::uint64_t seed = 0;
  RunStatus status = RunStatus::queued;
  std::string observables;  // the run's observable file (YAML), when done
  std::string message;      // why it failed
  int attempts = 0;         // times it was started
  double wall_seconds = 0.0;
  // The program that finished it (done or failed): tilth's version, git commit, compiler and
  // build type; empty for runs stored before stores recorded it.
  std::string build;
};

// This program's build as its stores record it: "tilth VERSION, COMPILER VERSION, BUILD_TYPE, git
// DESCRIBE" (build_id.cmake writes it at every build).
[[nodiscard]] const char* program_build();

class RunStore {
 public:
  // `build` is written beside every run this store records as done or failed (StoredRun::build).
  explicit RunStore(const std::filesystem::path& file, std::string build = {});
  ~RunStore();
  RunStore(const RunStore&) = delete;
  RunStore& operator=(const RunStore&) = delete;

  [[nodiscard]] std::optional<StoredRun> find(const std::string& run_key) const;
  // The campaign whose runs the store holds: recorded by its first `run`, and a campaign of
  // another name is refused (StoreError), e.g. the small embedded one run into a folder of the
  // paper-scale one. Stores older than this record have none and take the first name given.
  void claim_campaign(const std::string& name);
  // Records a run as queued unless it is already known (then nothing changes).
  void enqueue(const StoredRun& run);
  void mark_running(const std::string& run_key);  // attempts + 1
  void mark_done(const std::string& run_key, const std::string& observables, double wall_seconds);
  void mark_failed(const std::string& run_key, const std::string& message, double wall_seconds);
  // A run stopped from outside (its process killed by a signal): queued again, to be redone.
  void mark_interrupted(const std::string& run_key);
  // Runs left "running" by a campaign that died: back to queued. Returns how many.
  int requeue_interrupted();
  // Runs stored as failed: back to queued, to be simulated again (`run --retry-failed`, for a
  // failure that was not the run's own, e.g. a full disk). Returns how many.
  int requeue_failed();
  [[nodiscard]] std::vector<StoredRun> all() const;
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }

 private:
  void create_schema();
  void execute(const std::string& sql) const;
  void checkpoint() const;
  std::filesystem::path file_;
  std::string build_;
  sqlite3* db_ = nullptr;
  int lock_fd_ = -1;  // flock held for the store's lifetime
};

}  // namespace tilth::calibration::campaign
