// SPDX-License-Identifier: MIT
// Every plugin-loading error gives a clear message naming the file, and none crashes the host.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "support/contact_probe.hpp"
#include "tilth/error.hpp"
#include "tilth/simulation.hpp"

namespace fs = std::filesystem;

namespace {
const fs::path broken = TILTH_TEST_BROKEN_PLUGIN_DIR;
const fs::path reference = TILTH_TEST_PLUGIN_DIR;

std::string load_error(tilth::PluginHost& host, const fs::path& file) {
  try {
    host.load(file);
  } catch (const tilth::PluginError& error) {
    return error.what();
  }
  return "";
}

void check_contains(const std::string& message, const std::string& part) {
  INFO("message: " << message);
  CHECK(message.find(part) != std::string::npos);
}

fs::path scratch(const std::string& name) {
  const fs::path directory = fs::path(TILTH_TEST_BINARY_DIR) / "scratch" / name;
  fs::remove_all(directory);
  fs::create_directories(directory);
  return directory;
}

const tilth::abi::PairSetup soil_pair{{2610, 1.15e7, 0.41}, {2610, 1.15e7, 0.41}, {}};
}  // namespace

TEST_SUITE("plugins") {
  TEST_CASE("a missing file") {
    tilth::PluginHost host;
    const auto message = load_error(host, "/nonexistent/tilth_nothing.so");
    check_contains(message, "/nonexistent/tilth_nothing.so");
    check_contains(message, "file not found");
  }

  TEST_CASE("a file that is not a shared object") {
    const fs::path file = scratch("not_elf") / "tilth_text.so";
    std::ofstream(file) << "this is not a shared object\n";
    tilth::PluginHost host;
    const auto message = load_error(host, file);
    check_contains(message, file.filename().string());
    check_contains(message, "not a shared object");
  }

  TEST_CASE("an ELF file the loader refuses") {
    // A truncated copy of a real plugin: right magic, unloadable body.
    const fs::path file = scratch("truncated") / "tilth_truncated.so";
    {
      std::ifstream in(reference / "tilth_hertz_mindlin.so", std::ios::binary);
      std::string bytes(256, '\0');
      in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      std::ofstream(file, std::ios::binary) << bytes;
    }
    tilth::PluginHost host;
    const auto message = load_error(host, file);
    check_contains(message, file.string());
    check_contains(message, "cannot be loaded");
    // The dynamic loader's own reason (dlerror), not only Boost's "Bad file descriptor".
    check_contains(message, "cannot read file data");  // glibc's words for a truncated file
    CHECK(message.find("Bad file descriptor") == std::string::npos);
  }

  TEST_CASE("a shared object without a descriptor") {
    tilth::PluginHost host;
    const auto message = load_error(host, broken / "no_descriptor.so");
    check_contains(message, "no_descriptor.so");
    check_contains(message, "not a tilth plugin");
  }

  TEST_CASE("an ABI mismatch") {
    tilth::PluginHost host;
    const auto message = load_error(host, broken / "wrong_abi.so");
    check_contains(message, "wrong_abi.so");
    check_contains(message, "ABI 99.0.0");
  }

  TEST_CASE("a toolchain mismatch") {
    tilth::PluginHost host;
    const auto message = load_error(host, broken / "wrong_toolchain.so");
    check_contains(message, "wrong_toolchain.so");
    check_contains(message, "some-other-stdlib");
  }

  TEST_CASE("a registration that fails passes on the plugin's message") {
    tilth::PluginHost host;
    const auto message = load_error(host, broken / "failing_registration.so");
    check_contains(message, "failing_registration.so");
    check_contains(message, "licence file missing");
  }

  TEST_CASE("a registration that throws is a failed load naming the file, not a crash; a search goes on past it") {
    tilth::PluginHost host;
    // Its exception's type lives in the plugin: read after the plugin was unloaded, it crashed.
    check_contains(load_error(host, broken / "throwing_registration.so"), "throwing_registration.so': its registration threw: licence server unreachable");
    check_contains(load_error(host, broken / "throwing_registration_non_std.so"), "an exception that is no std::exception");
    // In a search it is one of the files not loaded, and the search goes on.
    tilth::PluginHost searching;
    searching.add_search_directory(broken);
    searching.add_search_directory(reference);
    CHECK_THROWS_AS((void)searching.create_contact_model("no_such_model", soil_pair), tilth::PluginError);  // every file searched
    const auto names = searching.contact_model_names();
    CHECK(std::find(names.begin(), names.end(), "hertz_mindlin") != names.end());  // the folder after it was searched too
    const auto& failures = searching.search_failures();
    CHECK(std::any_of(failures.begin(), failures.end(), [](const std::string& f) { return f.find("its registration threw") != std::string::npos; }));
  }

  TEST_CASE("a plugin of a name found first in the search is not loaded, and that is said") {
    tilth::PluginHost host;
    host.add_search_directory(TILTH_TEST_SHADOWED_PLUGIN_DIR);
    tilth::Parameters step;
    step.set("critical_step", 1e-6);
    tilth::abi::PairSetup setup = soil_pair;
    setup.parameters = step.view();
    CHECK(host.create_contact_model("fixed_critical_step", setup) != nullptr);
    CHECK(host.origin_of_contact_model("fixed_critical_step").find("a_fixed_critical_step.so") != std::string::npos);
    REQUIRE(host.search_failures().size() == 1);
    check_contains(host.search_failures()[0], "b_fixed_critical_step.so': not loaded: its plugin name 'fixed-critical-step' is that of");
  }

  TEST_CASE("setting a parameter again replaces its value") {
    tilth::Parameters parameters;
    parameters.set("restitution", 0.5).set("friction", 0.3).set("friction", 0.7).set("model", std::string("a")).set("model", 2.0);
    const auto list = parameters.view();
    REQUIRE(list.number_count == 3);
    CHECK(list.text_count == 0);
    CHECK(std::string(list.numbers[1].name) == "friction");
    CHECK(list.numbers[1].value == 0.7);
    CHECK(std::string(list.numbers[2].name) == "model");
  }

  TEST_CASE("a duplicate model name names both files and registers nothing") {
    tilth::PluginHost host;
    host.load(reference / "tilth_hertz_mindlin.so");
    const auto message = load_error(host, broken / "duplicate_model.so");
    check_contains(message, "duplicate_model.so");
    check_contains(message, "tilth_hertz_mindlin.so");
    check_contains(message, "hertz_mindlin");
    CHECK(host.origin_of_contact_model("hertz_mindlin").find("tilth_hertz_mindlin.so") != std::string::npos);
  }

  TEST_CASE("a clash fails the whole load even when the plugin returns ok") {
    tilth::PluginHost host;
    host.load(reference / "tilth_hertz_mindlin.so");
    const auto message = load_error(host, broken / "ignored_clash.so");
    check_contains(message, "ignored_clash.so");
    check_contains(message, "'hertz_mindlin'");
    const auto names = host.contact_model_names();
    CHECK(std::find(names.begin(), names.end(), "ignored_clash_silent") == names.end());
    CHECK(host.origin_of_contact_model("hertz_mindlin").find("tilth_hertz_mindlin.so") != std::string::npos);
  }

  TEST_CASE("loading the same file twice is harmless") {
    tilth::PluginHost host;
    host.load(reference / "tilth_hertz_mindlin.so");
    host.load(reference / "tilth_hertz_mindlin.so");
    CHECK(host.contact_model_names().size() >= 1);
  }

  TEST_CASE("an unknown model name lists the available ones") {
    auto host = tilth::testing::build_tree_plugins();
    std::string message;
    try {
      (void)host->create_contact_model("no_such_model", soil_pair);
    } catch (const tilth::PluginError& error) {
      message = error.what();
    }
    check_contains(message, "unknown contact model 'no_such_model'");
    check_contains(message, "hertz_mindlin");
  }

  TEST_CASE("a model refusing its parameters says which") {
    auto host = tilth::testing::build_tree_plugins();
    tilth::Parameters parameters;
    parameters.set("restitution", 0.5).set("friction", 0.5).set("stickiness", 1.0);
    std::string message;
    try {
      (void)host->create_contact_model("hertz_mindlin", {{2610, 1.15e7, 0.41}, {2610, 1.15e7, 0.41}, parameters.view()});
    } catch (const tilth::Error& error) {
      message = error.what();
    }
    check_contains(message, "unknown parameter 'stickiness'");
  }

  TEST_CASE("broken files on the search path are reported, not fatal, when the name is found") {
    const fs::path directory = scratch("search_path");
    fs::copy_file(broken / "wrong_abi.so", directory / "wrong_abi.so");
    std::ofstream(directory / "garbage.so") << "garbage";
    fs::copy_file(reference / "tilth_hertz_mindlin.so", directory / "tilth_hertz_mindlin.so");
    tilth::PluginHost host;
    host.add_search_directory(directory);
    tilth::Parameters parameters;
    parameters.set("restitution", 0.5).set("friction", 0.5);
    auto model = host.create_contact_model("hertz_mindlin", {{2610, 1.15e7, 0.41}, {2610, 1.15e7, 0.41}, parameters.view()});
    CHECK(model != nullptr);
  }

  TEST_CASE("broken files on TILTH_PLUGIN_PATH are named when the name is missing") {
    const fs::path directory = scratch("env_path");
    fs::copy_file(broken / "wrong_abi.so", directory / "wrong_abi.so");
    setenv("TILTH_PLUGIN_PATH", directory.c_str(), 1);
    tilth::PluginHost host;
    std::string message;
    try {
      (void)host.create_contact_model("linear_cohesion", soil_pair);
    } catch (const tilth::PluginError& error) {
      message = error.what();
    }
    unsetenv("TILTH_PLUGIN_PATH");
    check_contains(message, "unknown contact model 'linear_cohesion'");
    check_contains(message, "wrong_abi.so");
    check_contains(message, directory.string());
  }

  TEST_CASE("a model outlives the host that loaded its plugin") {
    std::shared_ptr<tilth::abi::ContactModel> model;
    {
      auto host = tilth::testing::build_tree_plugins();
      tilth::Parameters parameters;
      parameters.set("restitution", 0.5).set("friction", 0.5);
      model = host->create_contact_model("hertz_mindlin", {{2610, 1.15e7, 0.41}, {2610, 1.15e7, 0.41}, parameters.view()});
    }
    // The library is still loaded: calling into the model works.
    CHECK(model->history_slots() == 3);
    model.reset();
  }

  TEST_CASE("a model's critical time step sizes the step, and one that is not positive is refused naming the model") {
    // One 1 mm sphere of the seed soil, its only contact model reporting `critical_step` (s).
    auto set_up = [](double critical_step) {
      auto host = std::make_shared<tilth::PluginHost>();
      host->load(broken / "fixed_critical_step.so");
      auto sim = std::make_unique<tilth::Simulation>(host);
      const tilth::MaterialId soil = sim->add_material({"soil", 2610.0, 1.15e7, 0.41});
      tilth::Parameters parameters;
      parameters.set("critical_step", critical_step);
      sim->set_interaction(soil, soil, "fixed_critical_step", parameters);
      sim->add_particle(tilth::Vec3::Zero(), 1e-3, soil);
      return sim;
    };
    const double rayleigh_step = [&] {
      auto sim = set_up(1.0);  // longer than the Rayleigh fraction's step: that one holds
      sim->initialise();
      return sim->time_step();
    }();
    CHECK(rayleigh_step < 1e-4);
    auto limited = set_up(0.25 * rayleigh_step);
    limited->initialise();
    CHECK(limited->time_step() == 0.25 * rayleigh_step);
    CHECK(limited->time_step_needed(0, 2e-3) == 0.25 * rayleigh_step);  // the model's step, whatever the radius
    for (const double bad : {0.0, -1e-6}) {
      CAPTURE(bad);
      auto refused = set_up(bad);
      const std::string expected = fmt::format("contact model 'fixed_critical_step' gives a critical time step of {} s", bad);
      CHECK_THROWS_WITH_AS(refused->initialise(), doctest::Contains(expected.c_str()), tilth::Error);
    }
    // A fixed step longer than the model's is shortened to it; a shorter one is kept.
    for (const double fixed : {0.5 * rayleigh_step, 0.1 * rayleigh_step}) {
      auto capped = set_up(0.25 * rayleigh_step);
      capped->settings().time_step = fixed;
      capped->initialise();
      CHECK(capped->time_step() == std::min(fixed, 0.25 * rayleigh_step));
    }
  }

  TEST_CASE("a model asking for absurdly many history slots, or giving a range that is no number, is refused naming it") {
    auto host = std::make_shared<tilth::PluginHost>();
    host->load(broken / "fixed_critical_step.so");
    tilth::Simulation sim(host);
    const tilth::MaterialId soil = sim.add_material({"soil", 2610.0, 1.15e7, 0.41});
    tilth::Parameters greedy;
    greedy.set("critical_step", 1.0).set("history_slots", 1e6);
    CHECK_THROWS_WITH_AS(sim.set_interaction(soil, soil, "fixed_critical_step", greedy),
                         doctest::Contains("contact model 'fixed_critical_step' asks for 1000000 history slots per contact, more than the 256"),
                         tilth::Error);
    tilth::Parameters no_range;
    no_range.set("critical_step", 1.0).set("range_not_a_number", 1.0);
    sim.set_interaction(soil, soil, "fixed_critical_step", no_range);
    sim.add_particle(tilth::Vec3::Zero(), 1e-3, soil);
    CHECK_THROWS_WITH_AS(sim.initialise(), doctest::Contains("contact model 'fixed_critical_step' declares an invalid interaction range, nan m"),
                         tilth::Error);
  }

  TEST_CASE("a NaN critical step is refused even where another material's model gives a number") {
    // Two particle materials: soil's own model gives NaN, soil-clay and clay-clay 1 s. Before,
    // the next model's 1 s replaced the NaN and the run went on.
    auto host = std::make_shared<tilth::PluginHost>();
    host->load(broken / "fixed_critical_step.so");
    tilth::Simulation sim(host);
    const tilth::MaterialId soil = sim.add_material({"soil", 2610.0, 1.15e7, 0.41});
    const tilth::MaterialId clay = sim.add_material({"clay", 2610.0, 1.15e7, 0.41});
    tilth::Parameters nan_step, one_second;
    nan_step.set("critical_step", 1.0).set("not_a_number", 1.0);
    one_second.set("critical_step", 1.0);
    sim.set_interaction(soil, soil, "fixed_critical_step", nan_step);
    sim.set_interaction(soil, clay, "fixed_critical_step", one_second);
    sim.set_interaction(clay, clay, "fixed_critical_step", one_second);
    sim.add_particle(tilth::Vec3::Zero(), 1e-3, soil);
    sim.add_particle(tilth::Vec3(0.01, 0, 0), 1e-3, clay);
    CHECK_THROWS_WITH_AS(sim.initialise(), doctest::Contains("contact model 'fixed_critical_step' gives a critical time step of nan s"),
                         tilth::Error);
  }
}
