// SPDX-License-Identifier: MIT
// The experiments' parameters: defaults and derived values, the paper's factor letters, and
// errors that name the key and its valid range.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/soil_model.hpp"

namespace ex = tilth::experiments;

namespace {
ex::ResolvedParameters resolve(const std::string& experiment, const ex::ParameterSet& set = {}) {
  return ex::resolve_parameters(experiment, set);
}
}  // namespace

TEST_SUITE("experiments") {
  TEST_CASE("defaults are the paper's optimum and Table 3, with the letters of Table 4") {
    const auto p = resolve("repose-funnel");
    CHECK(p.number("surface_energy") == 0.400);         // G
    CHECK(p.number("soil_rolling_friction") == 0.040);  // C
    CHECK(p.number("steel_friction") == 0.404);         // E
    CHECK(p.number("soil_restitution") == 0.522);       // A
    CHECK(p.number("soil_friction") == 0.6);            // B
    CHECK(p.number("steel_restitution") == 0.5);        // D
    CHECK(p.number("steel_rolling_friction") == 0.2);   // F
    CHECK(p.number("particle_radius") == 1.5e-3);
    CHECK(p.number("soil_density") == 2610.0);
    CHECK(p.number("soil_shear_modulus") == 1.15e7);
    CHECK(p.number("soil_poisson_ratio") == 0.41);
    CHECK(p.number("steel_density") == 7865.0);
    CHECK(p.number("steel_shear_modulus") == 7.9e10);
    CHECK(p.number("steel_poisson_ratio") == 0.3);
    const std::pair<const char*, const char*> letters[] = {{"A", "soil_restitution"}, {"B", "soil_friction"},
                                                           {"C", "soil_rolling_friction"}, {"D", "steel_restitution"},
                                                           {"E", "steel_friction"}, {"F", "steel_rolling_friction"},
                                                           {"G", "surface_energy"}};
    for (const auto& [letter, key] : letters) CHECK(p.spec(key).paper_symbol == letter);
    CHECK_FALSE(p.given("surface_energy"));
  }

  TEST_CASE("scale sets the size of each experiment; explicit counts win") {
    CHECK(resolve("repose-funnel").integer("particles") == 24000);
    CHECK(resolve("repose-funnel", ex::ParameterSet().set("scale", 0.125)).integer("particles") == 3000);
    CHECK(resolve("repose-funnel", ex::ParameterSet().set("scale", 0.125).set("particles", 500.0)).integer("particles") == 500);
    const auto rod = resolve("rod-drop", ex::ParameterSet().set("scale", 0.125));
    CHECK(rod.number("container_diameter") == doctest::Approx(0.03));  // 0.06 x 0.125^(1/3)
    CHECK(rod.number("bed_depth") == doctest::Approx(0.025));
    CHECK(resolve("slope-friction").integer("lump_particles") == 200);
    CHECK(resolve("slope-friction", ex::ParameterSet().set("scale", 8.0)).number("lump_diameter") == doctest::Approx(0.036));
  }

  TEST_CASE("derived defaults follow the keys they come from") {
    const auto rod = resolve("rod-drop", ex::ParameterSet().set("steel_friction", 0.55));
    CHECK(rod.number("container_friction") == 0.55);
    CHECK(rod.number("container_restitution") == rod.number("steel_restitution"));
    const auto own = resolve("rod-drop", ex::ParameterSet().set("steel_friction", 0.55).set("container_friction", "0.3"));
    CHECK(own.number("container_friction") == 0.3);
    CHECK(own.given("container_friction"));
    const auto funnel = resolve("repose-funnel", ex::ParameterSet().set("particle_radius", 2e-3));
    CHECK(funnel.number("toe_exclusion_height") == doctest::Approx(8e-3));  // two diameters
  }

  TEST_CASE("conditions are the series keys of the observable file") {
    const auto funnel = resolve("repose-funnel", ex::ParameterSet().set("particles", 3000.0));
    const auto conditions = funnel.conditions();
    REQUIRE(conditions.size() == 2);
    CHECK(conditions[0].first == "particles");
    CHECK(std::get<double>(conditions[0].second) == 3000.0);
    CHECK(conditions[1].first == "outlet_height");
    CHECK(resolve("rod-drop").conditions().front().first == "drop_height");
    CHECK(resolve("slope-friction").conditions().front().first == "tilt_rate");
  }

  TEST_CASE("an unknown key is an error that names it and suggests the nearest") {
    CHECK_THROWS_WITH_AS(resolve("repose-funnel", ex::ParameterSet().set("partcles", 100.0)),
                         doctest::Contains("unknown parameter 'partcles' (did you mean 'particles'?)"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("rod-drop", ex::ParameterSet().set("tilt_rate", 1.0)), doctest::Contains("valid keys: scale,"),
                         ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("pile-of-sand"), doctest::Contains("the experiments are: repose-funnel, rod-drop, slope-friction"),
                         tilth::Error);
    CHECK_THROWS_WITH_AS(ex::ParameterSet().assign("no_equals_sign"), doctest::Contains("expected key=value"), ex::ParameterError);
    // A key given twice (--set k=1 --set k=2) is a slip, not an override.
    CHECK_THROWS_WITH_AS(ex::ParameterSet().assign("soil_friction=99").assign("soil_friction=0.5"),
                         doctest::Contains("'soil_friction=0.5': soil_friction is given twice"), ex::ParameterError);
  }

  TEST_CASE("a value out of range names the key and the valid range") {
    CHECK_THROWS_WITH_AS(resolve("repose-funnel", ex::ParameterSet().set("soil_restitution", 0.0)),
                         doctest::Contains("soil_restitution: 0 is out of range; valid: 0 < soil_restitution <= 1"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("repose-funnel", ex::ParameterSet().set("soil_restitution", "1.5")),
                         doctest::Contains("valid: 0 < soil_restitution <= 1"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("slope-friction", ex::ParameterSet().set("tilt_rate", "fast")),
                         doctest::Contains("tilt_rate: expected a number (deg/s), got 'fast'"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("repose-funnel", ex::ParameterSet().set("particles", 12.5)),
                         doctest::Contains("particles: 12.5 is not a whole number"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("repose-funnel", ex::ParameterSet().set("scale", 1e-5)),
                         doctest::Contains("particles (derived from scale): 0 is out of range; valid: particles is a whole number in 10 .."),
                         ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("rod-drop", ex::ParameterSet().set("container_material", "steel")),
                         doctest::Contains("'steel' is not a valid choice; valid: container_material is one of: glass, 65mn"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("rod-drop", ex::ParameterSet().set("container_material", 2.0)),
                         doctest::Contains("container_material: expected one of the listed choices, got the number 2"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("repose-funnel", ex::ParameterSet().set("gravity", "nan")), doctest::Contains("gravity: nan is not finite"),
                         ex::ParameterError);
  }

  TEST_CASE("checks that involve several keys say which") {
    // Checked before the bed is poured and settled (it was found only after the drop phase).
    CHECK_THROWS_WITH_AS(
        resolve("rod-drop", ex::ParameterSet().set("release", "full_height").set("drop_height", 2.0).set("max_drop_time", 0.5)),
        doctest::Contains("max_drop_time (0.5 s) is not longer than the free fall from drop_height (2 m), 0.6386 s"), ex::ParameterError);
    CHECK_NOTHROW(resolve("rod-drop", ex::ParameterSet().set("release", "near_surface").set("drop_height", 2.0).set("max_drop_time", 0.5)));
    CHECK_THROWS_WITH_AS(resolve("repose-funnel", ex::ParameterSet().set("fit_window_low", 0.8).set("fit_window_high", 0.5)),
                         doctest::Contains("fit_window_low (0.8) must be below fit_window_high (0.5)"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("repose-funnel", ex::ParameterSet().set("funnel_outlet_diameter", 0.005)),
                         doctest::Contains("funnel_outlet_diameter (0.005 m) must exceed two sphere diameters"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("slope-friction", ex::ParameterSet().set("initial_angle", 30.0).set("max_angle", 25.0)),
                         doctest::Contains("initial_angle (30 deg) must be below max_angle (25 deg)"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("rod-drop", ex::ParameterSet().set("sieve_classes", "0.002:0.003:1")),
                         doctest::Contains("sieve_classes is given but size_distribution is fixed"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("rod-drop", ex::ParameterSet().set("size_distribution", "sieve").set("sieve_classes", "2:3:1")),
                         doctest::Contains("a diameter above 0.05 m (did you give millimetres?)"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("rod-drop", ex::ParameterSet().set("size_distribution", "sieve").set("sieve_classes", "0.002;0.003")),
                         doctest::Contains("item '0.002'"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(resolve("rod-drop", ex::ParameterSet().set("size_distribution", "sieve")), doctest::Contains("needs sieve_classes"),
                         ex::ParameterError);
  }

  TEST_CASE("a sieve table gives its mean sphere by number") {
    // Two classes of equal mass, fixed diameters 2 mm and 4 mm: eight times as many small spheres.
    const auto p = resolve("slope-friction", ex::ParameterSet().set("size_distribution", "sieve").set("sieve_classes", "0.002:0.002:0.5; 0.004:0.004:0.5"));
    const auto sizes = ex::particle_sizes(p);
    CHECK(sizes.min_radius() == doctest::Approx(1e-3));
    CHECK(sizes.max_radius() == doctest::Approx(2e-3));
    const double small = std::numbers::pi / 6 * 8e-9, large = std::numbers::pi / 6 * 64e-9;
    CHECK(ex::mean_sphere_volume(sizes) == doctest::Approx((8.0 * small + large) / 9.0));
    CHECK(ex::mean_sphere_radius(sizes) == doctest::Approx((8.0 * 1e-3 + 2e-3) / 9.0));
  }

  TEST_CASE("the scene hash changes with every parameter but not with the seed or the spelling of a value") {
    const auto base = ex::scene_hash(resolve("rod-drop"));
    CHECK(base.rfind("fnv1a64:", 0) == 0);
    CHECK(base.size() == 8 + 16);
    CHECK(ex::scene_hash(resolve("rod-drop")) == base);
    CHECK(ex::scene_hash(resolve("rod-drop", ex::ParameterSet().set("drop_height", "0.150"))) == base);  // same value
    CHECK(ex::scene_hash(resolve("rod-drop", ex::ParameterSet().set("drop_height", 0.1))) != base);
    CHECK(ex::scene_hash(resolve("rod-drop", ex::ParameterSet().set("surface_energy", 0.41))) != base);
    CHECK(ex::scene_hash(resolve("slope-friction")) != base);
    CHECK(ex::fnv1a64_hex("") == "cbf29ce484222325");  // the FNV-1a offset basis
    CHECK(ex::fnv1a64_hex("a") == "af63dc4c8601ec8c");  // published FNV-1a 64 test vector
  }

  TEST_CASE("the help text lists every key with its default and range") {
    const auto text = ex::describe_parameters(ex::experiment_definition("repose-funnel").parameters());
    CHECK(text.find("particles") != std::string::npos);
    CHECK(text.find("round(24000 x scale)") != std::string::npos);
    CHECK(text.find("[paper factor G]") != std::string::npos);
    CHECK(text.find("0 < soil_restitution <= 1") != std::string::npos);
  }
}
