// SPDX-License-Identifier: MIT
// The campaign runner in-process, with an executor that does not simulate: how it treats a
// run whose parameters the experiment refuses.

#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "campaign.hpp"
#include "runner.hpp"
#include "store.hpp"
#include "stored_runs.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tilth::calibration::campaign;

// Reports every job done with the same measured sliding angle, and counts them.
class AnsweringExecutor final : public Executor {
 public:
  void execute(const std::vector<RunRequest>& jobs, const JobEvents& events) override {
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      events.started(j);
      events.done(j,
                  "source: physical\nrecords:\n  - experiment: slope-friction\n    observables:\n"
                  "      sliding_angle: {value: 20.0, sd: null, n: 1, unit: deg}\n",
                  0.0);
      ++executed;
    }
  }
  [[nodiscard]] int slots() const override { return 1; }
  [[nodiscard]] std::string describe() const override { return "answering executor"; }
  std::size_t executed = 0;
};

// A small lump on a 4 cm plate: a lump_diameter over 2 cm is refused by the experiment
// (the plate must be twice the lump each way), though valid as a value on its own.
std::vector<RunRequest> lumps(const std::vector<std::string>& diameters) {
  std::vector<RunRequest> requests;
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    RunRequest r;
    r.label = "lump " + std::to_string(i + 1);
    r.experiment = "slope-friction";
    r.parameters = {{"lump_particles", "20"}, {"particle_radius", "0.002"}, {"plate_width", "0.04"}, {"lump_diameter", diameters[i]}};
    r.seed = 10 + i;
    requests.push_back(r);
  }
  return requests;
}

}  // namespace

TEST_SUITE("runner") {
  TEST_CASE("a run the experiment refuses fails as a run does: named, not stored, the others still run") {
    const fs::path folder = calibration_test::scratch_directory("runner");
    RunStore store(folder / "runs.sqlite");
    AnsweringExecutor executor;
    ProgressDisplay display(true);
    Runner runner(store, executor, display);

    // The stages that go on without a point (the steepest path ends at its first failed step).
    std::vector<std::string> failures;
    const auto records = runner.run_allowing_failures("path", lumps({"0.014", "0.03", "0.016"}), failures);
    REQUIRE(records.size() == 3);
    CHECK(records[0].has_value());
    CHECK_FALSE(records[1].has_value());
    CHECK(records[2].has_value());
    CHECK(executor.executed == 2);
    REQUIRE(failures.size() == 1);
    CHECK_MESSAGE(failures[0].find("lump 2 (slope-friction, seed 11): the experiment refuses these parameters: slope-friction: the plate") == 0,
                  failures[0]);
    CHECK(stored_runs(folder / "runs.sqlite").size() == 2);  // the refused run has no scene, so no row

    // The stages that need every point stop, naming it, after the others ran (from the store now).
    try {
      (void)runner.run("design", lumps({"0.014", "0.021", "0.016"}));
      FAIL("a refused run did not stop the stage");
    } catch (const CampaignError& e) {
      const std::string message = e.what();
      CHECK_MESSAGE(message.find("design: 1 run(s) failed") != std::string::npos, message);
      CHECK_MESSAGE(message.find("lump 2 (slope-friction, seed 11): the experiment refuses these parameters") != std::string::npos, message);
    }
    CHECK(executor.executed == 2);  // the two valid lumps were stored by the first call
    CHECK(runner.reused() == 2);
  }
}
