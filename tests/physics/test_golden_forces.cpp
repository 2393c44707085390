// SPDX-License-Identifier: MIT
// Golden-force tables in the style of LAMMPS's force-style tests: tests/physics/golden/<model>.yaml
// lists contact states and the force, torques and updated history that physics.md prescribes,
// computed independently at 50 digits by golden/generate_golden.py. Every state is evaluated
// through the model's batch interface and compared component by component:
//   |got - expected| <= tolerance * scale,
// with the file's tolerance and each case's scale (the summed magnitudes of the terms that make
// up the quantity, so that cancellation is judged against the size of the terms).
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "support/contact_probe.hpp"

namespace {

using tilth::Vec3;

std::vector<double> numbers(const YAML::Node& node) { return node.as<std::vector<double>>(); }

Vec3 vector3(const YAML::Node& node) {
  const auto v = numbers(node);
  REQUIRE(v.size() == 3);
  return {v[0], v[1], v[2]};
}

tilth::abi::MaterialProperties material(const YAML::Node& node) {
  return {node["density"].as<double>(), node["shear_modulus"].as<double>(), node["poisson_ratio"].as<double>()};
}

struct Worst {
  double error = 0.0;  // in units of the scale
  std::string where;
};

// Compares `count` components; reports each one out of tolerance with the case's name.
void compare(const std::string& case_name, const char* quantity, const double* got, const std::vector<double>& expected,
             const std::vector<double>& scale, double tolerance, Worst& worst) {
  REQUIRE(expected.size() == scale.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const double error = std::abs(got[k] - expected[k]) / scale[k];
    if (!(error <= worst.error)) {
      worst.error = std::isnan(error) ? std::numeric_limits<double>::infinity() : error;
      worst.where = fmt::format("{} {}[{}]", case_name, quantity, k);
    }
    if (!(error <= tolerance))
      FAIL_CHECK(fmt::format("case '{}': {}[{}] = {:.17g}, expected {:.17g} (error {:.3g} of scale {:.3g}, tolerance {:.3g})",
                             case_name, quantity, k, got[k], expected[k], error, scale[k], tolerance));
  }
}

void check_golden_file(const std::string& file_name, std::size_t minimum_cases) {
  const std::string path = std::string(TILTH_TEST_SOURCE_DIR) + "/physics/golden/" + file_name;
  const YAML::Node root = YAML::LoadFile(path);
  const auto model = root["model"].as<std::string>();
  const double tolerance = root["tolerance"].as<double>();
  const YAML::Node cases = root["cases"];
  REQUIRE(cases.IsSequence());
  // A truncated or emptied table must not pass quietly.
  REQUIRE(cases.size() >= minimum_cases);
  REQUIRE(tolerance > 0.0);
  REQUIRE(tolerance <= 1e-10);

  auto host = tilth::testing::build_tree_plugins();
  Worst worst;
  for (const YAML::Node& c : cases) {
    const auto name = c["name"].as<std::string>();
    INFO("golden case '" << name << "' of " << file_name);
    tilth::Parameters parameters;
    for (const auto& entry : c["parameters"]) parameters.set(entry.first.as<std::string>(), entry.second.as<double>());
    tilth::testing::ContactProbe probe(*host, model, material(c["material_i"]), material(c["material_j"]), parameters);
    const auto history_before = numbers(c["history"]);
    REQUIRE(history_before.size() == probe.history().size());
    std::copy(history_before.begin(), history_before.end(), probe.history().begin());

    const auto out = probe.evaluate(c["overlap"].as<double>(), vector3(c["normal"]), vector3(c["relative_velocity"]),
                                    vector3(c["angular_velocity_i"]), vector3(c["angular_velocity_j"]),
                                    c["radius_i"].as<double>(), c["radius_j"].as<double>(), c["mass_i"].as<double>(),
                                    c["mass_j"].as<double>(), c["time_step"].as<double>());

    const YAML::Node expected = c["expected"];
    const std::vector<double> force_scale(3, expected["force_scale"].as<double>());
    const std::vector<double> torque_scale(3, expected["torque_scale"].as<double>());
    compare(name, "force", out.force.data(), numbers(expected["force"]), force_scale, tolerance, worst);
    compare(name, "torque_i", out.torque_i.data(), numbers(expected["torque_i"]), torque_scale, tolerance, worst);
    compare(name, "torque_j", out.torque_j.data(), numbers(expected["torque_j"]), torque_scale, tolerance, worst);
    const auto history_after = numbers(expected["history"]);
    REQUIRE(history_after.size() == probe.history().size());
    compare(name, "history", probe.history().data(), history_after, numbers(expected["history_scale"]), tolerance, worst);
  }
  MESSAGE(fmt::format("{}: {} cases, worst error {:.3g} of scale ({}), tolerance {:.3g}", file_name, cases.size(), worst.error,
                      worst.where, tolerance));
}

}  // namespace

TEST_SUITE("golden_forces") {
  TEST_CASE("hertz_mindlin matches its golden-force table") { check_golden_file("hertz_mindlin.yaml", 14); }
  TEST_CASE("jkr matches its golden-force table") { check_golden_file("jkr.yaml", 25); }
}
