// SPDX-License-Identifier: MIT
#include "runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "tilth/experiments/experiments.hpp"

namespace tilth::calibration::campaign {
namespace ex = tilth::experiments;
namespace {

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ex::ParameterSet to_set(const Settings& parameters) {
  ex::ParameterSet set;
  for (const auto& [key, value] : parameters) set.assign(key + "=" + value);
  return set;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string encode_parameters(const Settings& parameters) {
  std::string text;
  for (const auto& [key, value] : parameters) text += key + "=" + value + "\n";
  return text;
}

Settings decode_parameters(const std::string& text) {
  Settings out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw CampaignError(fmt::format("bad parameter line '{}'", line));
    out.emplace_back(line.substr(0, eq), line.substr(eq + 1));
  }
  return out;
}

std::string run_in_process(const std::string& experiment, const Settings& parameters, std::uint64_t seed, bool progress, int threads) {
  ex::RunOptions options;
  options.progress = progress;
  options.threads = threads;
  const ex::ExperimentResult result = ex::run_experiment(experiment, to_set(parameters), seed, options);
  for (const auto& note : result.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
  ex::ObservableFile file;
  file.source = "simulation";
  file.records.push_back(result.record);
  return ex::format_observable_file(file);
}

// --- child processes ---

ProcessExecutor::ProcessExecutor(int jobs, std::filesystem::path scratch, int threads)
    : jobs_(jobs < 1 ? 1 : jobs), threads_(threads < 1 ? 1 : threads), scratch_(std::move(scratch)) {
  std::filesystem::create_directories(scratch_);
}

std::string ProcessExecutor::describe() const {
  return fmt::format("{} child process{} on this machine, {} DEM thread{} each", jobs_, jobs_ == 1 ? "" : "es", threads_, threads_ == 1 ? "" : "s");
}

void ProcessExecutor::execute(const std::vector<RunRequest>& jobs, const JobEvents& events) {
  struct Child {
    std::size_t job;
    pid_t pid;
    int err_fd;
    std::string err_tail;
    std::string partial;
    std::filesystem::path out;
    double started;
  };
  std::vector<Child> running;
  std::size_t next = 0;
  // /proc/self/exe is this program's own inode: a rebuild of tilth-calibrate while a campaign
  // runs replaces the file, not the runs' code, so one campaign runs one program throughout.
  const std::string self = "/proc/self/exe";
  const std::string name = std::filesystem::read_symlink(self).filename().string();

  const auto launch = [&](std::size_t job) {
    const RunRequest& r = jobs[job];
    const auto out = scratch_ / fmt::format("{}-{}.yaml", r.scene_hash.substr(r.scene_hash.find(':') + 1), r.seed);
    std::vector<std::string> argv_text = {name, "run-one", "--experiment", r.experiment, "--seed", std::to_string(r.seed),
                                          "--out", out.string(), "--threads", std::to_string(threads_)};
    for (const auto& [k, v] : r.parameters) {
      argv_text.emplace_back("--set");
      argv_text.push_back(k + "=" + v);
    }
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw CampaignError("cannot create a pipe for a run");
    events.started(job);
    const pid_t pid = fork();
    if (pid < 0) throw CampaignError("cannot fork a run");
    if (pid == 0) {
      // The child: dies with the campaign, reports progress on the pipe.
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      dup2(fds[1], STDERR_FILENO);
      const int null_fd = open("/dev/null", O_WRONLY);
      if (null_fd >= 0) dup2(null_fd, STDOUT_FILENO);
      execv(self.c_str(), argv.data());
      _exit(127);
    }
    close(fds[1]);
    running.push_back({job, pid, fds[0], {}, {}, out, seconds_now()});
  };

  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < jobs_) launch(next++);
    std::vector<pollfd> fds;
    for (const auto& c : running) fds.push_back({c.err_fd, POLLIN, 0});
    poll(fds.data(), fds.size(), 500);
    for (std::size_t i = 0; i < running.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP))) continue;
      char buffer[4096];
      const ssize_t n = read(running[i].err_fd, buffer, sizeof buffer);
      if (n <= 0) continue;
      Child& c = running[i];
      c.err_tail.append(buffer, static_cast<std::size_t>(n));
      if (c.err_tail.size() > 8192) c.err_tail.erase(0, c.err_tail.size() - 8192);
      c.partial.append(buffer, static_cast<std::size_t>(n));
      // The latest complete line (the reporter ends its lines in \r or \n) is the progress.
      const auto end = c.partial.find_last_of("\r\n");
      if (end != std::string::npos) {
        const std::string complete = c.partial.substr(0, end);
        const auto begin = complete.find_last_of("\r\n");
        const std::string line = begin == std::string::npos ? complete : complete.substr(begin + 1);
        if (!line.empty()) events.progress(c.job, line);
        c.partial.erase(0, end + 1);
      }
    }
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = waitpid(it->pid, &status, WNOHANG);
      if (done == 0) {
        ++it;
        continue;
      }
      // Drain what is left of the child's stderr for the failure message.
      char buffer[4096];
      ssize_t n;
      while ((n = read(it->err_fd, buffer, sizeof buffer)) > 0) it->err_tail.append(buffer, static_cast<std::size_t>(n));
      close(it->err_fd);
      const double wall = seconds_now() - it->started;
      const bool stopped_from_outside = WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM ||
                                                                WTERMSIG(status) == SIGHUP || WTERMSIG(status) == SIGKILL);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && std::filesystem::exists(it->out)) {
        // Recorded before the file goes: a campaign killed between the two keeps the run.
        events.done(it->job, read_text(it->out), wall);
        std::filesystem::remove(it->out);
      } else if (stopped_from_outside) {
        events.interrupted(it->job, fmt::format("killed by signal {} after {:.0f} s", WTERMSIG(status), wall));
      } else {
        std::string why = WIFSIGNALED(status) ? fmt::format("killed by signal {}", WTERMSIG(status))
                                              : fmt::format("exit status {}", WEXITSTATUS(status));
        // The last lines the run wrote say why (progress lines end in \r, errors in \n).
        std::string tail = it->err_tail;
        const auto last_error = tail.rfind("error");
        if (last_error != std::string::npos) tail = tail.substr(tail.rfind('\n', last_error) == std::string::npos ? 0 : tail.rfind('\n', last_error) + 1);
        if (tail.size() > 1200) tail = tail.substr(tail.size() - 1200);
        events.failed(it->job, why + ": " + tail, wall);
      }
      it = running.erase(it);
    }
  }
}

// --- progress ---

ProgressDisplay::ProgressDisplay(bool quiet) : quiet_(quiet), terminal_(isatty(STDERR_FILENO) != 0) {}

void ProgressDisplay::stage(const std::string& name, std::size_t runs, std::size_t reused) {
  stage_ = name;
  stage_runs_ = runs;
  stage_done_ = reused;
  total_done_ += reused;
  message(fmt::format("{}: {} runs ({} from the store)", name, runs, reused));
}

void ProgressDisplay::started(const std::string& label) {
  in_flight_.emplace_back(label, "starting");
  refresh(false);
}

void ProgressDisplay::progress(const std::string& label, const std::string& line) {
  for (auto& [l, p] : in_flight_)
    if (l == label) {
      // The reporter's line is "t = 0.64 / 3.0 s  step ...  ETA 21 s": keep time and ETA.
      const auto step = line.find("  step");
      const auto eta = line.find("ETA");
      p = line.substr(0, step) + (eta != std::string::npos ? "  " + line.substr(eta) : "");
    }
  refresh(false);
}

void ProgressDisplay::finished(const std::string& label, bool ok, double wall_seconds) {
  std::erase_if(in_flight_, [&](const auto& e) { return e.first == label; });
  ++stage_done_;
  ++total_done_;
  if (!quiet_ && !terminal_)
    std::fprintf(stderr, "  %s: %s %s in %.1f s\n", stage_.c_str(), label.c_str(), ok ? "done" : "FAILED", wall_seconds);
  refresh(true);
}

void ProgressDisplay::message(const std::string& text) {
  if (quiet_) return;
  notice(text);
}

void ProgressDisplay::notice(const std::string& text) {
  if (terminal_ && !quiet_) std::fprintf(stderr, "\r\033[K");  // over the progress line, if one is drawn
  std::fprintf(stderr, "%s\n", text.c_str());
}

void ProgressDisplay::refresh(bool force) {
  if (quiet_) return;
  const double now = seconds_now();
  if (!force && now - last_draw_ < (terminal_ ? 1.0 : 20.0)) return;
  if (!terminal_ && force) return;  // a line per finished run is already printed
  last_draw_ = now;
  std::string line = fmt::format("[{} {}/{} | campaign {} runs done]", stage_, stage_done_, stage_runs_, total_done_);
  for (const auto& [label, p] : in_flight_) line += fmt::format("  {}: {}", label, p);
  if (terminal_) {
    if (line.size() > 200) line.resize(200);
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

// --- the runner ---

namespace {

std::string listed(const std::vector<std::string>& lines) {
  std::string all;
  for (const auto& line : lines) all += "\n  " + line;
  return all;
}

}  // namespace

std::vector<ex::ObservableRecord> Runner::run(const std::string& stage, std::vector<RunRequest> requests) {
  std::vector<std::string> failures, interrupted;
  auto records = run_collecting(stage, std::move(requests), failures, interrupted, false);
  failures.insert(failures.end(), interrupted.begin(), interrupted.end());
  if (!failures.empty())
    throw CampaignError(fmt::format("{}: {} run(s) failed (recorded in {}):{}", stage, failures.size(), store_.file().string(), listed(failures)));
  std::vector<ex::ObservableRecord> out;
  for (auto& r : records) out.push_back(std::move(*r));
  return out;
}

std::vector<std::optional<ex::ObservableRecord>> Runner::run_allowing_failures(const std::string& stage, std::vector<RunRequest> requests,
                                                                              std::vector<std::string>& failures) {
  // A run stopped from outside is no answer about its point: going on without it would give a
  // result that the next run of the command, which redoes it, does not reproduce.
  std::vector<std::string> interrupted;
  auto records = run_collecting(stage, std::move(requests), failures, interrupted, true);
  if (!interrupted.empty())
    throw CampaignError(fmt::format("{}: {} run(s) were stopped from outside (recorded in {}):{}", stage, interrupted.size(),
                                    store_.file().string(), listed(interrupted)));
  return records;
}

std::vector<std::optional<ex::ObservableRecord>> Runner::run_collecting(const std::string& stage, std::vector<RunRequest> requests,
                                                                       std::vector<std::string>& failures, std::vector<std::string>& interrupted,
                                                                       bool keep_failures) {
  std::vector<std::optional<ex::ObservableRecord>> records(requests.size());
  // Failures in the order of the requests, each worded from its stored message, so a failure
  // read back from the store reads as it did when it happened, whatever order runs finished in.
  std::map<std::size_t, std::string> failure_of;
  const auto failure = [&](std::size_t i, const std::string& message) {
    const RunRequest& r = requests[i];
    failure_of[i] = fmt::format("{} ({}, seed {}): {}", r.label, r.experiment, r.seed, message);
  };
  std::vector<RunRequest> pending;
  std::vector<std::size_t> pending_index;
  std::map<std::string, std::size_t> first_of_key;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    RunRequest& r = requests[i];
    r.stage = stage;
    // A point the experiment refuses (two factors that are each valid alone but not together,
    // a path that left the valid region) fails as a run does: it cannot be measured there, and
    // the stage decides (the path ends; the other stages stop naming it after their other runs).
    try {
      r.scene_hash = ex::scene_hash(ex::resolve_parameters(r.experiment, to_set(r.parameters)));
    } catch (const ex::ParameterError& e) {
      failure(i, fmt::format("the experiment refuses these parameters: {}", e.what()));
      continue;
    }
    r.run_key = fmt::format("{}/{}", r.scene_hash, r.seed);
    const auto stored = store_.find(r.run_key);
    if (stored && stored->status == RunStatus::done) {
      records[i] = ex::parse_observable_file(stored->observables, store_.file().string() + ":" + r.run_key).records.at(0);
      ++reused_;
      continue;
    }
    if (keep_failures && stored && stored->status == RunStatus::failed) {
      // A simulation that failed (no observables) fails the same way again: not rerun.
      failure(i, stored->message);
      ++reused_;
      continue;
    }
    store_.enqueue({r.run_key, r.stage, r.label, r.experiment, encode_parameters(r.parameters), r.scene_hash, r.seed,
                    RunStatus::queued, {}, {}, 0, 0.0, {}});
    // The same scene and seed asked for twice in one stage is one simulation.
    if (first_of_key.emplace(r.run_key, i).second) {
      pending.push_back(r);
      pending_index.push_back(i);
    }
  }
  display_.stage(stage, requests.size(), requests.size() - pending.size());
  std::vector<std::string> texts(pending.size());
  JobEvents events;
  events.started = [&](std::size_t job) {
    store_.mark_running(pending[job].run_key);
    display_.started(pending[job].label);
  };
  events.progress = [&](std::size_t job, const std::string& line) { display_.progress(pending[job].label, line); };
  events.done = [&](std::size_t job, const std::string& text, double wall) {
    // Check the file before it counts as done: a run whose output cannot be read is a failure.
    try {
      (void)ex::parse_observable_file(text, pending[job].label);
      store_.mark_done(pending[job].run_key, text, wall);
      texts[job] = text;
      ++simulated_;
      display_.finished(pending[job].label, true, wall);
    } catch (const std::exception& e) {
      store_.mark_failed(pending[job].run_key, e.what(), wall);
      failure(pending_index[job], e.what());
      display_.finished(pending[job].label, false, wall);
    }
  };
  events.failed = [&](std::size_t job, const std::string& message, double wall) {
    store_.mark_failed(pending[job].run_key, message, wall);
    failure(pending_index[job], message);
    display_.finished(pending[job].label, false, wall);
  };
  events.interrupted = [&](std::size_t job, const std::string& message) {
    store_.mark_interrupted(pending[job].run_key);
    interrupted.push_back(fmt::format("{} ({}, seed {}): interrupted, {}; not recorded as failed, the next run of this command redoes it",
                                      pending[job].label, pending[job].experiment, pending[job].seed, message));
    display_.finished(pending[job].label, false, 0.0);
  };
  if (!pending.empty()) executor_.execute(pending, events);
  for (std::size_t j = 0; j < pending.size(); ++j)
    if (!texts[j].empty()) records[pending_index[j]] = ex::parse_observable_file(texts[j], pending[j].label).records.at(0);
  // A repeat of a key takes the first request's record; a stored failure is in no first_of_key.
  for (std::size_t i = 0; i < requests.size(); ++i)
    if (!records[i] && failure_of.count(i) == 0) records[i] = records[first_of_key.at(requests[i].run_key)];
  for (auto& [i, line] : failure_of) failures.push_back(std::move(line));
  return records;
}

}  // namespace tilth::calibration::campaign
