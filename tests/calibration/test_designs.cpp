// SPDX-License-Identifier: MIT
// Properties of the generated designs: Plackett-Burman orthogonality and balance, Box-Behnken
// run counts, central composite rotatability, Latin hypercube stratification and seeds,
// fractional factorial resolution, and the paper's Table 5 as a valid 12-run PB.

#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <map>
#include <set>

#include "test_support.hpp"
#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/random.hpp"

using namespace tilth::calibration;

namespace {

Eigen::MatrixXd all_columns(const Design& d) {
  Eigen::MatrixXd m(d.runs(), d.factors() + d.dummy.cols());
  m << d.coded, d.dummy;
  return m;
}

std::multiset<std::vector<double>> row_set(const Eigen::MatrixXd& m) {
  std::multiset<std::vector<double>> rows;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    std::vector<double> row(static_cast<std::size_t>(m.cols()));
    for (Eigen::Index c = 0; c < m.cols(); ++c) row[static_cast<std::size_t>(c)] = m(r, c);
    rows.insert(row);
  }
  return rows;
}

// Resolution read off the design matrix itself: the shortest set of columns whose product is
// constant over the runs (a word of the defining relation).
int resolution_from_matrix(const Eigen::MatrixXd& x) {
  const auto k = static_cast<int>(x.cols());
  int best = 0;
  for (unsigned mask = 1; mask < (1u << k); ++mask) {
    Eigen::VectorXd product = Eigen::VectorXd::Ones(x.rows());
    for (int f = 0; f < k; ++f)
      if (mask >> f & 1u) product = product.cwiseProduct(x.col(f));
    if (std::abs(std::abs(product.sum()) - static_cast<double>(x.rows())) < 1e-9) {
      const int length = std::popcount(mask);
      if (best == 0 || length < best) best = length;
    }
  }
  return best;
}

}  // namespace

TEST_SUITE("designs") {
  TEST_CASE("Plackett-Burman designs from the standard generators are orthogonal and balanced") {
    for (int runs : plackett_burman_run_options()) {
      CAPTURE(runs);
      const Design d = plackett_burman(runs - 1, runs, 0);
      CHECK(d.runs() == runs);
      const Eigen::MatrixXd m = all_columns(d);
      CHECK(m.cols() == runs - 1);
      CHECK(columns_balanced(m));
      CHECK(columns_orthogonal(m));
      // With a column of ones the design is a Hadamard matrix: H^T H = N I.
      Eigen::MatrixXd h(runs, runs);
      h << Eigen::VectorXd::Ones(runs), m;
      CHECK((h.transpose() * h - runs * Eigen::MatrixXd::Identity(runs, runs)).cwiseAbs().maxCoeff() == 0.0);
      CHECK(d.coded.row(runs - 1).maxCoeff() == -1.0);  // the closing row of minus signs
    }
  }

  TEST_CASE("Plackett-Burman: factors, dummy columns, centre points, run choice") {
    const Design d = plackett_burman(7, 0, 1);
    CHECK(d.runs() == 13);  // the paper's text: 12 runs + a centre point
    CHECK(d.factors() == 7);
    CHECK(d.dummy.cols() == 4);
    CHECK(d.is_centre_run(12));
    CHECK_FALSE(d.is_centre_run(0));
    CHECK(d.coded.row(12).cwiseAbs().maxCoeff() == 0.0);
    CHECK(plackett_burman(11, 0, 0).runs() == 12);
    CHECK(plackett_burman(12, 0, 0).runs() == 20);
    CHECK(plackett_burman(20, 0, 0).runs() == 24);
    CHECK(plackett_burman(5, 24, 2).runs() == 26);
    CHECK_THROWS_AS(plackett_burman(24, 0, 0), InputError);
    CHECK_THROWS_AS(plackett_burman(7, 16, 0), InputError);
    CHECK_THROWS_AS(plackett_burman(12, 12, 0), InputError);
  }

  TEST_CASE("the paper's Table 5 is a valid 12-run Plackett-Burman arrangement") {
    const CsvTable levels = calibration_test::paper_table("table4_factor_levels.csv");
    const CsvTable table5 = calibration_test::paper_table("table5_plackett_burman.csv");
    std::vector<FactorRange> ranges;
    std::vector<std::string> names;
    for (std::size_t r = 0; r < levels.rows.size(); ++r) {
      names.push_back(levels.rows[r][levels.column("symbol")]);
      ranges.push_back(FactorRange{names.back(), levels.number(r, levels.column("low_level")),
                                   levels.number(r, levels.column("high_level"))});
    }
    const Eigen::MatrixXd coded = actual_to_coded(calibration_test::columns(table5, names), ranges);
    CHECK(coded.rows() == 12);
    CHECK(columns_balanced(coded));
    CHECK(columns_orthogonal(coded));
    // Its 4 unassigned (dummy) columns exist: the 7 columns complete to a 12 x 11 orthogonal array,
    // i.e. a Hadamard matrix, like the generated design.
    const Eigen::MatrixXd dummies = complete_orthogonal_array(coded);
    CHECK(dummies.cols() == 4);
    Eigen::MatrixXd h(12, 12);
    h << Eigen::VectorXd::Ones(12), coded, dummies;
    CHECK((h.transpose() * h - 12.0 * Eigen::MatrixXd::Identity(12, 12)).cwiseAbs().maxCoeff() < 1e-12);
    // A non-orthogonal design is refused.
    Eigen::MatrixXd broken = coded;
    broken(0, 0) = -broken(0, 0);
    CHECK_THROWS_AS(complete_orthogonal_array(broken), InputError);
  }

  TEST_CASE("Box-Behnken run counts match the published designs for 3 to 7 factors") {
    const std::map<int, int> edge_runs = {{3, 12}, {4, 24}, {5, 40}, {6, 48}, {7, 56}};
    for (const auto& entry : edge_runs) {
      const int k = entry.first;  // not a structured binding: clang 14 cannot capture those
      const int edges = entry.second;
      for (int centre : {0, 3, 5}) {
        CAPTURE(k);
        CAPTURE(centre);
        const Design d = box_behnken(k, centre);
        CHECK(d.runs() == edges + centre);
        CHECK(d.factors() == k);
        int centre_rows = 0;
        for (Eigen::Index r = 0; r < d.runs(); ++r) {
          const auto nonzero = (d.coded.row(r).array() != 0.0).count();
          if (nonzero == 0) ++centre_rows;
          else CHECK(nonzero == (k <= 5 ? 2 : 3));
          for (Eigen::Index c = 0; c < k; ++c) CHECK((d.coded(r, c) == -1.0 || d.coded(r, c) == 0.0 || d.coded(r, c) == 1.0));
        }
        CHECK(centre_rows == centre);
        CHECK(columns_orthogonal(d.coded));  // main effects orthogonal
        for (Eigen::Index c = 0; c < k; ++c) CHECK(d.coded.col(c).sum() == 0.0);
      }
      // The full quadratic is estimable from the design (three levels of every factor).
      const Design d = box_behnken(k, 3);
      SeededRandom rng(static_cast<std::uint64_t>(k));
      Eigen::VectorXd y(d.runs());
      for (Eigen::Index r = 0; r < y.size(); ++r) y(r) = rng.uniform();
      std::vector<FactorRange> ranges;
      std::vector<std::string> names;
      for (int f = 0; f < k; ++f) {
        names.push_back(fmt::format("x{}", f + 1));
        ranges.push_back(FactorRange{names.back(), -1.0, 1.0});
      }
      CHECK_NOTHROW(fit_model(ranges, polynomial_terms(static_cast<std::size_t>(k), 2, false), d.coded, y));
    }
    CHECK_THROWS_AS(box_behnken(2, 0), InputError);
    CHECK_THROWS_AS(box_behnken(8, 0), InputError);
  }

  TEST_CASE("the paper's Table 8 is the 4-factor Box-Behnken design with 5 centre points") {
    const CsvTable table8 = calibration_test::paper_table("table8_box_behnken.csv");
    const Eigen::MatrixXd coded = calibration_test::columns(table8, {"x_G", "x_C", "x_E", "x_A"});
    CHECK(row_set(coded) == row_set(box_behnken(4, 5).coded));
  }

  TEST_CASE("central composite designs: face-centred and rotatable") {
    for (int k = 2; k <= 5; ++k) {
      CAPTURE(k);
      const Design face = central_composite(k, ccd_alpha(CcdAlpha::face_centred, k), 4);
      CHECK(face.runs() == (1 << k) + 2 * k + 4);
      CHECK(face.coded.cwiseAbs().maxCoeff() == 1.0);
      const double alpha = ccd_alpha(CcdAlpha::rotatable, k);
      CHECK(alpha == doctest::Approx(std::pow(std::pow(2.0, k), 0.25)));
      const Design rot = central_composite(k, alpha, 3);
      // Rotatable: the full quadratic's prediction variance x'(X'X)^-1 x depends only on the
      // distance from the centre.
      const auto terms = polynomial_terms(static_cast<std::size_t>(k), 2, false);
      const Eigen::MatrixXd x = model_matrix(terms, rot.coded);
      const Eigen::MatrixXd inverse = (x.transpose() * x).inverse();
      SeededRandom rng(99);
      std::vector<double> variances;
      for (int trial = 0; trial < 6; ++trial) {
        Eigen::RowVectorXd direction(k);
        for (int f = 0; f < k; ++f) direction(f) = rng.uniform() - 0.5;
        const Eigen::MatrixXd point = 0.9 * direction / direction.norm();
        const Eigen::RowVectorXd row = model_matrix(terms, point);
        variances.push_back((row * inverse * row.transpose())(0, 0));
      }
      for (double v : variances) CHECK(v == doctest::Approx(variances.front()).epsilon(1e-9));
      // The face-centred design is not rotatable.
      const Eigen::MatrixXd xf = model_matrix(terms, face.coded);
      const Eigen::MatrixXd inverse_f = (xf.transpose() * xf).inverse();
      Eigen::MatrixXd on_axis = Eigen::MatrixXd::Zero(1, k);
      on_axis(0, 0) = 0.9;
      Eigen::MatrixXd diagonal = Eigen::MatrixXd::Constant(1, k, 0.9 / std::sqrt(static_cast<double>(k)));
      const Eigen::RowVectorXd ra = model_matrix(terms, on_axis), rd = model_matrix(terms, diagonal);
      CHECK(std::abs((ra * inverse_f * ra.transpose())(0, 0) - (rd * inverse_f * rd.transpose())(0, 0)) > 1e-3);
    }
  }

  TEST_CASE("Latin hypercube: stratified, seeded, maximin") {
    const int k = 4, n = 20;
    const Design d = latin_hypercube(k, n, 12345, 64);
    CHECK(d.runs() == n);
    CHECK(d.coded.maxCoeff() <= 1.0);
    CHECK(d.coded.minCoeff() >= -1.0);
    for (int f = 0; f < k; ++f) {
      std::set<int> strata;
      for (int r = 0; r < n; ++r) strata.insert(static_cast<int>(std::floor((d.coded(r, f) + 1.0) / 2.0 * n)));
      CHECK(strata.size() == static_cast<std::size_t>(n));  // one point in each of n strata
      CHECK(*strata.begin() == 0);
      CHECK(*strata.rbegin() == n - 1);
    }
    const Design again = latin_hypercube(k, n, 12345, 64);
    CHECK(again.coded == d.coded);  // bit for bit
    const Design other = latin_hypercube(k, n, 54321, 64);
    CHECK_FALSE(other.coded == d.coded);

    // The maximin design spreads its runs better than plain random hypercubes do on average.
    SeededRandom rng(7);
    double plain_mean = 0.0;
    const int trials = 50;
    for (int t = 0; t < trials; ++t) {
      Eigen::MatrixXd x(n, k);
      for (int f = 0; f < k; ++f) {
        std::vector<int> perm(n);
        for (int i = 0; i < n; ++i) perm[static_cast<std::size_t>(i)] = i;
        rng.shuffle(perm);
        for (int i = 0; i < n; ++i) x(i, f) = -1.0 + 2.0 * (perm[static_cast<std::size_t>(i)] + rng.uniform()) / n;
      }
      plain_mean += min_row_distance(x) / trials;
    }
    MESSAGE("LHS 20 x 4: maximin smallest distance " << min_row_distance(d.coded) << ", random mean " << plain_mean);
    CHECK(min_row_distance(d.coded) > plain_mean);
    CHECK_THROWS_AS(latin_hypercube(3, 1, 1, 1), InputError);
  }

  TEST_CASE("full factorials") {
    const Design d = full_factorial(2, 3, 2);
    CHECK(d.runs() == 11);
    std::set<std::vector<double>> distinct;
    for (Eigen::Index r = 0; r < 9; ++r) distinct.insert({d.coded(r, 0), d.coded(r, 1)});
    CHECK(distinct.size() == 9);
    for (const auto& row : distinct)
      for (double v : row) CHECK((v == -1.0 || v == 0.0 || v == 1.0));
    const Design two = full_factorial(5, 2, 0);
    CHECK(two.runs() == 32);
    CHECK(columns_balanced(two.coded));
    CHECK(columns_orthogonal(two.coded));
    CHECK(resolution_from_matrix(two.coded) == 0);  // no defining relation
  }

  TEST_CASE("fractional factorials: balanced, orthogonal, and of the stated resolution") {
    for (int k = 3; k <= 11; ++k) {
      for (int runs : fractional_factorial_run_options(k)) {
        if (runs == (1 << k)) continue;
        CAPTURE(k);
        CAPTURE(runs);
        const Design d = fractional_factorial(k, runs, 0);
        CHECK(d.runs() == runs);
        CHECK(columns_balanced(d.coded));
        CHECK(columns_orthogonal(d.coded));
        CHECK(d.resolution >= 3);
        CHECK(resolution_from_matrix(d.coded) == d.resolution);
        CHECK(row_set(d.coded).size() == static_cast<std::size_t>(runs));
      }
    }
    // Resolutions of well-known fractions (Montgomery, Table 8.14).
    CHECK(fractional_factorial(7, 8, 0).resolution == 3);
    CHECK(fractional_factorial(7, 16, 0).resolution == 4);
    CHECK(fractional_factorial(5, 16, 0).resolution == 5);
    CHECK(fractional_factorial(8, 64, 0).resolution == 5);
    CHECK(fractional_factorial(9, 128, 0).resolution == 6);
    CHECK(fractional_factorial(4, 16, 1).runs() == 17);
    CHECK_THROWS_AS(fractional_factorial(7, 12, 0), InputError);
  }

  TEST_CASE("randomised run order is a seeded permutation") {
    const Design standard = box_behnken(3, 3);
    Design a = standard, b = standard, c = standard;
    randomize_run_order(a, 42);
    randomize_run_order(b, 42);
    randomize_run_order(c, 43);
    CHECK(a.coded == b.coded);
    CHECK_FALSE(a.coded == c.coded);
    CHECK(row_set(a.coded) == row_set(standard.coded));
    for (Eigen::Index r = 0; r < a.runs(); ++r)
      CHECK(a.coded.row(r) == standard.coded.row(a.standard_order[static_cast<std::size_t>(r)] - 1));
  }

  TEST_CASE("coded and actual levels convert both ways") {
    const std::vector<FactorRange> ranges{{"G", 0.2, 0.5}, {"C", 0.02, 0.05}};
    Eigen::MatrixXd coded(3, 2);
    coded << -1, -1, 0, 0, 1, 1;
    const Eigen::MatrixXd actual = coded_to_actual(coded, ranges);
    CHECK(actual(0, 0) == doctest::Approx(0.2));
    CHECK(actual(1, 1) == doctest::Approx(0.035));
    CHECK(actual(2, 0) == doctest::Approx(0.5));
    CHECK((actual_to_coded(actual, ranges) - coded).cwiseAbs().maxCoeff() < 1e-12);
    CHECK_THROWS_AS(coded_to_actual(Eigen::MatrixXd::Zero(2, 3), ranges), InputError);
  }
}
