// SPDX-License-Identifier: MIT
// The DEM calibration campaign (tilth-calibrate run): a tiny campaign end to end, its reuse
// of stored runs, SIGKILL mid-campaign then --resume, bad-input messages, and a two-rank MPI
// run. The tiny campaign (tests/calibration/data/tiny_campaign.yaml) is about 34 funnel runs
// of 300 spheres; its uninterrupted report is the reference the other suites compare with.

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "stored_runs.hpp"
#include "test_support.hpp"
#include "tilth_calibrate/csv.hpp"

namespace {

namespace fs = std::filesystem;
using tilth::calibration::read_text_file;

const fs::path tiny_campaign = fs::path(TILTH_CAMPAIGN_TEST_DATA) / "tiny_campaign.yaml";
const fs::path work = TILTH_CAMPAIGN_TEST_WORK;

struct Result {
  int status = -1;
  std::string err;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

Result run_command(const std::string& prefix, const std::vector<std::string>& args, const fs::path& log) {
  std::string command = prefix + quote(TILTH_CALIBRATE_EXE);
  for (const auto& a : args) command.append(" ").append(quote(a));
  command.append(" >/dev/null 2>").append(quote(log.string()));
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_text_file(log)};
}

Result calibrate(const std::vector<std::string>& args, const fs::path& log) { return run_command("", args, log); }

// The build recorded beside each run of the store.
std::vector<std::string> stored_builds(const fs::path& store) {
  std::vector<std::string> builds;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(store.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT build FROM runs", -1, &s, nullptr) == SQLITE_OK)
      while (sqlite3_step(s) == SQLITE_ROW) builds.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return builds;
}

int count_status(const std::map<std::string, std::pair<std::string, int>>& runs, const std::string& status) {
  int n = 0;
  for (const auto& [key, r] : runs) n += r.first == status;
  return n;
}

// The processes whose parent is `parent` (from /proc), e.g. a campaign's running simulations.
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    // pid (comm) state ppid ...: the command may hold spaces, so read after its last ')'.
    const auto close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(text.substr(close + 1));
    std::string state;
    pid_t ppid = 0;
    if (rest >> state >> ppid && ppid == parent) children.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return children;
}

// The uninterrupted tiny campaign, run once per build of the program and shared by the suites.
fs::path reference() {
  const fs::path dir = work / "reference";
  const bool fresh = fs::exists(dir / "report.md") && fs::exists(dir / "runs.sqlite") &&
                     fs::last_write_time(dir / "report.md") > fs::last_write_time(TILTH_CALIBRATE_EXE);
  if (!fresh) {
    fs::remove_all(dir);
    fs::create_directories(work);
    const Result r = calibrate({"run", tiny_campaign.string(), "--out", dir.string(), "--jobs", "2", "--quiet"}, work / "reference.log");
    REQUIRE_MESSAGE(r.status == 0, r.err);
  }
  return dir;
}

// A fresh output folder `name` holding a copy of the reference campaign's store.
fs::path with_reference_store(const std::string& name) {
  const fs::path dir = work / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(reference() / "runs.sqlite", dir / "runs.sqlite");
  return dir;
}

void check_same_report(const fs::path& a, const fs::path& b) {
  CHECK(read_text_file(a / "report.md") == read_text_file(b / "report.md"));
  CHECK(read_text_file(a / "report.html") == read_text_file(b / "report.html"));
  for (const char* table : {"screening.csv", "steepest.csv", "box_behnken.csv", "calibrated.csv", "verification.csv"})
    CHECK_MESSAGE(read_text_file(a / "tables" / table) == read_text_file(b / "tables" / table), table);
}

// A campaign file from the tiny one with one line replaced, written next to the data so its
// relative measurement path still resolves.
// Eight factors beyond the tiny campaign's C, E and G (parameters of every experiment), for
// campaigns of many factors.
const std::string eight_more_factors =
    "  - {symbol: A, parameter: soil_restitution, low: 0.2, high: 0.8}\n"
    "  - {symbol: B, parameter: soil_friction, low: 0.3, high: 0.9}\n"
    "  - {symbol: D, parameter: steel_restitution, low: 0.2, high: 0.8}\n"
    "  - {symbol: F, parameter: steel_rolling_friction, low: 0.1, high: 0.3}\n"
    "  - {symbol: H, parameter: soil_density, low: 2000, high: 2600}\n"
    "  - {symbol: J, parameter: soil_shear_modulus, low: 1e7, high: 2e7}\n"
    "  - {symbol: K, parameter: soil_poisson_ratio, low: 0.3, high: 0.4}\n"
    "  - {symbol: L, parameter: steel_poisson_ratio, low: 0.25, high: 0.35}\n";

fs::path variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = read_text_file(tiny_campaign);
  const auto at = text.find(from);
  REQUIRE_MESSAGE(at != std::string::npos, from);
  text.replace(at, from.size(), to);
  const fs::path file = work / "inputs" / (name + ".yaml");
  fs::create_directories(file.parent_path());
  // The measurement path in the tiny campaign is relative to tests/calibration/data.
  const std::string rel = "../../../examples/calibration/campaigns/paper_measurements.yaml";
  if (const auto m = text.find(rel); m != std::string::npos)
    text.replace(m, rel.size(), (fs::path(TILTH_CAMPAIGN_TEST_DATA) / rel).lexically_normal().string());
  tilth::calibration::write_text_file(file, text);
  return file;
}

// "LINE:COLUMN" (1-based) of `value` where it first follows `before` in `file`: where a message
// about the value should point.
std::string position_of(const fs::path& file, const std::string& before, const std::string& value) {
  const std::string text = read_text_file(file);
  const auto found = text.find(before + value);
  REQUIRE_MESSAGE(found != std::string::npos, (before + value));
  const auto at = static_cast<std::ptrdiff_t>(found + before.size());
  const auto line_start = std::find(std::make_reverse_iterator(text.begin() + at), text.rend(), '\n').base();
  return fmt::format("{}:{}", std::count(text.begin(), text.begin() + at, '\n') + 1, text.begin() + at - line_start + 1);
}

// An output folder whose run store is a folder: the campaign stops right after reading its
// inputs (and printing its notes), before anything is simulated.
fs::path blocked_output(const std::string& name) {
  const fs::path out = work / "bad" / name;
  fs::remove_all(out);
  fs::create_directories(out / "runs.sqlite");
  return out;
}

}  // namespace

TEST_SUITE("campaign") {
  TEST_CASE("a tiny campaign runs end to end and writes the report") {
    const fs::path dir = reference();
    const std::string md = read_text_file(dir / "report.md");
    for (const char* section : {"1. Plackett–Burman screening", "ANOVA of the first-order model", "Pure error", "2. Steepest ascent",
                                "3. Response surface", "4. Calibrated parameters", "5. Verification"})
      CHECK_MESSAGE(md.find(section) != std::string::npos, section);
    CHECK(fs::exists(dir / "report.html"));
    // The paper measured a 24,000-sphere pile from 100 mm; the tiny campaign simulates another
    // condition, and says so (once per differing condition).
    CHECK_MESSAGE(md.find("Note: repose_angle of repose-funnel was measured at particles = 24000; the campaign simulates particles = 300") !=
                      std::string::npos,
                  md);
    CHECK(md.find("measured at outlet_height = 0.1; the campaign simulates outlet_height = 0.06") != std::string::npos);
    // 14 screening + 3 path + 15 Box-Behnken + 2 verification runs, all done once.
    const auto runs = stored_runs(dir / "runs.sqlite");
    CHECK(runs.size() == 34);
    CHECK(count_status(runs, "done") == 34);
    for (const auto& entry : runs) CHECK_MESSAGE(entry.second.second == 1, entry.first);  // (no structured binding: doctest captures it)
    // Each run names the build that made it: tilth's version, compiler, build type, commit.
    const auto builds = stored_builds(dir / "runs.sqlite");
    CHECK(builds.size() == 34);
    for (const auto& build : builds) {
      CHECK_MESSAGE(build.rfind("tilth ", 0) == 0, build);
      CHECK_MESSAGE((build.find(", git ") != std::string::npos || build.find(", no git checkout") != std::string::npos), build);
    }
    // Centre replicates with their own seeds: the pure-error line has a non-zero sum of squares.
    const std::regex pure_error(R"(\| Pure error \| ([0-9.e+-]+) \|)");
    std::smatch m;
    REQUIRE(std::regex_search(md, m, pure_error));
    CHECK(std::stod(m[1].str()) > 0.0);
    // The verification says how far the simulation lies from each measurement in standard
    // errors: the target's stated sd (1 deg) over the file's 5 tests and, with one run, its
    // scatter taken as one test's; the rod depth's file gives no sd.
    const auto verification = tilth::calibration::read_csv(dir / "tables" / "verification.csv");
    REQUIRE(verification.rows.size() == 2);
    const auto& angle = verification.rows[0];
    CHECK(angle[verification.column("Measured sd")] == "1");
    const std::regex verdict(R"(([+-][0-9.]+) se: (agrees|disagrees) \(one run: its scatter taken as the measured sd\))");
    const std::string said = angle[verification.column("Agreement")];
    REQUIRE_MESSAGE(std::regex_match(said, m, verdict), said);
    const double z = (verification.number(0, verification.column("Simulated (mean)")) - 36.03) / std::sqrt(1.0 / 5 + 1.0);
    CHECK(std::stod(m[1].str()) == doctest::Approx(z).epsilon(0.01));
    CHECK(m[2].str() == (std::abs(z) <= 2.0 ? "agrees" : "disagrees"));
    CHECK(verification.rows[1][verification.column("Agreement")] == "no measured sd");
  }

  TEST_CASE("running the same campaign again reuses every stored run") {
    const fs::path dir = reference();
    const fs::path again = with_reference_store("again");
    const Result r = calibrate({"run", tiny_campaign.string(), "--out", again.string(), "--resume"}, work / "again.log");
    REQUIRE_MESSAGE(r.status == 0, r.err);
    CHECK_MESSAGE(r.err.find("0 simulated, 34 from the store") != std::string::npos, r.err);
    check_same_report(dir, again);
  }

  TEST_CASE("a run stopped at an earlier stage leaves none of the last run's later tables and figures") {
    const fs::path dir = work / "stopped-earlier";
    fs::remove_all(dir);
    fs::copy(reference(), dir, fs::copy_options::recursive);
    REQUIRE(fs::exists(dir / "tables" / "calibrated.csv"));
    const Result r = calibrate({"run", tiny_campaign.string(), "--out", dir.string(), "--stop-after", "screening", "--resume", "--quiet"},
                               work / "stopped-earlier.log");
    REQUIRE_MESSAGE(r.status == 0, r.err);
    CHECK(fs::exists(dir / "tables" / "screening.csv"));
    CHECK(fs::exists(dir / "report.md"));
    for (const char* later : {"tables/steepest.csv", "tables/calibrated.csv", "tables/verification.csv", "figures/response_surface"})
      CHECK_MESSAGE(!fs::exists(dir / later), later);
  }

  TEST_CASE("--resume where there is no store is refused before anything runs") {
    const fs::path nowhere = work / "no-store-here";
    fs::remove_all(nowhere);
    const Result r = calibrate({"run", tiny_campaign.string(), "--out", nowhere.string(), "--resume", "--quiet"}, work / "no-store.log");
    CHECK(r.status == 2);
    CHECK_MESSAGE(r.err.find("nothing to resume") != std::string::npos, r.err);
    CHECK_FALSE(fs::exists(nowhere / "runs.sqlite"));
  }

  TEST_CASE("a store holding another campaign's runs is refused") {
    const fs::path other = with_reference_store("other-campaign");
    const fs::path file = variant("renamed", "name: tiny", "name: tiny-other");
    const Result r = calibrate({"run", file.string(), "--out", other.string(), "--resume", "--quiet"}, work / "other-campaign.log");
    CHECK(r.status == 1);
    CHECK_MESSAGE(r.err.find("holds the runs of campaign 'tiny', not 'tiny-other'") != std::string::npos, r.err);
    CHECK_FALSE(fs::exists(other / "report.md"));
  }

  TEST_CASE("a steepest-ascent path ends at its first failed step") {
    // A failure recorded in the store stands for a step the experiment cannot measure (the same
    // seed fails the same way again): the path is cut there, and not rerun on every resume.
    const auto fail_step = [](const fs::path& store, int step) {
      sqlite3* db = nullptr;
      REQUIRE(sqlite3_open_v2(store.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK);
      const std::string sql = fmt::format(
          "UPDATE runs SET status = 'failed', observables = '', message = 'repose-funnel: only 3 spheres reached the plate' "
          "WHERE label = 'steepest step {}'",
          step);
      CHECK(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK);
      CHECK(sqlite3_changes(db) == 1);
      sqlite3_close(db);
    };
    const fs::path cut = with_reference_store("steepest-cut");
    fail_step(cut / "runs.sqlite", 3);
    const Result r = calibrate({"run", tiny_campaign.string(), "--out", cut.string(), "--resume", "--quiet"}, work / "steepest-cut.log");
    REQUIRE_MESSAGE(r.status == 0, r.err);
    const std::string md = read_text_file(cut / "report.md");
    CHECK_MESSAGE(md.find("The path ends at step 2 of 3: step 3 could not be measured") != std::string::npos, md);
    CHECK(md.find("only 3 spheres reached the plate") != std::string::npos);
    const auto steepest = tilth::calibration::read_csv(cut / "tables" / "steepest.csv");
    REQUIRE(steepest.rows.size() == 2);
    // The response surface's box stays short of the step that failed: past the last step left it
    // reaches half a step, not a whole one (which would be the failed point itself).
    const auto box = tilth::calibration::read_csv(cut / "tables" / "box_behnken.csv");
    const std::string cut_box = read_text_file(cut / "tables" / "box_behnken.csv");
    for (const char* factor : {"C", "G", "E"}) {
      CAPTURE(factor);
      const double step1 = steepest.number(0, steepest.column(factor)), step2 = steepest.number(1, steepest.column(factor));
      const double near_end = std::min(step1, step2 + 0.5 * (step2 - step1)), far_end = std::max(step1, step2 + 0.5 * (step2 - step1));
      for (const double value : box.numeric_column(factor)) {
        CHECK(value >= near_end - 1e-12);
        CHECK(value <= far_end + 1e-12);
      }
    }
    int failed = 0;
    for (const auto& [stored_key, run] : stored_runs(cut / "runs.sqlite")) {
      const std::string& key = stored_key;  // a named copy: doctest's macros capture it
      failed += run.first == "failed";
      CHECK_MESSAGE(run.second == 1, key);  // the failed step not rerun, nothing run twice
    }
    CHECK(failed == 1);
    // --retry-failed simulates it again (here: it succeeds, as it did for the reference).
    const Result retried =
        calibrate({"run", tiny_campaign.string(), "--out", cut.string(), "--resume", "--retry-failed"}, work / "steepest-retry.log");
    REQUIRE_MESSAGE(retried.status == 0, retried.err);
    CHECK_MESSAGE(retried.err.find("1 run(s) stored as failed are simulated again") != std::string::npos, retried.err);
    CHECK(count_status(stored_runs(cut / "runs.sqlite"), "failed") == 0);
    CHECK(read_text_file(cut / "tables" / "steepest.csv") == read_text_file(reference() / "tables" / "steepest.csv"));

    // A step whose response is only a bound (the rig's limit reached) has no value to steer by:
    // it ends the path as a failed one does, though its run finished.
    const fs::path censored = with_reference_store("steepest-censored");
    {
      sqlite3* db = nullptr;
      REQUIRE(sqlite3_open_v2((censored / "runs.sqlite").c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK);
      CHECK(sqlite3_exec(db,
                         "UPDATE runs SET observables = replace(observables, 'repose_angle: {value: ', 'repose_angle: {bound: lower, value: ') "
                         "WHERE label = 'steepest step 3'",
                         nullptr, nullptr, nullptr) == SQLITE_OK);
      CHECK(sqlite3_changes(db) == 1);
      sqlite3_close(db);
    }
    const Result bounded =
        calibrate({"run", tiny_campaign.string(), "--out", censored.string(), "--resume", "--quiet"}, work / "steepest-censored.log");
    REQUIRE_MESSAGE(bounded.status == 0, bounded.err);
    const std::string censored_md = read_text_file(censored / "report.md");
    CHECK_MESSAGE(censored_md.find("The path ends at step 2 of 3: step 3 could not be measured (steepest step 3 (repose-funnel, seed") !=
                      std::string::npos,
                  censored_md);
    CHECK(censored_md.find("the run reached its limit: repose_angle >") != std::string::npos);
    CHECK(read_text_file(censored / "tables" / "box_behnken.csv") == cut_box);  // the same box as for a failed step 3

    const fs::path short_path = with_reference_store("steepest-too-short");
    fail_step(short_path / "runs.sqlite", 2);
    const Result too_short =
        calibrate({"run", tiny_campaign.string(), "--out", short_path.string(), "--resume", "--quiet"}, work / "steepest-too-short.log");
    CHECK(too_short.status == 1);
    CHECK_MESSAGE(too_short.err.find("steepest ascent: step 2 could not be measured, which leaves 1 step(s) before it") != std::string::npos, too_short.err);
  }

  TEST_CASE("a saturated screening (no residual degrees of freedom) carries the largest effects on") {
    // Eleven factors in twelve runs and no centre points: no p-value exists, so the factors
    // are ranked by effect size instead (t is undefined for every one).
    const std::string eleven = "  - {symbol: C, parameter: soil_rolling_friction, low: 0.02, high: 0.3}\n"
                               "  - {symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}\n"
                               "  - {symbol: G, parameter: surface_energy, low: 0.2, high: 2.0}\n" +
                               eight_more_factors + "screening: {runs: 12, centre_points: 0, max_factors: 3}";
    const fs::path file = variant("saturated",
                                  "  - {symbol: C, parameter: soil_rolling_friction, low: 0.02, high: 0.3}\n"
                                  "  - {symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}\n"
                                  "  - {symbol: G, parameter: surface_energy, low: 0.2, high: 2.0}\n"
                                  "screening: {runs: 12, centre_points: 2, max_factors: 3}",
                                  eleven);
    const fs::path out = work / "saturated";
    fs::remove_all(out);
    const Result r = calibrate({"run", file.string(), "--out", out.string(), "--stop-after", "screening", "--quiet"}, work / "saturated.log");
    REQUIRE_MESSAGE(r.status == 0, r.err);
    const std::string md = read_text_file(out / "report.md");
    CHECK_MESSAGE(md.find("no residual degrees of freedom to test the effects") != std::string::npos, md);
    // No centre run, so no pure error: not described as the scatter between seeds.
    CHECK_MESSAGE(md.find("0 centre runs: too few to measure the scatter between seeds") != std::string::npos, md);
    // The effects from the design table: mean response at the high level minus at the low.
    const auto table = tilth::calibration::read_csv(out / "tables" / "screening.csv");
    const auto y = table.numeric_column("repose_angle (deg)");
    std::vector<std::pair<double, std::string>> effects;
    for (const std::string symbol : {"C", "E", "G", "A", "B", "D", "F", "H", "J", "K", "L"}) {
      const auto levels = table.numeric_column(symbol);
      const double middle = 0.5 * (*std::min_element(levels.begin(), levels.end()) + *std::max_element(levels.begin(), levels.end()));
      double high = 0.0, low = 0.0;
      for (std::size_t i = 0; i < y.size(); ++i) (levels[i] > middle ? high : low) += y[i];
      effects.emplace_back(std::abs(high - low), symbol);
    }
    std::sort(effects.rbegin(), effects.rend());
    const auto carried_at = md.find("Factors carried on: ");
    REQUIRE(carried_at != std::string::npos);
    const std::string carried = md.substr(carried_at, md.find('\n', carried_at) - carried_at);
    for (std::size_t k = 0; k < 3; ++k) {
      CAPTURE(effects[k].second);
      CHECK_MESSAGE(carried.find(" " + effects[k].second + " (") != std::string::npos, carried);
    }
  }

  TEST_CASE("bad inputs stop before any simulation, naming the file and key") {
    struct Case {
      const char* name;
      std::string from, to, expected_key, expected_text;
    };
    const std::vector<Case> cases = {
        {"unknown_experiment", "target: {experiment: repose-funnel", "target: {experiment: repose-funel", "target.experiment",
         "repose-funel"},
        {"out_of_range", "{symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}",
         "{symbol: E, parameter: steel_friction, low: 0.3, high: 7}", "factors[1].high", "steel_friction"},
        {"no_sd", "observable: repose_angle, sd: 1.0}", "observable: repose_angle}", "target.sd", "no sd"},
        {"missing_measurements", "measurements: ../../../examples/calibration/campaigns/paper_measurements.yaml",
         "measurements: nowhere/measured.yaml", "measurements", "not found"},
        {"unknown_verification", "- {experiment: rod-drop, observable: insertion_depth}",
         "- {experiment: rod-drop, observable: insertion_speed}", "verification[1].observable", "insertion_speed"},
        // The later stages' designs, checked before the first run rather than hours into it.
        {"screening_size", "screening: {runs: 12,", "screening: {runs: 16,", "screening.runs", "12, 20 or 24"},
        {"one_factor_carried", "max_factors: 3}", "max_factors: 3, factors: [G]}", "screening.factors", "2 to 7"},
        {"factor_carried_twice", "max_factors: 3}", "max_factors: 3, factors: [G, C, G]}", "screening.factors", "'G' is listed twice"},
        {"response_model", "box_behnken: {centre_points: 3}", "box_behnken: {centre_points: 3, model: quadratik}", "box_behnken.model",
         "quadratik"},
        {"cubic_on_three_levels", "box_behnken: {centre_points: 3}", "box_behnken: {centre_points: 3, model: cubic}", "box_behnken.model",
         "three levels, so it cannot estimate"},
        {"repeated_key", "steepest: {runs: 3, step: 0.5}", "steepest: {runs: 3, step: 0.5, step: -3}", "steepest.step", "given twice"},
        {"unknown_observable", "observable: repose_angle, sd: 1.0}", "observable: angle_of_repose, sd: 1.0}", "target.observable",
         "repose-funnel reports no observable 'angle_of_repose'; it reports: repose_angle,"},
        {"measured_in_mm", "measurements: ../../../examples/calibration/campaigns/paper_measurements.yaml",
         "measurements: " + (fs::path(TILTH_CAMPAIGN_TEST_DATA) / "measurements_in_mm.yaml").string(), "verification[1].observable",
         "insertion_depth of rod-drop in 'mm', the simulation reports it in 'm'"},
        {"whole_number_factor", "{symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}",
         "{symbol: E, parameter: sectors, low: 6, high: 12}", "factors[1].parameter", "sectors takes whole numbers"},
        {"recursive_alias", "description: tiny test campaign", "description: &d [*d]", "[0]", "nested more than 32 levels deep"},
        {"key_not_a_value", "seed: 7", "seed: 7\n? [a, b]\n: 1", "", "a key must be a single value"},
        {"symbol_not_a_name", "{symbol: C, parameter", "{symbol: C-1, parameter", "factors", "'C-1'"},
        {"alpha", "max_factors: 3}", "max_factors: 3, alpha: 7}", "screening.alpha", "0 < alpha < 1"},
        {"factor_unknown_to_verification", "{symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}",
         "{symbol: E, parameter: funnel_half_angle, low: 25, high: 35}", "verification[1]", "factor E (funnel_half_angle) at 25"},
        {"unknown_parameter", "{symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}",
         "{symbol: E, parameter: steel_fricton, low: 0.3, high: 0.9}", "factors[1].parameter",
         "repose-funnel has no parameter 'steel_fricton'"},
        // A factor's value would silently replace the fixed setting in every run.
        {"factor_also_fixed", "{symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}",
         "{symbol: E, parameter: particle_radius, low: 0.003, high: 0.004}", "factors[1].parameter",
         "particle_radius is a factor and also fixed under settings.repose-funnel (particle_radius = 0.003)"},
        // Each level valid alone, refused together by the experiment in a screening run.
        {"screening_run_refused", "  - {symbol: G, parameter: surface_energy, low: 0.2, high: 2.0}\n",
         "  - {symbol: G, parameter: surface_energy, low: 0.2, high: 2.0}\n"
         "  - {symbol: H, parameter: fit_window_low, low: 0.1, high: 0.5}\n"
         "  - {symbol: J, parameter: fit_window_high, low: 0.4, high: 0.9}\n",
         "factors", "is refused by repose-funnel: repose-funnel: fit_window_low (0.5) must be below fit_window_high (0.4)"},
        // The model's terms against the factors chosen by hand, not every factor.
        {"model_term_not_carried", "max_factors: 3}\nsteepest: {runs: 3, step: 0.5}\nbox_behnken: {centre_points: 3}",
         "max_factors: 3, factors: [C, G]}\nsteepest: {runs: 3, step: 0.5}\nbox_behnken: {centre_points: 3, model: 'terms:C,G,E'}",
         "box_behnken.model", "(its factors are those of screening.factors)"},
        {"measurements_a_folder", "measurements: ../../../examples/calibration/campaigns/paper_measurements.yaml",
         "measurements: " + std::string(TILTH_CAMPAIGN_TEST_DATA), "measurements", "is a folder, not a measurement file"},
        {"too_many_factors_for_the_default_screening",
         "  - {symbol: G, parameter: surface_energy, low: 0.2, high: 2.0}\nscreening: {runs: 12, centre_points: 2",
         "  - {symbol: G, parameter: surface_energy, low: 0.2, high: 2.0}\n" + eight_more_factors +
             "  - {symbol: M, parameter: steel_density, low: 7000, high: 8000}\n"
         "screening: {centre_points: 2",
         "screening.runs", "room for 11 factors, and the campaign has 12 (set screening.runs: 20 or 24)"},
    };
    for (const auto& c : cases) {
      CAPTURE(c.name);
      const fs::path file = variant(c.name, c.from, c.to);
      const fs::path out = work / "bad" / c.name;
      fs::remove_all(out);
      const Result r = calibrate({"run", file.string(), "--out", out.string(), "--quiet"}, work / (std::string(c.name) + ".log"));
      CHECK(r.status == 1);
      CHECK_MESSAGE(r.err.find(file.string() + ":") != std::string::npos, r.err);
      CHECK_MESSAGE(r.err.find(c.expected_key + ":") != std::string::npos, r.err);
      CHECK_MESSAGE(r.err.find(c.expected_text) != std::string::npos, r.err);
      CHECK_FALSE(fs::exists(out / "runs.sqlite"));  // nothing was simulated or even queued
    }
    // The paper's tables are set beside a campaign's factor by factor: a campaign whose E is not
    // the paper's E (a copy of the paper's file, edited) is refused with paper_data.
    {
      const fs::path file = variant("paper_data_with_other_factors", "{symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}",
                                    "{symbol: E, parameter: soil_friction, low: 0.3, high: 0.9}");
      const fs::path paper_tables = (fs::path(TILTH_CAMPAIGN_TEST_DATA) / "../../../examples/calibration/data/paper").lexically_normal();
      tilth::calibration::write_text_file(file, read_text_file(file) + "paper_data: " + paper_tables.string() + "\n");
      const Result r = calibrate({"run", file.string(), "--out", (work / "bad" / "paper_data").string(), "--quiet"}, work / "paper_data.log");
      CHECK(r.status == 1);
      CHECK_MESSAGE(r.err.find("paper_data: the paper's tables are compared factor by factor, and factor E (soil_friction) is not one of the paper's") !=
                        std::string::npos,
                    r.err);
    }
    // A stated target sd beside the measurement file's is said to be unused (on starting; here the
    // run store, a folder in the way, stops the run right after).
    {
      const fs::path file = variant("stated_sd_unused", "target: {experiment: repose-funnel, observable: repose_angle, sd: 1.0}",
                                    "target: {experiment: slope-friction, observable: sliding_angle, sd: 2.0}");
      const fs::path blocked = work / "bad" / "stated_sd_unused";
      fs::remove_all(blocked);
      fs::create_directories(blocked / "runs.sqlite");
      const Result r = calibrate({"run", file.string(), "--out", blocked.string()}, work / "stated_sd_unused.log");
      CHECK(r.status == 1);
      CHECK_MESSAGE(r.err.find("note: target.sd 2 of the campaign file is not used: the measurement file") != std::string::npos, r.err);
      CHECK_MESSAGE(r.err.find("gives sd 1\n") != std::string::npos, r.err);
      // The rod drop without settings: its verification would run at the paper's scale; said.
      const fs::path unset = variant("verification_unset", "  rod-drop: {scale: 0.1, particle_radius: 0.0025}\n", "");
      const Result s = calibrate({"run", unset.string(), "--out", blocked.string()}, work / "verification_unset.log");
      CHECK(s.status == 1);
      CHECK_MESSAGE(s.err.find("note: verification[1]: rod-drop has no settings, so its verification runs at the experiment's defaults") !=
                        std::string::npos,
                    s.err);
    }
    // Several records of the target: the one measured at the simulated conditions is used, and
    // said; a condition the experiment has no parameter for (misspelt) is said to be not compared;
    // a target experiment without settings runs at the paper's scale: said.
    {
      const fs::path measurements = work / "inputs" / "two_funnel_records.yaml";
      tilth::calibration::write_text_file(measurements, R"(source: physical
records:
  - experiment: repose-funnel
    conditions: {particles: 24000, outlet_hieght: 0.10}
    observables:
      repose_angle: {value: 36.03, sd: 1.0, n: 5, unit: deg}
  - experiment: repose-funnel
    conditions: {particles: 300}
    observables:
      repose_angle: {value: 31.5, sd: 0.8, n: 5, unit: deg}
  - experiment: rod-drop
    observables:
      insertion_depth: {value: 0.01931, sd: null, n: 8, unit: m}
)");
      const fs::path file = variant("two_records", "measurements: ../../../examples/calibration/campaigns/paper_measurements.yaml",
                                    "measurements: " + measurements.string());
      const fs::path blocked = work / "bad" / "stated_sd_unused";
      const Result r = calibrate({"run", file.string(), "--out", blocked.string()}, work / "two_records.log");
      CHECK(r.status == 1);
      CHECK_MESSAGE(r.err.find("has 2 records of repose_angle of repose-funnel; the campaign uses the one at particles = 300 (measured at "
                               "the simulated conditions)") != std::string::npos,
                    r.err);
      CHECK_MESSAGE(r.err.find("gives sd 0.8\n") != std::string::npos, r.err);
      // The misspelt condition is in the record not chosen: not compared, and not said either.
      CHECK(r.err.find("outlet_hieght") == std::string::npos);
      const fs::path misspelt = variant("misspelt_condition", "measurements: ../../../examples/calibration/campaigns/paper_measurements.yaml",
                                        "measurements: " + measurements.string());
      std::string text = read_text_file(measurements);
      text.replace(text.find("particles: 300"), 14, "particles: 300, outlet_hieght: 0.06");
      tilth::calibration::write_text_file(measurements, text);
      const Result m = calibrate({"run", misspelt.string(), "--out", blocked.string()}, work / "misspelt_condition.log");
      CHECK(m.status == 1);
      CHECK_MESSAGE(m.err.find("repose_angle of repose-funnel was measured at outlet_hieght = 0.06, which is not a parameter of "
                               "repose-funnel, so that condition is not compared") != std::string::npos,
                    m.err);
      const fs::path unset = variant("target_unset",
                                     "  repose-funnel: {particles: 300, particle_radius: 0.003, funnel_outlet_diameter: 0.04, "
                                     "generation_rate: 30000, rest_speed: 0.05, max_time: 1.0, outlet_height: 0.06, "
                                     "toe_exclusion_height: 0.002}\n",
                                     "");
      const Result u = calibrate({"run", unset.string(), "--out", blocked.string()}, work / "target_unset.log");
      CHECK(u.status == 1);
      CHECK_MESSAGE(u.err.find("note: target.experiment: repose-funnel has no settings, so the campaign simulates it at the "
                               "experiment's defaults") != std::string::npos,
                    u.err);
    }
    // --full names the embedded paper-scale campaign: beside a campaign file it would be ignored.
    const fs::path full_out = work / "bad" / "full_with_file";
    const Result full = calibrate({"run", tiny_campaign.string(), "--full", "--out", full_out.string(), "--quiet"}, work / "full_with_file.log");
    CHECK(full.status != 0);
    CHECK_MESSAGE(full.err.find("--full chooses the embedded paper-scale campaign") != std::string::npos, full.err);
    CHECK_FALSE(fs::exists(full_out / "runs.sqlite"));
  }

  TEST_CASE("a value out of its range is pointed at, not the mapping that holds it") {
    // Block style, so that the target's mapping and its sd are on different lines.
    for (const std::string sd : {"-1.0", "0"}) {
      CAPTURE(sd);
      const fs::path file = variant("target_sd", "target: {experiment: repose-funnel, observable: repose_angle, sd: 1.0}",
                                    "target:\n  experiment: repose-funnel\n  observable: repose_angle\n  sd: " + sd);
      const Result r = calibrate({"run", file.string(), "--out", blocked_output("target_sd").string(), "--quiet"}, work / "target_sd.log");
      CHECK(r.status == 1);
      const std::string expected = fmt::format("{}:{}: target.sd: must be > 0", file.string(), position_of(file, "sd: ", sd));
      CHECK_MESSAGE(r.err.find(expected) != std::string::npos, (expected + "\n" + r.err));
    }
    // A factor's levels the wrong way round: the high level is pointed at.
    const fs::path file = variant("levels_reversed", "{symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}",
                                  "{symbol: E, parameter: steel_friction, low: 0.9, high: 0.3}");
    const Result r = calibrate({"run", file.string(), "--out", blocked_output("levels_reversed").string(), "--quiet"},
                               work / "levels_reversed.log");
    CHECK(r.status == 1);
    const std::string expected =
        fmt::format("{}:{}: factors[1].high: must be above low (0.9)", file.string(), position_of(file, "low: 0.9, high: ", "0.3"));
    CHECK_MESSAGE(r.err.find(expected) != std::string::npos, (expected + "\n" + r.err));
    // A diagnosis suite is read the same way: its checks of one key point at that key's value.
    const std::string tiny_suite = read_text_file(fs::path(TILTH_CAMPAIGN_TEST_DATA) / "diagnosis_dem_tiny.yaml");
    const auto suite_variant = [&](const std::string& name, const std::string& from, const std::string& to) {
      std::string text = tiny_suite;
      const auto at = text.find(from);
      REQUIRE_MESSAGE(at != std::string::npos, from);
      const fs::path suite = work / "inputs" / (name + ".yaml");
      tilth::calibration::write_text_file(suite, text.replace(at, from.size(), to));
      return suite;
    };
    const fs::path measurements = fs::path(TILTH_CAMPAIGN_TEST_DATA) / "../../../examples/calibration/campaigns/paper_measurements.yaml";
    const struct {
      const char* name;
      std::string from, to, key, value, what;
    } suite_cases[] = {
        {"suite_parameter", "  - {parameter: steel_friction, low: 0.3, high: 0.9}", "  - low: 0.3\n    high: 0.9\n    parameter: steel_fricton",
         "calibration[0].parameter", "steel_fricton", "'steel_fricton' is not a parameter of repose-funnel"},
        {"suite_observables", "observables: [sliding_angle]", "observables: sliding_angle", "groups[1].observables", "sliding_angle",
         "must be a non-empty list"},
        {"suite_observable_twice", "observables: [sliding_angle]", "observables: [sliding_angle, sliding_angle]", "groups[1].observables",
         "sliding_angle]", "'sliding_angle' is listed twice"},
    };
    for (const auto& c : suite_cases) {
      CAPTURE(c.name);
      const fs::path suite = suite_variant(c.name, c.from, c.to);
      const fs::path out = work / "bad" / c.name;
      fs::remove_all(out);
      const Result d = calibrate({"diagnose", measurements.string(), "--suite", suite.string(), "--out", out.string(), "--quiet"},
                                 work / (std::string(c.name) + ".log"));
      CHECK(d.status == 1);
      const std::string where = fmt::format("{}:{}: {}: {}", suite.string(), position_of(suite, c.to.substr(0, c.to.size() - c.value.size()), c.value),
                                            c.key, c.what);
      CHECK_MESSAGE(d.err.find(where) != std::string::npos, (where + "\n" + d.err));
    }
  }

  TEST_CASE("a measurement record of an unknown experiment is refused, naming the measurement file, the line and the name") {
    const fs::path measurements = work / "inputs" / "misspelt_experiment_measured.yaml";
    fs::create_directories(measurements.parent_path());
    // The funnel's record, then `second` (a record at line 6).
    const auto write_measurements = [&](const std::string& second) {
      tilth::calibration::write_text_file(measurements, "source: physical\nrecords:\n  - experiment: repose-funnel\n    observables:\n"
                                                        "      repose_angle: {value: 36.03, sd: null, n: 5, unit: deg}\n" + second);
    };
    write_measurements("  - experiment: rod-dropp\n    observables:\n      insertion_depth: {value: 0.01931, sd: null, n: 8, unit: m}\n");
    const fs::path file = variant("misspelt_experiment", "measurements: ../../../examples/calibration/campaigns/paper_measurements.yaml",
                                  "measurements: " + measurements.string());
    const Result r = calibrate({"run", file.string(), "--out", blocked_output("misspelt_experiment").string(), "--quiet"},
                               work / "misspelt_experiment.log");
    CHECK(r.status == 1);
    CHECK_MESSAGE(r.err.find(file.string() + ":") != std::string::npos, r.err);
    CHECK_MESSAGE(r.err.find(measurements.string() + ":6:17: records[1].experiment: unknown experiment 'rod-dropp'; the experiments are: ") !=
                      std::string::npos,
                  r.err);
    CHECK_MESSAGE(r.err.find("rod-drop,") != std::string::npos, r.err);
    // So is an observable its experiment does not report, even of an experiment the campaign
    // does not use (it was matched to nothing, silently).
    write_measurements("  - experiment: slope-friction\n    observables:\n      sliding_angl: {value: 22.3, sd: 1.0, n: 15, unit: deg}\n");
    const Result o = calibrate({"run", file.string(), "--out", blocked_output("misspelt_observable").string(), "--quiet"},
                               work / "misspelt_observable.log");
    CHECK(o.status == 1);
    CHECK_MESSAGE(o.err.find(measurements.string() + ":8:21: records[1].observables.sliding_angl: ") != std::string::npos, o.err);
    CHECK_MESSAGE(o.err.find("sliding_angle") != std::string::npos, o.err);
    // An empty measurement file is said to be empty, with no empty KEY part.
    tilth::calibration::write_text_file(measurements, "# nothing measured yet\n");
    const Result e = calibrate({"run", file.string(), "--out", blocked_output("empty_measurements").string(), "--quiet"},
                               work / "empty_measurements.log");
    CHECK(e.status == 1);
    CHECK_MESSAGE(e.err.find("measurements: " + measurements.string() + ": the file is empty") != std::string::npos, e.err);
    CHECK_MESSAGE(e.err.find(": : ") == std::string::npos, e.err);
  }

  TEST_CASE("a campaign file of more than one YAML document is refused at the second") {
    const fs::path file = variant("second_document", "seed: 7\n", "seed: 7\n");
    const std::string one = read_text_file(file);
    const auto lines = std::count(one.begin(), one.end(), '\n');
    tilth::calibration::write_text_file(file, one + "---\nseed: 8\n");
    const Result r = calibrate({"run", file.string(), "--out", blocked_output("second_document").string(), "--quiet"},
                               work / "second_document.log");
    CHECK(r.status == 1);
    CHECK_MESSAGE(r.err.find(fmt::format("{}:{}:1: a second YAML document", file.string(), lines + 1)) != std::string::npos, r.err);
    // A `---` before the one document is only its start.
    tilth::calibration::write_text_file(file, "---\n" + one);
    const Result s = calibrate({"run", file.string(), "--out", blocked_output("second_document").string(), "--quiet"},
                               work / "second_document.log");
    CHECK(s.status == 1);  // the blocked run store
    CHECK_MESSAGE(s.err.find("YAML document") == std::string::npos, s.err);
    CHECK_MESSAGE(s.err.find("runs.sqlite") != std::string::npos, s.err);
  }

  TEST_CASE("--quiet silences the progress, not the campaign's notes") {
    const fs::path file = variant("quiet_notes", "target: {experiment: repose-funnel, observable: repose_angle, sd: 1.0}",
                                  "target: {experiment: slope-friction, observable: sliding_angle, sd: 2.0}");
    const Result r = calibrate({"run", file.string(), "--out", blocked_output("quiet_notes").string(), "--quiet"}, work / "quiet_notes.log");
    CHECK(r.status == 1);  // the blocked run store
    CHECK_MESSAGE(r.err.find("note: target.sd 2 of the campaign file is not used: the measurement file") != std::string::npos, r.err);
  }
}

TEST_SUITE("resume") {
  TEST_CASE("SIGKILL mid-campaign, then --resume: same report, no finished run repeated") {
    const fs::path ref = reference();
    const fs::path dir = work / "killed";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      const std::string exe = TILTH_CALIBRATE_EXE, campaign = tiny_campaign.string(), out = dir.string();
      execl(exe.c_str(), exe.c_str(), "run", campaign.c_str(), "--out", out.c_str(), "--jobs", "2", "--quiet", nullptr);
      _exit(127);
    }
    std::map<std::string, std::pair<std::string, int>> before;
    const auto wait_for_done = [&](int runs) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
      while (std::chrono::steady_clock::now() < deadline) {
        before = stored_runs(dir / "runs.sqlite");
        if (count_status(before, "done") >= runs) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    };
    // One simulation stopped from outside (as Ctrl-C or the out-of-memory killer would): not a
    // failure of that run, which goes back to the queue.
    wait_for_done(2);
    std::vector<pid_t> simulations = children_of(pid);
    REQUIRE_FALSE(simulations.empty());
    ::kill(simulations.front(), SIGTERM);
    // A second campaign on the same folder is refused while the first holds the store.
    const Result second = calibrate({"run", tiny_campaign.string(), "--out", dir.string(), "--resume", "--quiet"}, work / "second.log");
    CHECK(second.status == 1);
    CHECK_MESSAGE(second.err.find("another tilth-calibrate is using this run store") != std::string::npos, second.err);
    // Kill it in the middle of the screening stage, with runs in flight.
    wait_for_done(6);
    ::kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    CHECK(WIFSIGNALED(status));
    before = stored_runs(dir / "runs.sqlite");  // the state at the kill
    REQUIRE(count_status(before, "done") >= 6);
    REQUIRE(count_status(before, "done") < 34);
    CHECK(count_status(before, "failed") == 0);
    // The finished runs are in runs.sqlite itself, not only in its write-ahead log: a copy of
    // the database file alone (as a commit of the store holds) has them all.
    const fs::path copy = work / "killed-copy.sqlite";
    fs::remove(copy);
    fs::copy_file(dir / "runs.sqlite", copy);
    CHECK(count_status(stored_runs(copy), "done") >= count_status(before, "done"));

    // Resumed with two DEM threads a run: the observables, and so the report, do not change.
    const Result r = calibrate({"run", tiny_campaign.string(), "--out", dir.string(), "--jobs", "1", "--threads", "2", "--resume"},
                               work / "resume.log");
    REQUIRE_MESSAGE(r.status == 0, r.err);
    CHECK(r.err.find("1 child process on this machine, 2 DEM threads each") != std::string::npos);
    const auto after = stored_runs(dir / "runs.sqlite");
    CHECK(after.size() == 34);
    CHECK(count_status(after, "done") == 34);
    for (const auto& [before_key, state] : before) {
      const std::string& key = before_key;  // a named copy: doctest's macros capture it
      CAPTURE(key);
      REQUIRE(after.count(key) == 1);
      // Finished before the kill: never run again. In flight at the kill: redone once more.
      if (state.first == "done") CHECK(after.at(key).second == state.second);
      if (state.first == "running") CHECK(after.at(key).second == state.second + 1);
      if (state.first == "queued" && state.second > 0) CHECK(after.at(key).second == state.second + 1);  // interrupted
    }
    check_same_report(ref, dir);
  }
}

TEST_SUITE("mpi") {
  TEST_CASE("two MPI ranks: rank 0 owns the store, rank 1 runs the simulations") {
#ifndef TILTH_CALIBRATION_HAVE_MPI
    MESSAGE("tilth-calibrate was built without MPI; nothing to test");
#else
    const fs::path ref = reference();
    const fs::path dir = work / "mpi";
    fs::remove_all(dir);
    const Result r = run_command(std::string(TILTH_MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2 ",
                                 {"run", tiny_campaign.string(), "--out", dir.string(), "--stop-after", "screening"},
                                 work / "mpi.log");
    REQUIRE_MESSAGE(r.status == 0, r.err);
    CHECK_MESSAGE(r.err.find("MPI: rank 0 and 1 worker rank(s)") != std::string::npos, r.err);
    const auto runs = stored_runs(dir / "runs.sqlite");
    CHECK(runs.size() == 14);
    CHECK(count_status(runs, "done") == 14);
    // The same scenes and seeds as the single-machine reference, with the same observables.
    CHECK(read_text_file(dir / "tables" / "screening.csv") == read_text_file(ref / "tables" / "screening.csv"));
    // A second MPI run of the same campaign simulates nothing.
    const Result again = run_command(std::string(TILTH_MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2 ",
                                     {"run", tiny_campaign.string(), "--out", dir.string(), "--stop-after", "screening", "--resume"},
                                     work / "mpi-again.log");
    REQUIRE_MESSAGE(again.status == 0, again.err);
    CHECK_MESSAGE(again.err.find("0 simulated, 14 from the store") != std::string::npos, again.err);
#endif
  }
}
