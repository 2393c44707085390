// SPDX-License-Identifier: MIT
// tilth-calibrate run [CAMPAIGN.yaml] --out DIR [--jobs N] [--threads T] [--resume] [--retry-failed] [--stop-after STAGE] [--full]
//                     [--quiet]
// tilth-calibrate run-one --experiment NAME --seed S [--set key=value]... [--threads T] --out FILE
//
// `run` drives a whole campaign (campaign/driver.hpp); without a campaign file it runs the
// embedded paper_small.yaml (--full: paper_full.yaml). Under mpirun with more than one rank,
// rank 0 owns the store and the other ranks run the simulations (campaign/mpi.hpp).
// `run-one` is one simulation in this process, what the campaign's child processes execute.

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include "campaign.hpp"
#include "cli.hpp"
#include "driver.hpp"
#include "mpi_executor.hpp"
#include "runner.hpp"
#include "store.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/errors.hpp"
#include "verbs.hpp"

namespace tilth::calibration::verbs {

namespace {

// Set once the warning below is given, so that the run-one children of `run` (which inherit
// the environment) do not give it again for every run.
constexpr const char* oversubscribed_warned = "TILTH_CALIBRATE_OVERSUBSCRIBED_WARNED";

// More DEM threads at once than the machine has cores: the runs take turns on the cores and
// each goes far slower. Said once, on stderr; the command goes on.
void warn_if_oversubscribed(std::string_view verb, std::string_view what, long long threads_at_once) {
  const unsigned cores = std::thread::hardware_concurrency();  // 0: not known
  if (cores == 0 || threads_at_once <= static_cast<long long>(cores) || std::getenv(oversubscribed_warned)) return;
  fmt::print(stderr, "{}: warning: {} = {} DEM threads at once, more than this machine's {} cores: the runs take turns on them and go far "
                     "slower (give at most {} in all)\n",
             verb, what, threads_at_once, cores, cores);
  ::setenv(oversubscribed_warned, "1", 1);
}

}  // namespace

int run_one(Arguments raw) {
  const cli::Arguments args("run-one", raw,
                            {{"experiment", true, "repose-funnel, rod-drop or slope-friction (required)"},
                             {"seed", true, "random seed (default 1)"},
                             {"out", true, "observable file to write (required)"},
                             {"threads", true, "DEM threads (default 1; the observables do not depend on it)"},
                             {"quiet", false, "no progress line"},
                             {"set", true, "key=value: an experiment setting or parameter", true}});
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate run-one --experiment NAME --seed S [--set key=value]... --out FILE\n{}", args.option_help());
    return 0;
  }
  campaign::Settings settings;
  for (const auto& kv : args.all_values("set")) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw cli::UsageError(fmt::format("run-one: --set '{}' is not key=value", kv));
    settings.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  const std::filesystem::path out = args.required("out");
  const std::string experiment = args.required("experiment");
  const std::uint64_t seed = args.seed("seed", 1);
  const int threads = args.integer("threads", 1, 1, 4096);
  require_writable_file(out);  // before the simulation, not found unwritable after it
  warn_if_oversubscribed("run-one", fmt::format("--threads {}", threads), threads);
  const std::string text = campaign::run_in_process(experiment, settings, seed, !args.flag("quiet"), threads);
  write_text_file(out, text);  // complete or absent (a temporary renamed)
  return 0;
}

int run(Arguments raw) {
  const cli::Arguments args("run", raw,
                            {{"out", true, "output directory: report, figures, tables, the run store (required)"},
                             {"jobs", true, "simulations at once on this machine (default: the number of cores / --threads)"},
                             {"threads", true, "DEM threads of each simulation, here or on each MPI rank (default 1; results do not depend on it)"},
                             {"resume", false, "continue a campaign in DIR (runs in flight when it stopped are redone)"},
                             {"retry-failed", false, "simulate again the runs stored as failed (a failed steepest-ascent step is otherwise final)"},
                             {"stop-after", true, "screening, steepest, box-behnken or optimum"},
                             {"full", false, "without a campaign file: the paper's campaign at paper scale (paper_full.yaml)"},
                             {"quiet", false, "no progress display (notes and warnings are still printed)"}},
                            {1, "at most one campaign file"});
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate run [CAMPAIGN.yaml] --out DIR [--jobs N] [--threads T] [--resume]\n{}", args.option_help());
    return 0;
  }
  const std::filesystem::path out = args.required("out");
  campaign::DriverOptions options;
  options.out = out;
  options.stop_after = args.value("stop-after").value_or("");
  if (!options.stop_after.empty() && options.stop_after != "screening" && options.stop_after != "steepest" &&
      options.stop_after != "box-behnken" && options.stop_after != "optimum")
    throw cli::UsageError(fmt::format("run: --stop-after must be screening, steepest, box-behnken or optimum, not '{}'", options.stop_after));

  const int threads = args.integer("threads", 1, 1, 4096);
  campaign::MpiSession mpi;
  if (mpi.worker()) return mpi.serve(threads);  // ranks > 0 run simulations until rank 0 is done
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = args.integer("jobs", std::max(1, cores / threads), 1, 4096);
  // Under MPI each rank runs one simulation at a time on its own machine: --jobs is not used.
  if (mpi.ranks() <= 1) warn_if_oversubscribed("run", fmt::format("--jobs {} x --threads {}", jobs, threads), static_cast<long long>(jobs) * threads);

  if (!args.positional().empty() && args.flag("full"))
    throw cli::UsageError("run: --full chooses the embedded paper-scale campaign; with a campaign file the file sets the scale");
  const auto store_file = out / "runs.sqlite";
  // A mistyped --out with --resume would start a paper-scale campaign afresh.
  if (args.flag("resume") && !std::filesystem::exists(store_file))
    throw cli::UsageError(fmt::format("run --resume: {} does not exist: nothing to resume (check --out; without --resume a campaign starts afresh)",
                                      store_file.string()));
  if (std::filesystem::exists(store_file) && !args.flag("resume"))
    fmt::print(stderr, "{} exists: its finished runs are reused (use --resume to say so and silence this)\n", store_file.string());
  // A campaign file is checked whole before --out is made (a bad one leaves no folder behind);
  // the embedded campaign is written into it first.
  std::optional<campaign::Campaign> given;
  if (!args.positional().empty()) given = campaign::load_campaign(args.positional()[0]);
  make_output_folder(out);
  const std::filesystem::path file = given ? std::filesystem::path(args.positional()[0])
                                           : campaign::write_embedded_campaign(out / "campaign", args.flag("full"));
  const campaign::Campaign c = given ? std::move(*given) : campaign::load_campaign(file);  // every check before any simulation
  // Also with --quiet, which silences the progress only: a note is about the inputs.
  for (const auto& note : c.input_notes) fmt::print(stderr, "note: {}\n", note);

  campaign::RunStore store(store_file, campaign::program_build());
  store.claim_campaign(c.name);
  const int interrupted = store.requeue_interrupted();
  const int retried = args.flag("retry-failed") ? store.requeue_failed() : 0;
  campaign::ProgressDisplay display(args.flag("quiet"));
  if (interrupted > 0) display.message(fmt::format("{} run(s) were in flight when the campaign stopped; they are redone", interrupted));
  if (retried > 0) display.message(fmt::format("{} run(s) stored as failed are simulated again (--retry-failed)", retried));
  std::unique_ptr<campaign::Executor> executor = mpi.ranks() > 1 ? mpi.executor()
                                                                 : std::make_unique<campaign::ProcessExecutor>(jobs, out / "scratch", threads);
  display.message(fmt::format("campaign {} ({}): {}", c.name, file.string(), executor->describe()));
  campaign::Runner runner(store, *executor, display);
  const auto start = std::chrono::steady_clock::now();
  const auto report = campaign::run_campaign(c, runner, display, options);
  mpi.finish();
  // Timings live beside the report, not in it: the report is the same however the runs went.
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : store.all())
    rows.push_back({r.stage, r.label, r.experiment, std::to_string(r.seed), r.scene_hash, campaign::status_name(r.status),
                    std::to_string(r.attempts), format_number(r.wall_seconds)});
  write_csv(out / "runs.csv", {"stage", "label", "experiment", "seed", "scene_hash", "status", "attempts", "wall_seconds"}, rows);
  display.message(fmt::format("done in {:.1f} s: {} simulated, {} from the store; {}",
                              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), runner.simulated(),
                              runner.reused(), report.string()));
  return 0;
}

}  // namespace tilth::calibration::verbs
