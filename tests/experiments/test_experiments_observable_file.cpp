// SPDX-License-Identifier: MIT
// The observable-file format: the seed paper's measurements read as written, simulated records
// round-trip exactly, and malformed files are reported by file, line and key.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tilth/experiments/observable_file.hpp"

namespace ex = tilth::experiments;

namespace {

const std::filesystem::path seed_file = std::filesystem::path(TILTH_SOURCE_DIR) / "core" / "experiments" / "data" / "measurements_seed_paper.yaml";

ex::ObservableFile simulated() {
  ex::ObservableFile file;
  file.source = "simulation";
  file.description = "a test: quotes \" and colons: kept";
  ex::ObservableRecord r;
  r.experiment = "repose-funnel";
  r.conditions = {{"particles", 3000.0}, {"outlet_height", 0.1}, {"container_material", std::string("glass")}};
  r.observables = {{"repose_angle", {36.91234567890123, 1.25, 2}, "deg"},
                   {"pile_height", {0.0123, ex::not_measured, 1}, "m"},
                   {"tiny", {1e-5, 3e-7, 8}, "m"},
                   {"bulk_density", {1410.5, 81.5, 8}, "kg/m^3"},
                   {"core_solid_fraction", {0.54, 0.03, 8}, "1"}};
  ex::ModelDescription m;
  m.plugins = {{"soil-soil", "jkr", "tilth_jkr.so"}, {"soil-65mn", "hertz_mindlin", "tilth_hertz_mindlin.so"}};
  m.parameters = {{"surface_energy", 0.4}, {"soil_shear_modulus", 1.15e7}, {"size_distribution", std::string("fixed")},
                  {"sieve_classes", std::string("")}, {"flag", std::string("yes")}, {"number_text", std::string("0.5")}};
  m.scene_hash = "fnv1a64:0123456789abcdef";
  m.seed = 18446744073709551615ULL;  // above 2^53: must survive as digits
  m.repeats = 3;
  r.model = m;
  r.run = ex::RunDescription{"at_rest", 2.3456789012345, 164000, 1.4296756178575396e-05, 2998};
  file.records.push_back(r);
  return file;
}

// The error a malformed text gives.
ex::ObservableFileError error_of(const std::string& text) {
  try {
    (void)ex::parse_observable_file(text, "bad.yaml");
  } catch (const ex::ObservableFileError& error) {
    return error;
  }
  FAIL("no error for:\n" << text);
  return ex::ObservableFileError("", "", 0, "");
}

const char* good_physical = R"(source: physical
records:
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.01931, sd: null, n: 8, unit: m}
)";

}  // namespace

TEST_SUITE("experiments") {
  TEST_CASE("the seed paper's measurements read as the format says") {
    const ex::ObservableFile file = ex::read_observable_file(seed_file);
    CHECK(file.source == "physical");
    CHECK(file.description.find("Changsha") != std::string::npos);
    REQUIRE(file.records.size() == 3);
    const auto& funnel = file.records[0];
    CHECK(funnel.experiment == "repose-funnel");
    REQUIRE(funnel.condition("particles"));
    CHECK(std::get<double>(*funnel.condition("particles")) == 24000.0);
    CHECK(std::get<double>(*funnel.condition("outlet_height")) == 0.10);
    const ex::Observable* angle = funnel.find("repose_angle");
    REQUIRE(angle);
    CHECK(angle->estimate.value == 36.03);
    CHECK(std::isnan(angle->estimate.sd));
    CHECK(angle->estimate.n == 5);
    CHECK(angle->unit == "deg");
    CHECK_FALSE(funnel.model);
    CHECK(file.records[1].find("insertion_depth")->estimate.value == 0.01931);
    const ex::Observable* sliding = file.records[2].find("sliding_angle");
    REQUIRE(sliding);
    CHECK(sliding->estimate.sd == 1.00);
    CHECK(sliding->estimate.n == 15);
    CHECK(std::get<double>(*file.records[2].condition("tilt_rate")) == 0.5);
    // Each record knows its line, for messages about it that the reader cannot make (a
    // measurement the diagnosis cannot use).
    CHECK(funnel.line == 8);
    CHECK(file.records[1].line == 12);
    CHECK(file.records[2].line == 16);
  }

  TEST_CASE("written and read back, a file is the same, to the last bit") {
    for (const ex::ObservableFile& original : {ex::read_observable_file(seed_file), simulated()}) {
      const std::string text = ex::format_observable_file(original);
      const ex::ObservableFile back = ex::parse_observable_file(text, "round-trip");
      CHECK(back.source == original.source);
      CHECK(back.description == original.description);
      REQUIRE(back.records.size() == original.records.size());
      for (std::size_t k = 0; k < back.records.size(); ++k) {
        const auto& a = original.records[k];
        const auto& b = back.records[k];
        CHECK(b.experiment == a.experiment);
        CHECK(b.conditions == a.conditions);
        REQUIRE(b.observables.size() == a.observables.size());
        for (std::size_t o = 0; o < a.observables.size(); ++o) {
          CHECK(b.observables[o].name == a.observables[o].name);
          CHECK(b.observables[o].estimate.value == a.observables[o].estimate.value);
          CHECK((std::isnan(a.observables[o].estimate.sd) ? std::isnan(b.observables[o].estimate.sd)
                                                           : b.observables[o].estimate.sd == a.observables[o].estimate.sd));
          CHECK(b.observables[o].estimate.n == a.observables[o].estimate.n);
          CHECK(b.observables[o].unit == a.observables[o].unit);
        }
        CHECK(b.model == a.model);
        CHECK(b.run == a.run);
      }
      CHECK(ex::format_observable_file(back) == text);  // and the text is stable
    }
  }

  TEST_CASE("numbers are written so that YAML 1.1 readers see floats; texts that look like other things are quoted") {
    const std::string text = ex::format_observable_file(simulated());
    CHECK(text.find("tiny: {value: 1.0e-05, sd: 3.0e-07, n: 8, unit: m}") != std::string::npos);
    CHECK(text.find("flag: \"yes\"") != std::string::npos);
    CHECK(text.find("number_text: \"0.5\"") != std::string::npos);
    CHECK(text.find("sieve_classes: \"\"") != std::string::npos);
    CHECK(text.find("pile_height: {value: 0.0123, sd: null, n: 1, unit: m}") != std::string::npos);
    CHECK(text.find("unit: \"1\"") != std::string::npos);
    CHECK(text.find("repeats: 3") != std::string::npos);
  }

  TEST_CASE("a file on disk round-trips through write and read") {
    const auto path = std::filesystem::path(TILTH_TEST_BINARY_DIR) / "experiments_roundtrip.yaml";
    ex::write_observable_file(simulated(), path);
    const auto back = ex::read_observable_file(path);
    CHECK(back.records.at(0).model->seed == 18446744073709551615ULL);
    CHECK_THROWS_WITH_AS((void)ex::read_observable_file(path.string() + ".missing"), doctest::Contains("cannot read observable file"), tilth::Error);
  }

  TEST_CASE("errors name the file, the line and the key") {
    (void)ex::parse_observable_file(good_physical, "good.yaml");  // the base every case below breaks

    auto e = error_of(R"(source: physical
records:
  - experiment: rod-drop
    observables:
      insertion_depth: {value: 0.01931, sd: null, n: 8}
)");
    CHECK(e.line() == 5);
    CHECK(e.key() == "records[0].observables.insertion_depth.unit");
    CHECK(std::string(e.what()).find("bad.yaml:5:") == 0);
    CHECK(std::string(e.what()).find("missing (required)") != std::string::npos);

    e = error_of(R"(source: physical
records:
  - experiment: rod-drop
    observables:
      insertion_depth: {value: 0.01931, sd: -1, n: 8, unit: m}
)");
    CHECK(e.line() == 5);
    CHECK(e.key() == "records[0].observables.insertion_depth.sd");

    e = error_of(R"(source: physical
records:
  - experiment: rod-drop
    observables:
      insertion_depth: {value: deep, sd: null, n: 8, unit: m}
)");
    CHECK(e.key() == "records[0].observables.insertion_depth.value");
    CHECK(std::string(e.what()).find("expected a number, got 'deep'") != std::string::npos);

    e = error_of(R"(source: physical
records:
  - experiment: rod-drop
    observables:
      insertion_depth: {value: 0.02, sd: null, n: 0, unit: m}
)");
    CHECK(e.key() == "records[0].observables.insertion_depth.n");
    CHECK(std::string(e.what()).find("expected a whole number >= 1, got '0'") != std::string::npos);
    // A negative count states the same bound (it said ">= 0" while 0 was refused too).
    e = error_of(R"(source: physical
records:
  - experiment: rod-drop
    observables:
      insertion_depth: {value: 0.02, sd: null, n: -5, unit: m}
)");
    CHECK(std::string(e.what()).find("expected a whole number >= 1, got '-5'") != std::string::npos);

    e = error_of(R"(source: physical
records:
  - experiment: rod-drop
    observables:
      insertion_depth: {value: 0.02, sd: null, n: 8, unit: m, note: deep}
)");
    CHECK(e.key() == "records[0].observables.insertion_depth.note");
    CHECK(std::string(e.what()).find("unknown key") != std::string::npos);

    e = error_of(R"(source: physical
records:
  - experiment: rod-drop
    observables:
      Insertion-Depth: {value: 0.02, sd: null, n: 8, unit: m}
)");
    CHECK(std::string(e.what()).find("snake_case") != std::string::npos);

    e = error_of("source: measured\nrecords: []\n");
    CHECK(e.line() == 1);
    CHECK(e.key() == "source");

    e = error_of("source: physical\n");
    CHECK(e.key() == "records");

    e = error_of(std::string(good_physical) + "    model: {plugins: [], parameters: {}, scene_hash: x, seed: 1}\n");
    CHECK(e.key() == "records[0].model");
    CHECK(std::string(e.what()).find("only simulation records have a model") != std::string::npos);

    std::string simulated_without_model = good_physical;
    simulated_without_model.replace(0, std::string("source: physical").size(), "source: simulation");
    e = error_of(simulated_without_model);
    CHECK(e.key() == "records[0].model");
    CHECK(e.line() == 3);

    e = error_of("source: physical\nrecords:\n  - experiment: rod-drop\n    observables: {a: {value: 1, sd: null, n: 1, unit: m}\n");
    CHECK(e.key().empty());
    CHECK(std::string(e.what()).find("bad.yaml:") == 0);

    // A second document would be ignored; an empty file has no position and no key to name.
    e = error_of(std::string(good_physical) + "---\nsource: simulation\n");
    CHECK(std::string(e.what()).find("bad.yaml:") == 0);
    CHECK(std::string(e.what()).find("a second YAML document") != std::string::npos);
    e = error_of("");
    CHECK(std::string(e.what()) == "bad.yaml: the file is empty (an observable file has source: and records:)");
    CHECK_THROWS_WITH_AS((void)ex::read_observable_file(TILTH_TEST_BINARY_DIR), doctest::Contains("is a folder, not an observable file"), tilth::Error);
  }

  TEST_CASE("a key given twice in a mapping is an error at its second line, not one value silently kept") {
    // YAML parsers keep one of the two; which one is theirs to choose, so the file is ambiguous.
    auto e = error_of(R"(source: physical
records:
  - experiment: rod-drop
    observables:
      insertion_depth:
        value: 0.01931
        sd: null
        n: 8
        value: 0.025
        unit: m
)");
    CHECK(e.line() == 9);
    CHECK(e.key() == "records[0].observables.insertion_depth.value");
    CHECK(std::string(e.what()).find("bad.yaml:9:") == 0);
    CHECK(std::string(e.what()).find("given twice") != std::string::npos);

    e = error_of("source: physical\nsource: simulation\nrecords: []\n");
    CHECK(e.line() == 2);
    CHECK(e.key() == "source");
    CHECK(std::string(e.what()).find("given twice") != std::string::npos);

    e = error_of(R"(source: physical
records:
  - experiment: rod-drop
    experiment: repose-funnel
    observables:
      insertion_depth: {value: 0.01931, sd: null, n: 8, unit: m}
)");
    CHECK(e.line() == 4);
    CHECK(e.key() == "records[0].experiment");

    e = error_of(std::string(good_physical).replace(std::string(good_physical).find("unit: m"), 7, "unit: m, n: 9"));
    CHECK(e.line() == 6);
    CHECK(e.key() == "records[0].observables.insertion_depth.n");
  }

  TEST_CASE("the writer refuses what the reader would refuse") {
    ex::ObservableFile file = simulated();
    file.records[0].model.reset();
    CHECK_THROWS_WITH_AS((void)ex::format_observable_file(file), doctest::Contains("has no model"), tilth::Error);
    file = simulated();
    file.records[0].observables[0].estimate.value = std::nan("");
    CHECK_THROWS_WITH_AS((void)ex::format_observable_file(file), doctest::Contains("non-finite"), tilth::Error);
    file = simulated();
    file.records[0].observables[0].estimate.n = 0;
    CHECK_THROWS_WITH_AS((void)ex::format_observable_file(file), doctest::Contains("n = 0"), tilth::Error);
    file = simulated();
    file.records[0].observables[0].name = "Repose Angle";
    CHECK_THROWS_WITH_AS((void)ex::format_observable_file(file), doctest::Contains("not snake_case"), tilth::Error);
  }
}
