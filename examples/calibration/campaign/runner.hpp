// SPDX-License-Identifier: MIT
#pragma once
// Running a campaign's simulations: each run is a RunRequest (experiment, settings, seed),
// identified by scene hash and seed. The Runner looks every request up in the RunStore,
// runs only what is not done there, in parallel through an Executor (child processes on
// this machine, or MPI ranks), and records each state change as it happens.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "campaign.hpp"
#include "store.hpp"
#include "tilth/experiments/observable_file.hpp"

namespace tilth::calibration::campaign {

struct RunRequest {
  std::string stage;
  std::string label;
  std::string experiment;
  Settings parameters;  // key=value texts, fixed settings and factor values
  std::uint64_t seed = 1;
  std::string scene_hash;  // filled in by Runner (resolves and checks the parameters)
  std::string run_key;     // scene_hash/seed
};

// "key=value" lines: how a request's parameters travel (to a child, a rank, the store).
[[nodiscard]] std::string encode_parameters(const Settings& parameters);
[[nodiscard]] Settings decode_parameters(const std::string& text);

// Runs one request in this process on `threads` DEM threads and returns its observable file as
// YAML (the same for any thread count). Throws what run_experiment throws.
[[nodiscard]] std::string run_in_process(const std::string& experiment, const Settings& parameters, std::uint64_t seed,
                                         bool progress, int threads = 1);

// What an executor reports about one job.
struct JobEvents {
  std::function<void(std::size_t job)> started;
  std::function<void(std::size_t job, const std::string& observables, double wall_seconds)> done;
  std::function<void(std::size_t job, const std::string& message, double wall_seconds)> failed;
  // Stopped from outside (killed by SIGINT, SIGTERM, SIGHUP or SIGKILL, e.g. Ctrl-C or the
  // out-of-memory killer): no result and no failure of the run itself, so redone next time.
  std::function<void(std::size_t job, const std::string& message)> interrupted;
  // The job's latest progress line (simulated time, ETA), for the display.
  std::function<void(std::size_t job, const std::string& line)> progress;
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Runs every job, at most slots() at once; returns when all have ended.
  virtual void execute(const std::vector<RunRequest>& jobs, const JobEvents& events) = 0;
  [[nodiscard]] virtual int slots() const = 0;
  [[nodiscard]] virtual std::string describe() const = 0;
};

// Child processes: fork/exec of `tilth-calibrate run-one`, `jobs` at a time, each on `threads`
// DEM threads. A child dies with its parent (PR_SET_PDEATHSIG), so a killed campaign leaves no
// orphan simulations.
class ProcessExecutor final : public Executor {
 public:
  ProcessExecutor(int jobs, std::filesystem::path scratch, int threads = 1);
  void execute(const std::vector<RunRequest>& jobs, const JobEvents& events) override;
  [[nodiscard]] int slots() const override { return jobs_; }
  [[nodiscard]] std::string describe() const override;

 private:
  int jobs_;
  int threads_;
  std::filesystem::path scratch_;
};

// Prints the campaign's progress on stderr: the stage, runs done of the stage and in all,
// and each run in flight with its simulated time. On a terminal one line is redrawn about
// once a second; otherwise a line per finished run and a summary every 20 s. Quiet silences
// the progress only: notes and warnings (notice) are printed all the same.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(bool quiet);
  void stage(const std::string& name, std::size_t runs, std::size_t reused);
  void started(const std::string& label);
  void progress(const std::string& label, const std::string& line);
  void finished(const std::string& label, bool ok, double wall_seconds);
  void message(const std::string& text);  // progress: not when quiet
  void notice(const std::string& text);   // a note or warning: also when quiet
  void refresh(bool force);

 private:
  bool quiet_;
  bool terminal_;
  std::string stage_;
  std::size_t stage_runs_ = 0;
  std::size_t stage_done_ = 0;
  std::size_t total_done_ = 0;
  std::vector<std::pair<std::string, std::string>> in_flight_;
  double last_draw_ = 0.0;
};

class Runner {
 public:
  Runner(RunStore& store, Executor& executor, ProgressDisplay& display) : store_(store), executor_(executor), display_(display) {}
  // The observables of every request, in order: from the store where done, else simulated.
  // Throws CampaignError when a run fails (naming the run and why).
  std::vector<tilth::experiments::ObservableRecord> run(const std::string& stage, std::vector<RunRequest> requests);
  // The same, but a failed run (now or recorded as failed in the store, then not rerun) leaves
  // an empty record and a line in `failures` (in the order of the requests) instead of
  // throwing; a run stopped from outside (a signal) still throws, as it is redone next time.
  std::vector<std::optional<tilth::experiments::ObservableRecord>> run_allowing_failures(const std::string& stage,
                                                                                        std::vector<RunRequest> requests,
                                                                                        std::vector<std::string>& failures);
  [[nodiscard]] const std::filesystem::path& store_file() const { return store_.file(); }
  [[nodiscard]] std::size_t simulated() const { return simulated_; }
  [[nodiscard]] std::size_t reused() const { return reused_; }

 private:
  std::vector<std::optional<tilth::experiments::ObservableRecord>> run_collecting(const std::string& stage, std::vector<RunRequest> requests,
                                                                                 std::vector<std::string>& failures,
                                                                                 std::vector<std::string>& interrupted, bool keep_failures);
  RunStore& store_;
  Executor& executor_;
  ProgressDisplay& display_;
  std::size_t simulated_ = 0;
  std::size_t reused_ = 0;
};

}  // namespace tilth::calibration::campaign
