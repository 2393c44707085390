// SPDX-License-Identifier: MIT
// Smoke tests of the tilth-calibrate program on the paper's data: the command-line contract
// (verbs, options, CSV and JSON outputs, exit statuses 0 / 1 / 2, error messages).

#include <doctest/doctest.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "test_support.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/json.hpp"

using namespace tilth::calibration;
namespace fs = std::filesystem;

namespace {

struct Run {
  int status = -1;
  std::string out;
  std::string err;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs tilth-calibrate with the arguments, capturing output. `env` is prepended (VAR=value).
Run run(const fs::path& dir, const std::vector<std::string>& args, const std::string& env = "") {
  static int counter = 0;
  const fs::path out = dir / fmt::format("stdout{}.txt", counter), err = dir / fmt::format("stderr{}.txt", counter);
  ++counter;
  std::string command = env.empty() ? "" : env + " ";
  command += quote(TILTH_CALIBRATE_EXE);
  for (const auto& a : args) {
    command += ' ';
    command += quote(a);
  }
  command += " >";
  command += quote(out.string());
  command += " 2>";
  command += quote(err.string());
  const int raw = std::system(command.c_str());
  Run r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_text_file(out);
  r.err = read_text_file(err);
  return r;
}

std::string data(const char* file) { return calibration_test::paper_data(file).string(); }

bool says(const Run& r, const std::string& text) { return r.err.find(text) != std::string::npos; }

// Occurrences of `text` in `in`.
std::size_t count_of(const std::string& in, const std::string& text) {
  std::size_t n = 0;
  for (auto at = in.find(text); at != std::string::npos; at = in.find(text, at + text.size())) ++n;
  return n;
}

// The quickest twin diagnosis on the stand-in: one candidate, no bootstrap, no confirmation.
const std::vector<std::string> quick_twin_diagnosis = {"--candidates", "stiffness", "--bootstrap", "0", "--no-confirm", "--quiet"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

const std::string quartic = "terms:G,C,E,A,GC,GE,GA,CE,CA,EA,G2,C2,E2,A2,G2C,G2E,G2A,GC2,GE2,C2E,C2A,CE2,G2C2,G2E2";

}  // namespace

TEST_SUITE("cli") {
  TEST_CASE("design: columns run, x1..xN; centre rows of zeros; same seed, same design") {
    const fs::path dir = calibration_test::scratch_directory("cli-design");
    const std::string pb = (dir / "pb.csv").string();
    Run r = run(dir, {"design", "pb", "--factors", "7", "--center", "1", "--csv", pb});
    REQUIRE(r.status == 0);
    CsvTable t = read_csv(pb);
    CHECK(t.header == std::vector<std::string>{"run", "x1", "x2", "x3", "x4", "x5", "x6", "x7"});
    CHECK(t.rows.size() == 13);
    Eigen::MatrixXd x = calibration_test::columns(t, {"x1", "x2", "x3", "x4", "x5", "x6", "x7"});
    CHECK(columns_orthogonal(x.topRows(12)));
    CHECK(columns_balanced(x.topRows(12)));
    CHECK(x.row(12).cwiseAbs().maxCoeff() == 0.0);
    CHECK(t.numeric_column("run") == std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13});

    const std::string bbd = (dir / "bbd.csv").string();
    REQUIRE(run(dir, {"design", "bbd", "--factors", "4", "--center", "5", "--csv", bbd}).status == 0);
    CHECK(read_csv(bbd).rows.size() == 29);

    const std::string a = (dir / "a.csv").string(), b = (dir / "b.csv").string(), c = (dir / "c.csv").string();
    REQUIRE(run(dir, {"design", "lhs", "--factors", "3", "--runs", "10", "--seed", "7", "--csv", a}).status == 0);
    REQUIRE(run(dir, {"design", "lhs", "--factors", "3", "--runs", "10", "--seed", "7", "--csv", b}).status == 0);
    REQUIRE(run(dir, {"design", "lhs", "--factors", "3", "--runs", "10", "--seed", "8", "--csv", c}).status == 0);
    CHECK(read_text_file(a) == read_text_file(b));
    CHECK(read_text_file(a) != read_text_file(c));
    const Eigen::MatrixXd lhs = calibration_test::columns(read_csv(a), {"x1", "x2", "x3"});
    CHECK(lhs.maxCoeff() <= 1.0);
    CHECK(lhs.minCoeff() >= -1.0);

    REQUIRE(run(dir, {"design", "ccd", "--factors", "3", "--alpha", "face", "--center", "2", "--csv", c}).status == 0);
    CHECK(read_csv(c).rows.size() == 8 + 6 + 2);
    r = run(dir, {"design", "factorial", "--factors", "7", "--runs", "16", "--randomize", "--seed", "3", "--names",
                  "a,b,c,d,e,f,g", "--low", "0,0,0,0,0,0,0", "--high", "1,2,3,4,5,6,7", "--csv", c});
    REQUIRE(r.status == 0);
    CHECK(r.out.find("resolution 4") != std::string::npos);
    t = read_csv(c);
    CHECK(t.rows.size() == 16);
    CHECK(t.find_column("std_order"));
    CHECK(t.find_column("g"));
    for (double v : t.numeric_column("g")) CHECK((v == 0.0 || v == 7.0));
    // Without --csv the design goes to standard output.
    r = run(dir, {"design", "pb", "--factors", "3", "--dummies"});
    REQUIRE(r.status == 0);
    CHECK(r.out.rfind("run,x1,x2,x3,d1,", 0) == 0);
    fs::remove_all(dir);
  }

  TEST_CASE("options that would be ignored, and inputs with nothing or too much in them, are refused") {
    const fs::path dir = calibration_test::scratch_directory("cli-refused");
    Run r = run(dir, {"design", "bbd", "--factors", "3", "--seed", "4"});
    CHECK(r.status == 2);
    CHECK_MESSAGE(r.err.find("no randomness") != std::string::npos, r.err);
    r = run(dir, {"anova", "--data", data("table5_plackett_burman.csv"), "--factors", "A,B,C,D,E,F,G", "--response", "Y_deg", "--model",
                  "linear", "--levels", data("table4_factor_levels.csv"), "--hold", "A=0.5"});
    CHECK(r.status == 2);
    CHECK_MESSAGE(r.err.find("--hold applies to the figures") != std::string::npos, r.err);
    // The figures' options are checked before the fit: no tables, no --json file.
    const std::vector<std::string> pb = {"anova", "--data", data("table5_plackett_burman.csv"), "--factors", "A,B,C,D,E,F,G", "--response",
                                         "Y_deg", "--levels", data("table4_factor_levels.csv"), "--json", (dir / "pb.json").string(),
                                         "--plots", (dir / "figures").string()};
    for (const auto& [extra, expected] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{"--plot-format", "jpg"}, "--plot-format must be svg or png, not 'jpg'"},
             {{"--hold", "Z=1"}, "--hold: unknown factor 'Z'"},
             {{"--hold", "A=abc"}, "--hold: 'abc' is not a number"}}) {
      r = run(dir, with(pb, extra));
      CHECK(r.status == 2);
      CHECK_MESSAGE(says(r, expected), r.err);
      CHECK(r.out.empty());
      CHECK_FALSE(fs::exists(dir / "pb.json"));
      CHECK_FALSE(fs::exists(dir / "figures"));
    }
    const fs::path twice = dir / "levels_twice.csv";
    write_text_file(twice, read_text_file(data("table4_factor_levels.csv")) + "A,again,-,0.1,0.9\n");
    r = run(dir, {"anova", "--data", data("table5_plackett_burman.csv"), "--factors", "A,B,C,D,E,F,G", "--response", "Y_deg", "--model",
                  "linear", "--levels", twice.string()});
    CHECK(r.status == 1);
    CHECK_MESSAGE(r.err.find("factor 'A' has two rows (lines 2 and 9)") != std::string::npos, r.err);
    const fs::path header_only = dir / "header_only.csv";
    write_text_file(header_only, "run,repose_angle_deg\n");
    r = run(dir, {"relative-error", "--data", header_only.string(), "--response", "repose_angle_deg", "--measured", "36.03"});
    CHECK(r.status == 1);
    CHECK_MESSAGE(r.err.find("no data rows") != std::string::npos, r.err);
    fs::remove_all(dir);
  }

  TEST_CASE("anova, steepest, optimize and relative-error on the paper's data") {
    const fs::path dir = calibration_test::scratch_directory("cli-paper");
    const std::string pb_json = (dir / "pb.json").string();
    Run r = run(dir, {"anova", "--data", data("table5_plackett_burman.csv"), "--factors", "A,B,C,D,E,F,G", "--response",
                      "Y_deg", "--model", "linear", "--low", "0.2,0.3,0.02,0.2,0.3,0.1,0.2", "--high",
                      "0.8,0.9,0.08,0.8,0.9,0.3,0.8", "--json", pb_json});
    REQUIRE(r.status == 0);
    CHECK(r.out.find("ANOVA for Y_deg") != std::string::npos);
    json::Value pb = json::read_file(pb_json);
    const auto& terms = pb.at("terms").items();
    REQUIRE(terms.size() == 8);
    CHECK(terms[0].at("name").as_string() == "Intercept");
    CHECK(terms[0].at("ss").is_null());
    for (const char* key : {"name", "coef_coded", "coef_actual", "ss", "df", "ms", "f", "p"}) CHECK(terms[1].find(key));
    CHECK(calibration_test::matches_printed(terms[7].at("ss").as_number(), "325.52"));  // G
    CHECK(calibration_test::matches_printed(pb.at("residual").at("ss").as_number(), "15.13"));
    CHECK(pb.at("lack_of_fit").is_null());
    CHECK(pb.at("pure_error").is_null());
    CHECK_FALSE(pb.at("saturated").as_bool());
    for (const char* key : {"model", "residual", "r2", "adj_r2", "pred_r2", "adeq_precision", "factors"}) CHECK(pb.find(key));

    // --levels gives the same analysis as --low/--high.
    const std::string pb2 = (dir / "pb2.json").string();
    REQUIRE(run(dir, {"anova", "--data", data("table5_plackett_burman.csv"), "--factors", "G,C,E,A,B,D,F", "--response",
                      "Y_deg", "--levels", data("table4_factor_levels.csv"), "--json", pb2, "--quiet"})
                .status == 0);
    CHECK(json::read_file(pb2).at("model") == pb.at("model"));

    const std::string path_json = (dir / "path.json").string();
    r = run(dir, {"steepest", "--model", pb_json, "--step", "0.5", "--rule", "sign", "--factors", "G,C,E,A", "--from",
                  "G=0.2,C=0.02,E=0.3,A=0.8", "--json", path_json});
    REQUIRE(r.status == 0);
    const json::Value path = json::read_file(path_json);
    const auto& points = path.at("points").items();
    REQUIRE(points.size() == 5);
    CHECK(points[1].at("actual").at("G").as_number() == doctest::Approx(0.35));
    CHECK(points[4].at("actual").at("A").as_number() == doctest::Approx(0.2));
    CHECK(points[2].at("actual").at("B").as_number() == doctest::Approx(0.6));
    r = run(dir, {"steepest", "--model", pb_json, "--step", "0.5", "--factors", "G,C,G"});
    CHECK(r.status != 0);
    CHECK(r.err.find("--factors: 'G' is listed twice") != std::string::npos);

    const std::string bbd_json = (dir / "bbd.json").string();
    r = run(dir, {"anova", "--data", data("table8_box_behnken.csv"), "--factors", "G,C,E,A", "--response", "Y_deg",
                  "--model", quartic, "--json", bbd_json});
    REQUIRE(r.status == 0);
    CHECK(r.out.find("SATURATED") != std::string::npos);
    const json::Value bbd = json::read_file(bbd_json);
    CHECK(bbd.at("saturated").as_bool());
    CHECK(bbd.at("pred_r2").is_null());
    CHECK(bbd.at("lack_of_fit").at("df").as_number() == 0);
    CHECK(bbd.at("lack_of_fit").at("f").is_null());
    CHECK(bbd.at("pure_error").at("df").as_number() == 4);
    CHECK(calibration_test::matches_printed(bbd.at("adeq_precision").as_number(), "641.18"));

    const std::string opt_json = (dir / "opt.json").string();
    r = run(dir, {"optimize", "--model", bbd_json, "--target", "36.03", "--reference", "G=0.400,C=0.040,E=0.404,A=0.522",
                  "--samples", "6", "--json", opt_json});
    REQUIRE(r.status == 0);
    CHECK(r.out.find("not on the target surface") != std::string::npos);
    const json::Value opt = json::read_file(opt_json);
    CHECK(opt.at("reference").at("predicted").as_number() == doctest::Approx(35.93).epsilon(0.0002));
    CHECK_FALSE(opt.at("reference").at("on_target").as_bool());
    CHECK(opt.at("choice").at("predicted").as_number() == doctest::Approx(36.03).epsilon(1e-8));
    CHECK(opt.at("samples").items().size() == 6);
    CHECK(opt.at("rule").as_string().find("nearest") != std::string::npos);
    CHECK(opt.at("solution_set_dimension").as_number() == 3);

    const std::string t7 = (dir / "t7.csv").string();
    r = run(dir, {"relative-error", "--data", data("table7_steepest_ascent.csv"), "--response", "repose_angle_deg",
                  "--measured", "36.03", "--csv", t7});
    REQUIRE(r.status == 0);
    CHECK(r.out.find("-21.90") != std::string::npos);
    CHECK(r.out.find("run 2") != std::string::npos);
    CHECK(read_csv(t7).numeric_column("relative_error_pct")[0] == doctest::Approx(-21.898).epsilon(1e-4));
    r = run(dir, {"relative-error", "--data", data("table7_steepest_ascent.csv"), "--response", "repose_angle_deg", "--measured", "0"});
    CHECK(r.status != 0);
    CHECK(r.out.empty());  // refused before any table row
    CHECK(r.err.find("--measured is 0") != std::string::npos);

    // --reduce on the full quadratic runs and records what it removed.
    const std::string reduced = (dir / "reduced.json").string();
    REQUIRE(run(dir, {"anova", "--data", data("table8_box_behnken.csv"), "--factors", "G,C,E,A", "--response", "Y_deg",
                      "--model", "quadratic", "--reduce", "--json", reduced, "--quiet"})
                .status == 0);
    CHECK(json::read_file(reduced).at("reduction").at("removed").is_array());
    fs::remove_all(dir);
  }

  TEST_CASE("plots: images with gnuplot, CSV and scripts and a note without it") {
    const fs::path dir = calibration_test::scratch_directory("cli-plots");
    const std::string plots = (dir / "plots").string();
    Run r = run(dir, {"anova", "--data", data("table8_box_behnken.csv"), "--factors", "G,C,E,A", "--response", "Y_deg",
                      "--model", quartic, "--plots", plots, "--quiet"},
                "TILTH_GNUPLOT=/nonexistent/gnuplot");
    REQUIRE(r.status == 0);
    CHECK(r.err.find("not found") != std::string::npos);
    CHECK(fs::exists(fs::path(plots) / "surface_G_C.gp"));
    CHECK(fs::exists(fs::path(plots) / "surface_G_C.csv"));
    CHECK_FALSE(fs::exists(fs::path(plots) / "surface_G_C.svg"));
    fs::remove_all(dir);
  }

  TEST_CASE("usage errors exit 2 and say what is valid; bad data exit 1 and say where") {
    const fs::path dir = calibration_test::scratch_directory("cli-errors");
    Run r = run(dir, {"frobnicate"});
    CHECK(r.status == 2);
    CHECK(r.err.find("valid verbs: design, anova, steepest, optimize") != std::string::npos);
    r = run(dir, {});
    CHECK(r.status == 2);
    r = run(dir, {"design", "pb", "--factors", "7", "--colour", "red"});
    CHECK(r.status == 2);
    CHECK(r.err.find("unknown option '--colour'") != std::string::npos);
    CHECK(r.err.find("--factors") != std::string::npos);
    r = run(dir, {"design", "tetrahedral", "--factors", "3"});
    CHECK(r.status == 2);
    CHECK(r.err.find("valid kinds: pb, bbd, ccd, lhs, factorial") != std::string::npos);
    r = run(dir, {"design", "pb"});
    CHECK(r.status == 2);
    r = run(dir, {"anova", "--data", data("table5_plackett_burman.csv"), "--factors", "A,B", "--response", "Y_deg",
                  "--coding", "sideways"});
    CHECK(r.status == 2);
    // An option value out of its range is a usage error like a malformed one, checked before any work.
    for (const char* alpha : {"0", "-1", "nan"}) {
      r = run(dir, {"design", "ccd", "--factors", "3", "--alpha", alpha});
      CHECK(r.status == 2);
      CHECK_MESSAGE(says(r, "is not rotatable, face, spherical or a positive number"), r.err);
    }
    const fs::path pb_model = dir / "pb_model.json";
    REQUIRE(run(dir, {"anova", "--data", data("table5_plackett_burman.csv"), "--factors", "A,B,C,D,E,F,G", "--response", "Y_deg",
                      "--levels", data("table4_factor_levels.csv"), "--json", pb_model.string(), "--quiet"}).status == 0);
    for (const char* step : {"0", "-0.5"}) {
      r = run(dir, {"steepest", "--model", pb_model.string(), "--step", step});
      CHECK(r.status == 2);
      CHECK_MESSAGE(says(r, "--step must be a positive number of coded units"), r.err);
    }
    r = run(dir, {"anova", "--data", data("table5_plackett_burman.csv"), "--factors", "A,B", "--response", "Y_deg", "--reduce", "--alpha-out", "2"});
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "--alpha-out must be in (0, 1), not 2"), r.err);
    CHECK(r.out.empty());
    r = run(dir, {"design", "bbd", "--factors", "9"});
    CHECK(r.status == 1);  // valid syntax, impossible design
    for (const char* runs : {"8", "30"}) {  // each told the run counts there are (30 was "between 0 and 24")
      r = run(dir, {"design", "pb", "--factors", "3", "--runs", runs});
      CHECK(r.err.find("12, 20 or 24 runs, not " + std::string(runs)) != std::string::npos);
    }

    const std::string bad = (dir / "bad.csv").string();
    write_text_file(bad, "G,C,Y\n0.2,0.02,30\n0.5,oops,40\n0.35,0.05,35\n");
    r = run(dir, {"anova", "--data", bad, "--factors", "G,C", "--response", "Y"});
    CHECK(r.status == 1);
    CHECK(r.err.find(bad + ":3: column 'C': 'oops' is not a number") != std::string::npos);
    r = run(dir, {"anova", "--data", bad, "--factors", "G,Q", "--response", "Y"});
    CHECK(r.status == 1);
    CHECK(r.err.find("no column 'Q' (the columns are: G, C, Y)") != std::string::npos);
    r = run(dir, {"anova", "--data", data("table8_box_behnken.csv"), "--factors", "G,C,E,A", "--response", "Y_deg",
                  "--model", "cubic"});
    CHECK(r.status == 1);
    CHECK(r.err.find("aliased") != std::string::npos);
    r = run(dir, {"optimize", "--model", bad, "--target", "1"});
    CHECK(r.status == 1);
    CHECK(r.err.find(bad + ": line 1") != std::string::npos);  // not JSON
    fs::remove_all(dir);
  }

  TEST_CASE("a folder or an empty file where a file is expected is said so, naming the path") {
    const fs::path dir = calibration_test::scratch_directory("cli-folders");
    const std::string folder = (dir / "a_folder").string();
    fs::create_directories(folder);
    // Each in the program's words: not the standard library's, not an empty KEY part.
    const auto check_plain = [](const Run& r, const std::string& expected) {
      CHECK(r.status == 1);
      CHECK_MESSAGE(r.err.find(expected) != std::string::npos, r.err);
      CHECK_MESSAGE(r.err.find(": : ") == std::string::npos, r.err);
      CHECK_MESSAGE(r.err.find("filesystem error") == std::string::npos, r.err);
      CHECK_MESSAGE(r.err.find("basic_filebuf") == std::string::npos, r.err);
    };
    check_plain(run(dir, {"run", folder, "--out", (dir / "out").string(), "--quiet"}), folder + ": is a folder, not a campaign file");
    check_plain(run(dir, {"design", "pb", "--factors", "3", "--csv", folder}), folder + ": is a folder; give the name of a file to write");
    const std::string unmade = (dir / "unmade" / "design.csv").string();
    check_plain(run(dir, {"design", "pb", "--factors", "3", "--csv", unmade}),
                unmade + ": the folder " + (dir / "unmade").string() + " does not exist");
    CHECK_FALSE(fs::exists(folder + ".part"));
    check_plain(run(dir, {"anova", "--data", folder, "--factors", "G,C", "--response", "Y"}), folder + ": is a folder, not a file");
    check_plain(run(dir, {"optimize", "--model", folder, "--target", "1"}), folder + ": is a folder, not a file");
    check_plain(run(dir, {"diagnose", folder, "--simulator", "analytic", "--out", (dir / "diagnosis").string(), "--quiet"}),
                folder + ": is a folder, not an observable file");
    const std::string empty = (dir / "empty.yaml").string();
    write_text_file(empty, "");
    check_plain(run(dir, {"diagnose", empty, "--simulator", "analytic", "--out", (dir / "diagnosis").string(), "--quiet"}),
                empty + ": the file is empty");
    fs::remove_all(dir);
  }

  TEST_CASE("optimize: a reference outside the model's box is warned about, naming the factor and its range") {
    const fs::path dir = calibration_test::scratch_directory("cli-reference");
    const std::string model = (dir / "pb.json").string();
    REQUIRE(run(dir, {"anova", "--data", data("table5_plackett_burman.csv"), "--factors", "A,B,C,D,E,F,G", "--response", "Y_deg", "--model",
                      "linear", "--low", "0.2,0.3,0.02,0.2,0.3,0.1,0.2", "--high", "0.8,0.9,0.08,0.8,0.9,0.3,0.8", "--json", model, "--quiet"})
                .status == 0);
    // G=5 for G=0.5: allowed (the choice is the solution in the box nearest to it), and said.
    Run r = run(dir, {"optimize", "--model", model, "--target", "36.03", "--reference", "G=5,C=0.05", "--samples", "0"});
    CHECK(r.status == 0);
    CHECK_MESSAGE(r.err.find("warning: --reference G=5 lies outside the model's box (G 0.2 .. 0.8)") != std::string::npos, r.err);
    CHECK_MESSAGE(r.err.find("C=") == std::string::npos, r.err);  // C is inside
    r = run(dir, {"optimize", "--model", model, "--target", "36.03", "--reference", "G=0.5,C=0.05", "--samples", "0"});
    CHECK(r.status == 0);
    CHECK_MESSAGE(r.err.find("warning") == std::string::npos, r.err);
    fs::remove_all(dir);
  }

  TEST_CASE("relative-error: a measured value whose relative error is not finite is refused, naming --measured") {
    const fs::path dir = calibration_test::scratch_directory("cli-tiny-measured");
    for (const char* measured : {"1e-320", "1e-306"}) {  // subnormal; normal, but overflowing beside 30
      CAPTURE(measured);
      const Run r = run(dir, {"relative-error", "--data", data("table7_steepest_ascent.csv"), "--response", "repose_angle_deg", "--measured",
                              measured});
      CHECK(r.status == 2);
      CHECK(r.out.empty());  // refused before any table row
      CHECK_MESSAGE(r.err.find("--measured " + std::string(measured)) != std::string::npos, r.err);
      CHECK_MESSAGE(r.err.find("finite") != std::string::npos, r.err);
    }
    fs::remove_all(dir);
  }

  TEST_CASE("relative-error: which neighbouring runs bracket the measured value, or that none do; its input is not overwritten") {
    const fs::path dir = calibration_test::scratch_directory("cli-relative-error-bracket");
    const std::vector<std::string> table7 = {"relative-error", "--data", data("table7_steepest_ascent.csv"), "--response", "repose_angle_deg"};
    Run r = run(dir, with(table7, {"--measured", "36.03"}));
    CHECK(r.status == 0);
    CHECK_MESSAGE(r.out.find("crosses the measured value between runs 1 and 2: they bracket it") != std::string::npos, r.out);
    r = run(dir, with(table7, {"--measured", "100"}));
    CHECK(r.status == 0);
    CHECK_MESSAGE(r.out.find("every run is below the measured value: the runs do not bracket it") != std::string::npos, r.out);
    CHECK(r.out.find("bracket it\n") == std::string::npos);
    r = run(dir, with(table7, {"--measured", "-36"}));
    CHECK_MESSAGE(r.out.find("every run is above the measured value") != std::string::npos, r.out);
    const fs::path copy = dir / "t7.csv";
    fs::copy_file(data("table7_steepest_ascent.csv"), copy);
    const std::string before = read_text_file(copy);
    r = run(dir, {"relative-error", "--data", copy.string(), "--response", "repose_angle_deg", "--measured", "36.03", "--csv", copy.string()});
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "is the --data file"), r.err);
    CHECK(read_text_file(copy) == before);
    fs::remove_all(dir);
  }

  TEST_CASE("stray positional arguments are refused before any work, naming them") {
    const fs::path dir = calibration_test::scratch_directory("cli-stray");
    const std::string out = (dir / "out").string();
    struct Case {
      std::vector<std::string> args;
      std::string expected;
    };
    const std::vector<Case> cases = {
        {{"design", "pb", "stray", "--factors", "7"}, "design: one design kind (pb, bbd, ccd, lhs or factorial) is expected; unexpected argument 'stray'"},
        {{"anova", "a", "b", "--data", data("table5_plackett_burman.csv")}, "anova: unexpected arguments 'a', 'b'"},
        {{"steepest", "--model", "m.json", "stray"}, "steepest: unexpected argument 'stray'"},
        {{"optimize", "--model", "m.json", "stray"}, "optimize: unexpected argument 'stray'"},
        {{"relative-error", "--data", "d.csv", "stray"}, "relative-error: unexpected argument 'stray'"},
        {{"run", "a.yaml", "stray", "--out", out}, "run: at most one campaign file is expected; unexpected argument 'stray'"},
        // A known experiment: without the check it would simulate (the timeout below bounds that).
        {{"run-one", "--experiment", "slope-friction", "--out", (dir / "x.yaml").string(), "stray"}, "run-one: unexpected argument 'stray'"},
        {{"diagnose", "m.yaml", "stray", "--out", out}, "diagnose: one measurement file is expected; unexpected argument 'stray'"},
        {{"twin", "generate", "--out", out, "--simulator", "analytic", "--cases", "1", "stray"}, "twin generate: unexpected argument 'stray'"},
        {{"twin", "diagnose", "tw1", "tw2"}, "twin diagnose: one twin folder is expected; unexpected argument 'tw2'"},
        {{"twin", "score", "tw1", "tw2", "tw3"}, "twin score: one twin folder is expected; unexpected arguments 'tw2', 'tw3'"},
    };
    for (const auto& c : cases) {
      CAPTURE(c.args[0]);
      const Run r = run(dir, c.args, "timeout 60");
      CHECK(r.status == 2);
      CHECK_MESSAGE(says(r, c.expected), r.err);
    }
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(dir / "x.yaml"));
    // --help still answers, whatever else is on the line.
    CHECK(run(dir, {"run-one", "--help", "stray"}).status == 0);
    fs::remove_all(dir);
  }

  TEST_CASE("run-one: an --out it cannot write is refused before the simulation") {
    const fs::path dir = calibration_test::scratch_directory("cli-run-one-out");
    // Without the check each would simulate first (the timeout bounds that, failing the test).
    Run r = run(dir, {"run-one", "--experiment", "slope-friction", "--out", (dir / "missing" / "x.yaml").string(), "--quiet"}, "timeout 60");
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, (dir / "missing" / "x.yaml").string() + ": the folder " + (dir / "missing").string() + " does not exist"), r.err);
    CHECK_FALSE(fs::exists(dir / "missing"));
    r = run(dir, {"run-one", "--experiment", "slope-friction", "--out", dir.string(), "--quiet"}, "timeout 60");
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, dir.string() + ": is a folder"), r.err);
    fs::remove_all(dir);
  }

  TEST_CASE("repeatable options: listed in --help as such, each value taken, a missing value refused") {
    const fs::path dir = calibration_test::scratch_directory("cli-repeatable");
    const Run run_one_help = run(dir, {"run-one", "--help"});
    CHECK(run_one_help.status == 0);
    CHECK_MESSAGE(run_one_help.out.find("--set VALUE") != std::string::npos, run_one_help.out);
    CHECK_MESSAGE(count_of(run_one_help.out, "(repeatable)") == 1, run_one_help.out);
    const Run diagnose_help = run(dir, {"diagnose", "--help"});
    CHECK(diagnose_help.status == 0);
    CHECK_MESSAGE(diagnose_help.out.find("--sd VALUE") != std::string::npos, diagnose_help.out);
    CHECK_MESSAGE(count_of(diagnose_help.out, "(repeatable)") == 1, diagnose_help.out);
    // Every --set is read, in both forms: a key set by both is refused as given twice.
    Run r = run(dir, {"run-one", "--experiment", "slope-friction", "--set", "soil_friction=0.5", "--set=soil_friction=0.6", "--out",
                      (dir / "x.yaml").string(), "--quiet"}, "timeout 60");
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, "soil_friction is given twice"), r.err);
    r = run(dir, {"run-one", "--experiment", "slope-friction", "--out", (dir / "x.yaml").string(), "--set"});
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "run-one: option --set needs a value"), r.err);
    r = run(dir, {"run-one", "--experiment", "slope-friction", "--out", (dir / "x.yaml").string(), "--set", "particles"});
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "run-one: --set 'particles' is not key=value"), r.err);
    CHECK_FALSE(fs::exists(dir / "x.yaml"));
    fs::remove_all(dir);
  }

  TEST_CASE("run and run-one: more DEM threads at once than cores is warned about, once") {
    const fs::path dir = calibration_test::scratch_directory("cli-oversubscribed");
    // 4096 x 4096 threads exceed any machine's cores; the missing inputs then stop each command.
    Run r = run(dir, {"run", (dir / "missing.yaml").string(), "--out", (dir / "out").string(), "--jobs", "4096", "--threads", "4096", "--quiet"});
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, "run: warning: --jobs 4096 x --threads 4096 = 16777216 DEM threads at once, more than this machine's"), r.err);
    CHECK(count_of(r.err, "warning") == 1);
    CHECK_FALSE(fs::exists(dir / "out"));  // a campaign file it cannot read leaves no --out folder
    r = run(dir, {"run-one", "--experiment", "no-such-experiment", "--threads", "4096", "--out", (dir / "x.yaml").string()});
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, "run-one: warning: --threads 4096 = 4096 DEM threads at once"), r.err);
    CHECK(count_of(r.err, "warning") == 1);
    // One thread is no more than any machine has.
    r = run(dir, {"run-one", "--experiment", "no-such-experiment", "--threads", "1", "--out", (dir / "x.yaml").string()});
    CHECK_MESSAGE(!says(r, "warning"), r.err);
    fs::remove_all(dir);
  }

  TEST_CASE("twin generate: refused arguments leave no --out folder behind") {
    const fs::path dir = calibration_test::scratch_directory("cli-twin-generate");
    const std::string out = (dir / "twins").string();
    for (const auto& bad : std::vector<std::vector<std::string>>{{"--candidates", "capilary"}, {"--simulator", "lattice"},
                                                                  {"--jobs", "0"}, {"--seed-noise", "-1"}, {"--seed-noise", "2"}}) {
      CAPTURE(bad[0]);
      std::vector<std::string> args = {"twin", "generate", "--out", out, "--cases", "1", "--quiet"};
      if (bad[0] != "--simulator" && !(bad[0] == "--seed-noise" && bad[1] == "2")) args = with(args, {"--simulator", "analytic"});
      const Run r = run(dir, with(args, bad));
      CHECK(r.status == 2);
      CHECK_FALSE(fs::exists(out));
    }
    fs::remove_all(dir);
  }

  TEST_CASE("twin diagnose and score: one twin folder, said the same way; the simulator is not an option of diagnose") {
    const fs::path dir = calibration_test::scratch_directory("cli-twin-folder");
    const fs::path not_suite = dir / "notsuite";
    fs::create_directories(not_suite);
    for (const char* step : {"diagnose", "score"}) {
      CAPTURE(step);
      const Run r = run(dir, {"twin", step, not_suite.string()});
      CHECK(r.status == 1);
      CHECK_MESSAGE(says(r, not_suite.string() + ": not a twin folder"), r.err);
    }
    const Run help = run(dir, {"twin", "diagnose", "--help"});
    CHECK(help.status == 0);
    CHECK_MESSAGE(help.out.find("--simulator") == std::string::npos, help.out);
    CHECK_MESSAGE(help.out.find("--suite") == std::string::npos, help.out);
    const Run r = run(dir, {"twin", "diagnose", not_suite.string(), "--simulator", "analytic"});
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "unknown option '--simulator'"), r.err);
    fs::remove_all(dir);
  }

  TEST_CASE("twin: a diagnosis copied from another suite is not taken for its case's") {
    const fs::path dir = calibration_test::scratch_directory("cli-twin-copied");
    const fs::path first = dir / "tw1", second = dir / "tw3";
    const std::vector<std::string> generate = {"twin", "generate", "--simulator", "analytic", "--cases", "1", "--quiet"};
    REQUIRE(run(dir, with(generate, {"--seed", "1", "--out", first.string()})).status == 0);
    REQUIRE(run(dir, with({"twin", "diagnose", first.string()}, quick_twin_diagnosis)).status == 0);
    REQUIRE(run(dir, with(generate, {"--seed", "2", "--out", second.string()})).status == 0);
    const fs::path diagnosis = first / "case-001" / "diagnosis" / "diagnosis.json";
    CHECK(read_text_file(diagnosis).find("\"measurements_digest\"") != std::string::npos);
    CHECK(run(dir, {"twin", "score", first.string()}).status == 0);  // its own: scored
    // A fresh clone gives files the time they were written out: measurements newer than their
    // diagnosis are still the ones it diagnosed.
    const fs::path measured = first / "case-001" / "measurements.yaml";
    fs::last_write_time(measured, fs::last_write_time(diagnosis) + std::chrono::hours(1));
    CHECK(run(dir, {"twin", "score", first.string()}).status == 0);

    // A copy is newer than the measurements beside it, but of others.
    const auto copy_into_second = [&] {
      fs::remove_all(second / "case-001" / "diagnosis");
      fs::copy(first / "case-001" / "diagnosis", second / "case-001" / "diagnosis", fs::copy_options::recursive);
    };
    const auto check_refused_and_redone = [&] {
      Run r = run(dir, {"twin", "score", second.string()});
      CHECK(r.status == 1);
      CHECK_MESSAGE(says(r, (second / "case-001" / "diagnosis" / "diagnosis.json").string() + ": a diagnosis of other measurements"), r.err);
      r = run(dir, with({"twin", "diagnose", second.string(), "--resume"}, quick_twin_diagnosis));
      CHECK(r.status == 0);
      CHECK_MESSAGE(r.out.find("diagnosed before (kept)") == std::string::npos, r.out);
      CHECK(run(dir, {"twin", "score", second.string()}).status == 0);
    };
    copy_into_second();
    check_refused_and_redone();

    // A diagnosis from before the digest was recorded (the committed suites') is checked by the
    // measurement values it records: its own case's kept, another suite's not.
    const json::Value recorded = json::parse(read_text_file(diagnosis), diagnosis.string());
    json::Value without = json::Value::object();
    for (const auto& [key, value] : recorded.members())
      if (key != "measurements_digest") without.set(key, value);
    json::write_file(diagnosis, without);
    CHECK(run(dir, {"twin", "score", first.string()}).status == 0);
    fs::last_write_time(measured, fs::last_write_time(diagnosis) + std::chrono::hours(1));  // as in a fresh clone
    const Run kept = run(dir, with({"twin", "diagnose", first.string(), "--resume"}, quick_twin_diagnosis));
    CHECK_MESSAGE(kept.out.find("case-001: diagnosed before (kept)") != std::string::npos, kept.out);
    copy_into_second();
    check_refused_and_redone();
    fs::remove_all(dir);
  }

  TEST_CASE("diagnose: labels in --sd and --only, an --sd given twice, numbers out of range, no confirmation recorded as none") {
    const fs::path dir = calibration_test::scratch_directory("cli-diagnose-inputs");
    const auto measurements = [&](const std::string& funnel_sd, const std::string& funnel_value = "37.327") {
      const fs::path file = dir / "m.yaml";
      write_text_file(file, "source: physical\nrecords:\n"
                            "  - experiment: repose-funnel\n    conditions: {particles: 1500}\n    observables:\n"
                            "      repose_angle: {value: " + funnel_value + ", sd: " + funnel_sd + ", n: 1, unit: deg}\n"
                            "  - experiment: rod-drop\n    conditions: {drop_height: 0.05}\n    observables:\n"
                            "      insertion_depth: {value: 0.0153, sd: 6.0e-05, n: 1, unit: m}\n"
                            "  - experiment: slope-friction\n    conditions: {}\n    observables:\n"
                            "      sliding_angle: {value: 22.32, sd: 0.091, n: 1, unit: deg}\n");
      return file.string();
    };
    const std::vector<std::string> quick = {"--simulator", "analytic", "--jobs", "1", "--candidates", "psd", "--bootstrap", "0", "--no-confirm", "--quiet"};
    const std::string label = "repose-funnel[particles=1500]/repose_angle";
    // A label holds '=' (and ',' where a group has two conditions): --sd splits at its last '=',
    // lists at commas outside brackets.
    const std::string two_conditions = "repose-funnel[particles=1500,outlet_height=0.1]/repose_angle";
    Run split = run(dir, with({"diagnose", measurements("0.153"), "--out", (dir / "s").string(), "--only", two_conditions + ",sliding_angle"}, quick));
    CHECK(split.status == 2);
    CHECK_MESSAGE(says(split, "--only: '" + two_conditions + "' is none of the measured observables"), split.err);
    Run r = run(dir, with({"diagnose", measurements("null"), "--out", (dir / "a").string(), "--sd", label + "=0.2"}, quick));
    CHECK_MESSAGE(r.status == 0, r.err);
    const json::Value a = json::parse(read_text_file(dir / "a" / "diagnosis.json"), "a");
    CHECK(a.at("confirmation").kind() == json::Value::Kind::null);  // --no-confirm: no confirmation, not one that agreed
    r = run(dir, with({"diagnose", measurements("0.153"), "--out", (dir / "b").string(), "--only", label + ",sliding_angle"}, quick));
    CHECK_MESSAGE(r.status == 0, r.err);
    CHECK(json::parse(read_text_file(dir / "b" / "diagnosis.json"), "b").at("measurements").items("measurements").size() == 2);
    // Diagnosing again into a folder: the same measurements quietly, others with a warning first.
    r = run(dir, with({"diagnose", measurements("0.153"), "--out", (dir / "b").string(), "--only", label + ",sliding_angle"}, quick));
    CHECK_MESSAGE(r.status == 0, r.err);
    CHECK_MESSAGE(!says(r, "holds a diagnosis of other measurements"), r.err);
    r = run(dir, with({"diagnose", measurements("0.153", "37.9"), "--out", (dir / "b").string()}, quick));
    CHECK_MESSAGE(r.status == 0, r.err);
    CHECK_MESSAGE(says(r, "diagnose: warning: " + (dir / "b").string() + " holds a diagnosis of other measurements than"), r.err);
    r = run(dir, with({"diagnose", measurements("0.153"), "--out", (dir / "c").string(), "--only", "bogus"}, quick));
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "--only: 'bogus' is none of the measured observables"), r.err);
    // A measurement the diagnosis cannot use is named by its file and the line of its record.
    r = run(dir, with({"diagnose", measurements("null"), "--out", (dir / "c").string()}, quick));
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, (dir / "m.yaml").string() + ":3: repose-funnel/repose_angle: no sd"), r.err);
    r = run(dir, with({"diagnose", measurements("null"), "--out", (dir / "c").string(), "--sd", "repose_angle=0.2", "--sd", "repose_angle=9"}, quick));
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "--sd repose_angle is given twice"), r.err);
    r = run(dir, with({"diagnose", measurements("null"), "--out", (dir / "c").string(), "--sd", "repose_angle=0.2", "--sd", label + "=9"}, quick));
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "both give the sd of " + label), r.err);
    // The joined form --sd=NAME=VALUE, which the option parser allows, is taken as --sd NAME=VALUE.
    r = run(dir, with({"diagnose", measurements("null"), "--out", (dir / "d").string(), "--sd=" + label + "=0.2"}, quick));
    CHECK_MESSAGE(r.status == 0, r.err);
    // Numbers whose squares overflow made NaN scores and a verdict from them.
    r = run(dir, with({"diagnose", measurements("1e300"), "--out", (dir / "c").string()}, quick));
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, "is out of range"), r.err);
    r = run(dir, with({"diagnose", measurements("0.153", "1e300"), "--out", (dir / "c").string()}, quick));
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, "is out of range"), r.err);
    r = run(dir, with({"diagnose", measurements("0.153"), "--out", (dir / "c").string(), "--seed-noise", "1e200"}, quick));
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "--seed-noise must be between 0 and 1e6"), r.err);
    r = run(dir, with({"diagnose", measurements("0.153"), "--out", (dir / "e").string(), "--retry-failed"}, quick));
    CHECK(r.status == 2);
    CHECK_MESSAGE(says(r, "--retry-failed applies to DEM simulations"), r.err);
    CHECK_FALSE(fs::exists(dir / "e"));
    // A malformed measurement file is refused before the output folder is made.
    r = run(dir, with({"diagnose", measurements("0.153", "abc"), "--out", (dir / "never").string()}, quick));
    CHECK(r.status == 1);
    CHECK_FALSE(fs::exists(dir / "never"));
    // An output folder it cannot make, in the program's words.
    r = run(dir, with({"diagnose", measurements("0.153"), "--out", (dir / "m.yaml" / "sub").string()}, quick));
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, "cannot make this folder: " + (dir / "m.yaml").string() + " is not a folder"), r.err);
    CHECK_MESSAGE(r.err.find("filesystem error") == std::string::npos, r.err);
    fs::remove_all(dir);
  }

  TEST_CASE("twin: the suite's cases are twin.json's, every one answered; a partial ablation and no 'none' case are said so") {
    const fs::path dir = calibration_test::scratch_directory("cli-twin-cases");
    const fs::path suite = dir / "tw";
    REQUIRE(run(dir, {"twin", "generate", "--simulator", "analytic", "--cases", "2", "--seed", "3", "--out", suite.string(), "--quiet"}).status == 0);
    // A case folder left by an earlier draw of more cases.
    fs::create_directories(suite / "case-003");
    fs::copy_file(suite / "case-001" / "measurements.yaml", suite / "case-003" / "measurements.yaml");
    Run r = run(dir, with({"twin", "diagnose", suite.string(), "--ablation"}, quick_twin_diagnosis));
    REQUIRE_MESSAGE(r.status == 0, r.err);
    CHECK_MESSAGE(says(r, (suite / "case-003").string() + " is not one of the suite's 2 cases"), r.err);
    CHECK_FALSE(fs::exists(suite / "case-003" / "diagnosis"));
    fs::remove_all(suite / "case-002" / "ablation");
    r = run(dir, {"twin", "score", suite.string()});
    REQUIRE_MESSAGE(r.status == 0, r.err);
    CHECK_MESSAGE(says(r, "1 of 2 cases have no ablation"), r.err);
    CHECK_MESSAGE(r.out.find("(of the 1 of 2 cases with an ablation)") != std::string::npos, r.out);
    const json::Value summary = json::parse(read_text_file(suite / "score" / "summary.json"), "summary");
    CHECK(summary.at("ablation_cases").as_number("ablation_cases") == 1);
    if (summary.at("none_cases").as_number("none_cases") == 0) CHECK(summary.at("false_alarm").kind() == json::Value::Kind::null);
    // Answers that do not cover the suite's cases, and a twin.json without its simulator.
    const fs::path answers = suite / "sealed" / "answers.json";
    const std::string all_answers = read_text_file(answers);
    json::Value first_only = json::Value::array();
    first_only.push_back(json::parse(all_answers, "answers").items("answers").front());
    json::write_file(answers, first_only);
    r = run(dir, {"twin", "score", suite.string()});
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, answers.string() + ": holds 1 answers for the suite's 2 cases"), r.err);
    write_text_file(answers, all_answers);
    const fs::path setup = suite / "twin.json";
    json::Value without = json::Value::object();
    const json::Value recorded_setup = json::parse(read_text_file(setup), "twin.json");
    for (const auto& [key, value] : recorded_setup.members())
      if (key != "simulator") without.set(key, value);
    json::write_file(setup, without);
    r = run(dir, {"twin", "score", suite.string()});
    CHECK(r.status == 1);
    CHECK_MESSAGE(says(r, setup.string() + ": missing member 'simulator'"), r.err);
    fs::remove_all(dir);
  }
}
