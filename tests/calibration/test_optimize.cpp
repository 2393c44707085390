// SPDX-License-Identifier: MIT
// Optimisation to a target on models whose solution sets are known in closed form.

#include <doctest/doctest.h>

#include <cmath>

#include "test_support.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/optimize.hpp"
#include "tilth_calibrate/report.hpp"

using namespace tilth::calibration;

namespace {
PolynomialModel model_of(std::string_view spec, std::vector<double> coef, int k) {
  PolynomialModel m;
  std::vector<std::string> names;
  for (int f = 0; f < k; ++f) {
    names.push_back(std::string(1, static_cast<char>('A' + f)));
    m.factors.push_back(FactorRange{names.back(), 0.0, 10.0});
  }
  m.terms = model_terms(spec, names);
  m.coef_coded = std::move(coef);
  m.response_min = -5;
  m.response_max = 5;
  return m;
}
}  // namespace

TEST_SUITE("optimize") {
  TEST_CASE("a plane: the nearest point of x1 + x2 = 0.5 to the centre is (0.25, 0.25)") {
    const PolynomialModel m = model_of("linear", {0.0, 1.0, 1.0}, 2);
    OptimizeOptions o;
    o.target = 0.5;
    o.samples = 8;
    const OptimizeResult r = optimize_to_target(m, o);
    CHECK(r.attainable);
    CHECK(r.box_min == doctest::Approx(-2.0));
    CHECK(r.box_max == doctest::Approx(2.0));
    CHECK(r.choice.coded[0] == doctest::Approx(0.25).epsilon(1e-6));
    CHECK(r.choice.coded[1] == doctest::Approx(0.25).epsilon(1e-6));
    CHECK(r.choice.actual[0] == doctest::Approx(6.25).epsilon(1e-6));
    CHECK(r.choice.distance_to_reference == doctest::Approx(0.25 * std::sqrt(2.0)).epsilon(1e-6));
    CHECK(r.samples.size() == 8);
    for (const auto& p : r.samples) CHECK(p.coded[0] + p.coded[1] == doctest::Approx(0.5).epsilon(1e-7));
  }

  TEST_CASE("the solution set's dimension: a surface inside the range, a corner or an edge at its end") {
    OptimizeOptions o;
    o.samples = 12;
    // x1 + x2 = 2 only at the corner (1, 1); before, "a 1-dimensional surface", and 12 copies asked for silently became one.
    o.target = 2.0;
    const OptimizeResult corner = optimize_to_target(model_of("linear", {0.0, 1.0, 1.0}, 2), o);
    CHECK(corner.attainable);
    CHECK(corner.target_at_range_end);
    CHECK(corner.solution_set_dimension == 0);
    CHECK(corner.samples.size() < 12);
    CHECK(corner.samples_note.find("of the 12 points asked for") != std::string::npos);
    const PolynomialModel plane3 = model_of("linear", {0.0, 1.0, 1.0, 1.0}, 3);
    CHECK(format_optimum(plane3, optimize_to_target(plane3, o), 5).find("reached on a 2-dimensional surface inside the box") !=
          std::string::npos);
    o.target = 3.0;  // the corner of the cube
    const OptimizeResult cube_corner = optimize_to_target(plane3, o);
    CHECK(cube_corner.solution_set_dimension == 0);
    CHECK(format_optimum(plane3, cube_corner, 5).find("the model's maximum over the box, reached on a set of dimension 0 (a point) on the "
                                                      "box's boundary") != std::string::npos);
    // x1 = 1 is an edge of the square: 1-dimensional, but at the range's end.
    o.target = 1.0;
    const OptimizeResult edge = optimize_to_target(model_of("linear", {0.0, 1.0, 0.0}, 2), o);
    CHECK(edge.target_at_range_end);
    CHECK(edge.solution_set_dimension == 1);
    // Without samples asked for the dimension is still measured (it decomposed an empty matrix).
    o.samples = 0;
    o.target = 2.0;
    const OptimizeResult unsampled = optimize_to_target(model_of("linear", {0.0, 1.0, 1.0}, 2), o);
    CHECK(unsampled.samples.empty());
    CHECK(unsampled.solution_set_dimension == 0);
    CHECK(unsampled.extreme_on_boundary);
    // A quadratic's maximum at the centre is inside the box, not on its boundary.
    const PolynomialModel dome = model_of("quadratic", {0.0, 0.0, 0.0, 0.0, -1.0, -1.0}, 2);
    o.target = 0.0;
    const OptimizeResult top = optimize_to_target(dome, o);
    CHECK(top.target_at_range_end);
    CHECK_FALSE(top.extreme_on_boundary);
    CHECK(top.solution_set_dimension == 0);
    CHECK(format_optimum(dome, top, 5).find("the model's maximum over the box, reached on a set of dimension 0 (a point) inside the box") !=
          std::string::npos);
    o.samples = 12;
    o.target = 0.5;
    const OptimizeResult inside = optimize_to_target(model_of("linear", {0.0, 1.0, 1.0}, 2), o);
    CHECK_FALSE(inside.target_at_range_end);
    CHECK(inside.solution_set_dimension == 1);
    CHECK(inside.samples_note.empty());
  }

  TEST_CASE("a model of the intercept alone is no calibration, and says so") {
    const PolynomialModel m = model_of("terms:1", {3.0}, 2);
    OptimizeOptions o;
    for (const double target : {3.0, 4.0}) {
      o.target = target;
      const OptimizeResult r = optimize_to_target(m, o);
      CHECK(r.attainable == (target == 3.0));
      CHECK_MESSAGE(r.rule.find("no factor term (the intercept alone), so every point predicts 3") != std::string::npos, r.rule);
    }
  }

  TEST_CASE("a point on the target scores desirability 1 where a limit is the target") {
    const PolynomialModel m = model_of("linear", {0.0, 1.0, 1.0}, 2);
    OptimizeOptions o;
    o.target = 0.3;  // x1 + x2 = 0.3 holds to rounding only, a hair beyond a limit
    o.lower = 0.3;
    o.upper = 0.3;
    o.samples = 8;
    const OptimizeResult r = optimize_to_target(m, o);
    CHECK(r.choice.desirability == 1.0);
    bool any_off_by_rounding = r.choice.predicted != o.target;
    for (const auto& p : r.samples) {
      CHECK(p.desirability == 1.0);
      any_off_by_rounding = any_off_by_rounding || p.predicted != o.target;
    }
    CHECK(any_off_by_rounding);  // the case this test is for
  }

  TEST_CASE("a sphere: the nearest surface point lies on the ray to the reference") {
    const PolynomialModel m = model_of("terms:A2,B2,C2", {0.0, 1.0, 1.0, 1.0}, 3);
    OptimizeOptions o;
    o.target = 0.25;  // radius 0.5
    o.reference_coded = {0.8, 0.0, 0.0};
    const OptimizeResult r = optimize_to_target(m, o);
    CHECK(r.choice.coded[0] == doctest::Approx(0.5).epsilon(1e-6));
    CHECK(std::abs(r.choice.coded[1]) < 1e-5);
    CHECK(std::abs(r.choice.coded[2]) < 1e-5);
    CHECK(r.reference.predicted == doctest::Approx(0.64));
    for (const auto& p : r.samples) {
      const double radius = std::sqrt(p.coded[0] * p.coded[0] + p.coded[1] * p.coded[1] + p.coded[2] * p.coded[2]);
      CHECK(radius == doctest::Approx(0.5).epsilon(1e-6));
    }
    // A reference already on the surface is its own nearest point.
    o.reference_coded = {0.0, 0.3, 0.4};
    const OptimizeResult on = optimize_to_target(m, o);
    CHECK(on.choice.distance_to_reference < 1e-6);
  }

  TEST_CASE("a reference outside the box: the choice is the nearest point of the solution set inside it") {
    // x1 + x2 = 0.5 crosses the box from (1, -0.5) to (-0.5, 1); from (3, -2) the line's nearest
    // point (2.75, -2.25) lies outside, so the box's end of the line is the choice.
    const PolynomialModel m = model_of("linear", {0.0, 1.0, 1.0}, 2);
    OptimizeOptions o;
    o.target = 0.5;
    o.reference_coded = {3.0, -2.0};
    const OptimizeResult r = optimize_to_target(m, o);
    CHECK(r.choice.coded[0] == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(r.choice.coded[1] == doctest::Approx(-0.5).epsilon(1e-6));
    for (const auto& p : r.samples)
      for (const double x : p.coded) CHECK(std::abs(x) <= 1.0 + 1e-9);
  }

  TEST_CASE("an unreachable target is reported, with the closest point of the box") {
    const PolynomialModel m = model_of("linear", {1.0, 2.0, -1.0}, 2);
    OptimizeOptions o;
    o.target = 10.0;
    const OptimizeResult r = optimize_to_target(m, o);
    CHECK_FALSE(r.attainable);
    CHECK(r.box_max == doctest::Approx(4.0));
    CHECK(r.choice.coded[0] == doctest::Approx(1.0));
    CHECK(r.choice.coded[1] == doctest::Approx(-1.0));
    CHECK(r.samples.empty());
    CHECK(r.rule.find("outside") != std::string::npos);
  }

  TEST_CASE("an unreachable target: factors the model leaves out stay at the reference, not where a search left them") {
    // A reduced model that kept only C: A and B do not move the prediction.
    const PolynomialModel m = model_of("terms:C,C2", {0.0, 1.0, 0.5}, 3);
    OptimizeOptions o;
    for (const double target : {100.0, -100.0}) {
      o.target = target;
      o.reference_coded = {};
      OptimizeResult r = optimize_to_target(m, o);
      CHECK_FALSE(r.attainable);
      CHECK(r.choice.coded[0] == 0.0);
      CHECK(r.choice.coded[1] == 0.0);
      CHECK(r.choice.coded[2] == doctest::Approx(target > 0 ? 1.0 : -1.0));
      o.reference_coded = {0.3, -0.4, 0.0};
      r = optimize_to_target(m, o);
      CHECK(r.choice.coded[0] == 0.3);
      CHECK(r.choice.coded[1] == -0.4);
      o.reference_coded = {2.0, -0.4, 0.0};  // outside the box: its nearest point in it
      CHECK(optimize_to_target(m, o).choice.coded[0] == 1.0);
    }
  }

  TEST_CASE("Design-Expert's target desirability") {
    TargetDesirability d{36.0, 30.0, 40.0, 1.0, 1.0};
    CHECK(d(36.0) == 1.0);
    CHECK(d(33.0) == doctest::Approx(0.5));
    CHECK(d(38.0) == doctest::Approx(0.5));
    CHECK(d(29.0) == 0.0);
    CHECK(d(41.0) == 0.0);
    d.weight_below = 2.0;
    CHECK(d(33.0) == doctest::Approx(0.25));
    const PolynomialModel m = model_of("linear", {0.0, 1.0}, 1);
    OptimizeOptions o;
    o.target = 0.5;
    o.lower = 1.0;
    o.upper = 2.0;
    CHECK_THROWS_AS(optimize_to_target(m, o), InputError);
  }
}
