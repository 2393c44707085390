// SPDX-License-Identifier: MIT
#include "tilth_calibrate/design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <map>

#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/random.hpp"

namespace tilth::calibration {
namespace {

void require_factors(int factors, int min, int max, std::string_view design) {
  if (factors < min || factors > max)
    throw InputError(fmt::format("{} designs take {} to {} factors, not {}", design, min, max, factors));
}

void require_centre_points(int centre_points) {
  if (centre_points < 0) throw InputError("the number of centre points cannot be negative");
}

std::vector<int> iota_order(Eigen::Index n) {
  std::vector<int> order(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i + 1);
  return order;
}

// Letters of the classical factor names, without I (it would read as the identity).
constexpr std::string_view classical_letters = "ABCDEFGHJKLMNOPQRSTUVWXYZ";

}  // namespace

bool Design::is_centre_run(Eigen::Index row) const {
  const bool coded_zero = coded.row(row).cwiseAbs().maxCoeff() == 0.0;
  const bool dummy_zero = dummy.cols() == 0 || dummy.row(row).cwiseAbs().maxCoeff() == 0.0;
  return coded_zero && dummy_zero;
}

Design with_centre_points(Design design, int centre_points) {
  require_centre_points(centre_points);
  if (centre_points == 0) return design;
  const Eigen::Index n = design.runs();
  Eigen::MatrixXd coded = Eigen::MatrixXd::Zero(n + centre_points, design.factors());
  coded.topRows(n) = design.coded;
  Eigen::MatrixXd dummy = Eigen::MatrixXd::Zero(n + centre_points, design.dummy.cols());
  if (design.dummy.cols() > 0) dummy.topRows(n) = design.dummy;
  design.coded = std::move(coded);
  design.dummy = std::move(dummy);
  const int next = design.standard_order.empty()
                       ? 1
                       : *std::max_element(design.standard_order.begin(), design.standard_order.end()) + 1;
  for (int c = 0; c < centre_points; ++c) design.standard_order.push_back(next + c);
  design.description += fmt::format(", {} centre point{}", centre_points, centre_points == 1 ? "" : "s");
  return design;
}

// ------------------------------------------------------------------ Plackett-Burman

std::vector<int> plackett_burman_run_options() { return {12, 20, 24}; }

Design plackett_burman(int factors, int runs, int centre_points) {
  require_factors(factors, 1, 23, "Plackett-Burman");
  require_centre_points(centre_points);
  // Plackett & Burman (1946), first rows of the cyclic designs.
  static const std::map<int, std::string_view> generators = {
      {12, "++-+++---+-"},
      {20, "++--++++-+-+----++-"},
      {24, "+++++-+-++--++--+-+----"},
  };
  if (runs == 0) {
    for (int n : plackett_burman_run_options())
      if (n - 1 >= factors) {
        runs = n;
        break;
      }
  }
  const auto it = generators.find(runs);
  if (it == generators.end())
    throw InputError(fmt::format("Plackett-Burman designs here have 12, 20 or 24 runs, not {}", runs));
  if (factors > runs - 1)
    throw InputError(fmt::format("a {}-run Plackett-Burman design has room for {} factors, not {}",
                                 runs, runs - 1, factors));
  const std::string_view g = it->second;
  const int m = runs - 1;
  Eigen::MatrixXd full(runs, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) full(i, j) = g[static_cast<std::size_t>(((j - i) % m + m) % m)] == '+' ? 1.0 : -1.0;
  full.row(m).setConstant(-1.0);

  Design d;
  d.coded = full.leftCols(factors);
  d.dummy = full.rightCols(m - factors);
  d.standard_order = iota_order(runs);
  d.description = fmt::format("Plackett-Burman, {} runs, {} factor{} + {} dummy column{}", runs, factors,
                              factors == 1 ? "" : "s", m - factors, m - factors == 1 ? "" : "s");
  return with_centre_points(std::move(d), centre_points);
}

// ------------------------------------------------------------------ Box-Behnken

Design box_behnken(int factors, int centre_points) {
  require_factors(factors, 3, 7, "Box-Behnken");
  require_centre_points(centre_points);
  // Each block: the factors that move together through all their +-1 combinations.
  std::vector<std::vector<int>> blocks;
  if (factors <= 5) {
    for (int a = 0; a < factors; ++a)
      for (int b = a + 1; b < factors; ++b) blocks.push_back({a, b});
  } else if (factors == 6) {
    // Box & Behnken (1960), six factors: a partially balanced design in blocks of three.
    blocks = {{0, 1, 3}, {1, 2, 4}, {2, 3, 5}, {0, 3, 4}, {1, 4, 5}, {0, 2, 5}};
  } else {
    // Seven factors: the balanced incomplete block design of seven blocks of three.
    blocks = {{3, 4, 5}, {0, 5, 6}, {1, 4, 6}, {0, 1, 3}, {2, 3, 6}, {0, 2, 4}, {1, 2, 5}};
  }
  std::vector<Eigen::RowVectorXd> rows;
  for (const auto& block : blocks) {
    const int combos = 1 << block.size();
    for (int c = 0; c < combos; ++c) {
      Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(factors);
      for (std::size_t i = 0; i < block.size(); ++i) r(block[i]) = (c >> i) & 1 ? 1.0 : -1.0;
      rows.push_back(r);
    }
  }
  Design d;
  d.coded.resize(static_cast<Eigen::Index>(rows.size()), factors);
  for (std::size_t i = 0; i < rows.size(); ++i) d.coded.row(static_cast<Eigen::Index>(i)) = rows[i];
  d.standard_order = iota_order(d.coded.rows());
  d.description = fmt::format("Box-Behnken, {} factors, {} edge runs", factors, rows.size());
  return with_centre_points(std::move(d), centre_points);
}

// ------------------------------------------------------------------ central composite

double ccd_alpha(CcdAlpha kind, int factors) {
  switch (kind) {
    case CcdAlpha::face_centred: return 1.0;
    case CcdAlpha::rotatable: return std::pow(std::ldexp(1.0, factors), 0.25);
    case CcdAlpha::spherical: return std::sqrt(static_cast<double>(factors));
  }
  return 1.0;
}

Design central_composite(int factors, double alpha, int centre_points) {
  require_factors(factors, 2, 10, "Central composite");
  require_centre_points(centre_points);
  if (!(alpha > 0.0) || !std::isfinite(alpha))
    throw InputError(fmt::format("the axial distance alpha must be positive, not {}", alpha));
  const Design core = full_factorial(factors, 2, 0);
  const Eigen::Index nf = core.runs();
  Design d;
  d.coded = Eigen::MatrixXd::Zero(nf + 2 * factors, factors);
  d.coded.topRows(nf) = core.coded;
  for (int f = 0; f < factors; ++f) {
    d.coded(nf + 2 * f, f) = -alpha;
    d.coded(nf + 2 * f + 1, f) = alpha;
  }
  d.standard_order = iota_order(d.coded.rows());
  d.description = fmt::format("Central composite, {} factors, alpha = {:.4g}, {} factorial + {} axial runs",
                              factors, alpha, nf, 2 * factors);
  return with_centre_points(std::move(d), centre_points);
}

// ------------------------------------------------------------------ Latin hypercube

namespace {

// Morris & Mitchell's phi_p: a smooth stand-in for the smallest distance (lower is better).
double phi_p(const Eigen::MatrixXd& x, double p = 15.0) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = i + 1; j < x.rows(); ++j) {
      const double d = (x.row(i) - x.row(j)).norm();
      sum += std::pow(std::max(d, 1e-300), -p);
    }
  return std::pow(sum, 1.0 / p);
}

}  // namespace

Design latin_hypercube(int factors, int runs, std::uint64_t seed, int candidates) {
  require_factors(factors, 1, 100, "Latin hypercube");
  if (runs < 2 || runs > 10000) throw InputError(fmt::format("a Latin hypercube needs 2 to 10000 runs, not {}", runs));
  // Each candidate costs one pass over all pairs of runs; keep the whole search to a few
  // seconds at most, however many runs are asked for.
  const double pair_work = 0.5 * runs * runs * factors;
  candidates = std::clamp(candidates, 1, static_cast<int>(std::max(1.0, 2.0e8 / pair_work)));
  SeededRandom rng(seed);
  auto random_hypercube = [&] {
    Eigen::MatrixXd x(runs, factors);
    std::vector<int> strata(static_cast<std::size_t>(runs));
    for (int f = 0; f < factors; ++f) {
      for (int i = 0; i < runs; ++i) strata[static_cast<std::size_t>(i)] = i;
      rng.shuffle(strata);
      for (int i = 0; i < runs; ++i)
        x(i, f) = -1.0 + 2.0 * (strata[static_cast<std::size_t>(i)] + rng.uniform()) / runs;
    }
    return x;
  };
  Eigen::MatrixXd best = random_hypercube();
  double best_phi = phi_p(best);
  for (int c = 1; c < candidates; ++c) {
    Eigen::MatrixXd x = random_hypercube();
    const double phi = phi_p(x);
    if (phi < best_phi) {
      best = std::move(x);
      best_phi = phi;
    }
  }
  // Swapping two runs' values in one column keeps every column stratified.
  const int swaps = static_cast<int>(std::clamp(2.0e7 / std::max(pair_work, 1.0), 0.0, 2000.0));
  for (int s = 0; s < swaps; ++s) {
    const auto f = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(factors)));
    const auto i = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(runs)));
    const auto j = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(runs)));
    if (i == j) continue;
    std::swap(best(i, f), best(j, f));
    const double phi = phi_p(best);
    if (phi < best_phi)
      best_phi = phi;
    else
      std::swap(best(i, f), best(j, f));
  }
  Design d;
  d.coded = std::move(best);
  d.standard_order = iota_order(runs);
  d.description = fmt::format("Latin hypercube (maximin), {} runs, {} factors, seed {}", runs, factors, seed);
  return d;
}

// ------------------------------------------------------------------ factorials

Design full_factorial(int factors, int levels, int centre_points) {
  require_factors(factors, 1, 20, "Full factorial");
  require_centre_points(centre_points);
  if (levels < 2 || levels > 9) throw InputError(fmt::format("factorial levels must be 2 to 9, not {}", levels));
  double total = std::pow(static_cast<double>(levels), factors);
  if (total > 1.0e6) throw InputError(fmt::format("a {}^{} factorial has too many runs", levels, factors));
  const auto n = static_cast<Eigen::Index>(total);
  Design d;
  d.coded.resize(n, factors);
  for (Eigen::Index r = 0; r < n; ++r) {
    Eigen::Index rest = r;
    for (int f = 0; f < factors; ++f) {
      const Eigen::Index level = rest % levels;
      rest /= levels;
      d.coded(r, f) = -1.0 + 2.0 * static_cast<double>(level) / (levels - 1);
    }
  }
  d.standard_order = iota_order(n);
  d.description = fmt::format("Full factorial {}^{}, {} runs", levels, factors, n);
  return with_centre_points(std::move(d), centre_points);
}

namespace {

struct FractionEntry {
  int factors;
  int runs;
  int resolution;  // as tabulated; the tests recompute it from the generators
  std::vector<std::string_view> generators;  // words in the base factors, one per added factor
};

// Montgomery, Design and Analysis of Experiments, Table 8.14 (minimum aberration designs).
const std::vector<FractionEntry>& fraction_table() {
  static const std::vector<FractionEntry> table = {
      {3, 4, 3, {"AB"}},
      {4, 8, 4, {"ABC"}},
      {5, 16, 5, {"ABCD"}},
      {5, 8, 3, {"AB", "AC"}},
      {6, 32, 6, {"ABCDE"}},
      {6, 16, 4, {"ABC", "BCD"}},
      {6, 8, 3, {"AB", "AC", "BC"}},
      {7, 64, 7, {"ABCDEF"}},
      {7, 32, 4, {"ABCD", "ABDE"}},
      {7, 16, 4, {"ABC", "BCD", "ACD"}},
      {7, 8, 3, {"AB", "AC", "BC", "ABC"}},
      {8, 64, 5, {"ABCD", "ABEF"}},
      {8, 32, 4, {"ABC", "ABD", "BCDE"}},
      {8, 16, 4, {"BCD", "ACD", "ABC", "ABD"}},
      {9, 128, 6, {"ACDFG", "BCEFG"}},
      {9, 64, 4, {"ABCD", "ACEF", "CDEF"}},
      {9, 32, 4, {"BCDE", "ACDE", "ABDE", "ABCE"}},
      {9, 16, 3, {"ABC", "BCD", "ACD", "ABD", "ABCD"}},
      {10, 128, 5, {"ABCG", "BCDE", "ACDF"}},
      {10, 64, 4, {"BCDF", "ACDF", "ABDE", "ABCE"}},
      {10, 32, 4, {"ABCD", "ABCE", "ABDE", "ACDE", "BCDE"}},
      {10, 16, 3, {"ABC", "BCD", "ACD", "ABD", "ABCD", "AB"}},
      {11, 64, 4, {"CDE", "ABCD", "ABF", "BDEF", "ADEF"}},
      {11, 32, 4, {"ABC", "BCD", "CDE", "ACD", "ADE", "BDE"}},
      {11, 16, 3, {"ABC", "BCD", "ACD", "ABD", "ABCD", "AB", "AC"}},
  };
  return table;
}

std::vector<int> word_indices(std::string_view word) {
  std::vector<int> out;
  for (char c : word) out.push_back(static_cast<int>(classical_letters.find(c)));
  return out;
}

}  // namespace

int resolution_of_generators(const std::vector<std::vector<int>>& words) {
  if (words.empty()) return 0;
  // Words of the defining relation: products (symmetric differences) of generator words.
  std::vector<std::uint64_t> masks;
  for (const auto& w : words) {
    std::uint64_t m = 0;
    for (int f : w) m ^= std::uint64_t{1} << f;
    masks.push_back(m);
  }
  int resolution = std::numeric_limits<int>::max();
  const std::size_t subsets = std::size_t{1} << masks.size();
  for (std::size_t s = 1; s < subsets; ++s) {
    std::uint64_t m = 0;
    for (std::size_t i = 0; i < masks.size(); ++i)
      if (s >> i & 1) m ^= masks[i];
    resolution = std::min(resolution, std::popcount(m));
  }
  return resolution;
}

std::vector<int> fractional_factorial_run_options(int factors) {
  std::vector<int> runs;
  for (const auto& e : fraction_table())
    if (e.factors == factors) runs.push_back(e.runs);
  if (factors >= 1 && factors <= 20) runs.push_back(1 << factors);
  std::sort(runs.begin(), runs.end());
  return runs;
}

Design fractional_factorial(int factors, int runs, int centre_points) {
  require_factors(factors, 1, 20, "Two-level factorial");
  if (factors <= 20 && runs == (1 << factors)) {
    Design d = full_factorial(factors, 2, centre_points);
    d.resolution = 0;
    return d;
  }
  const FractionEntry* entry = nullptr;
  for (const auto& e : fraction_table())
    if (e.factors == factors && e.runs == runs) entry = &e;
  if (!entry) {
    std::string options;
    for (int r : fractional_factorial_run_options(factors)) {
      if (!options.empty()) options += ", ";
      options += std::to_string(r);
    }
    throw InputError(fmt::format("no two-level fractional factorial with {} runs for {} factors (available: {})",
                                 runs, factors, options));
  }
  const int p = static_cast<int>(entry->generators.size());
  const int base = factors - p;
  const Design core = full_factorial(base, 2, 0);
  Design d;
  d.coded.resize(core.runs(), factors);
  d.coded.leftCols(base) = core.coded;
  std::vector<std::vector<int>> words;
  for (int g = 0; g < p; ++g) {
    std::vector<int> word = word_indices(entry->generators[static_cast<std::size_t>(g)]);
    Eigen::VectorXd column = Eigen::VectorXd::Ones(core.runs());
    std::string text;
    for (int f : word) {
      column = column.cwiseProduct(core.coded.col(f));
      if (!text.empty()) text += '*';
      text += fmt::format("x{}", f + 1);
    }
    d.coded.col(base + g) = column;
    d.generators.push_back(fmt::format("x{} = {}", base + g + 1, text));
    word.push_back(base + g);
    words.push_back(std::move(word));
  }
  d.resolution = resolution_of_generators(words);
  d.standard_order = iota_order(d.coded.rows());
  d.description = fmt::format("Fractional factorial 2^({}-{}), {} runs, resolution {}", factors, p, runs, d.resolution);
  return with_centre_points(std::move(d), centre_points);
}

// ------------------------------------------------------------------ run order and coding

void randomize_run_order(Design& design, std::uint64_t seed) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(design.runs()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
  SeededRandom rng(seed);
  rng.shuffle(order);
  Eigen::MatrixXd coded(design.coded.rows(), design.coded.cols());
  Eigen::MatrixXd dummy(design.dummy.rows(), design.dummy.cols());
  std::vector<int> standard(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    coded.row(r) = design.coded.row(order[i]);
    if (design.dummy.cols() > 0) dummy.row(r) = design.dummy.row(order[i]);
    standard[i] = design.standard_order[static_cast<std::size_t>(order[i])];
  }
  design.coded = std::move(coded);
  design.dummy = std::move(dummy);
  design.standard_order = std::move(standard);
  design.description += fmt::format(", run order randomised (seed {})", seed);
}

Eigen::MatrixXd coded_to_actual(const Eigen::MatrixXd& coded, std::span<const FactorRange> factors) {
  if (static_cast<std::size_t>(coded.cols()) != factors.size())
    throw InputError(fmt::format("the design has {} factors but {} ranges were given", coded.cols(), factors.size()));
  Eigen::MatrixXd actual(coded.rows(), coded.cols());
  for (Eigen::Index f = 0; f < coded.cols(); ++f)
    for (Eigen::Index r = 0; r < coded.rows(); ++r)
      actual(r, f) = factors[static_cast<std::size_t>(f)].to_actual(coded(r, f));
  return actual;
}

Eigen::MatrixXd actual_to_coded(const Eigen::MatrixXd& actual, std::span<const FactorRange> factors) {
  if (static_cast<std::size_t>(actual.cols()) != factors.size())
    throw InputError(fmt::format("the data have {} factors but {} ranges were given", actual.cols(), factors.size()));
  Eigen::MatrixXd coded(actual.rows(), actual.cols());
  for (Eigen::Index f = 0; f < actual.cols(); ++f)
    for (Eigen::Index r = 0; r < actual.rows(); ++r)
      coded(r, f) = factors[static_cast<std::size_t>(f)].to_coded(actual(r, f));
  return coded;
}

// ------------------------------------------------------------------ two-level properties

bool columns_balanced(const Eigen::MatrixXd& x, double tolerance) {
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    for (Eigen::Index r = 0; r < x.rows(); ++r)
      if (std::abs(std::abs(x(r, c)) - 1.0) > tolerance) return false;
    if (std::abs(x.col(c).sum()) > tolerance) return false;
  }
  return true;
}

bool columns_orthogonal(const Eigen::MatrixXd& x, double tolerance) {
  const Eigen::MatrixXd gram = x.transpose() * x;
  for (Eigen::Index i = 0; i < gram.rows(); ++i)
    for (Eigen::Index j = 0; j < i; ++j)
      if (std::abs(gram(i, j)) > tolerance * std::sqrt(gram(i, i) * gram(j, j)) + tolerance) return false;
  return true;
}

double min_row_distance(const Eigen::MatrixXd& x) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = i + 1; j < x.rows(); ++j) best = std::min(best, (x.row(i) - x.row(j)).norm());
  return best;
}

Eigen::MatrixXd complete_orthogonal_array(const Eigen::MatrixXd& given) {
  const Eigen::Index n = given.rows();
  if (n < 4 || n > 24 || n % 4 != 0)
    throw InputError(fmt::format("completing a two-level orthogonal array needs 4 to 24 runs, a multiple of 4, not {}", n));
  if (!columns_balanced(given) || !columns_orthogonal(given))
    throw InputError("the design's columns are not balanced, orthogonal +-1 columns");
  const Eigen::Index wanted = n - 1 - given.cols();
  if (wanted < 0) throw InputError("the design has more columns than runs - 1");

  // Bit r set = +1 in run r. A column and its negative carry the same effect, so fix run 0 at +1.
  std::vector<std::uint32_t> given_masks;
  for (Eigen::Index c = 0; c < given.cols(); ++c) {
    std::uint32_t m = 0;
    for (Eigen::Index r = 0; r < n; ++r)
      if (given(r, c) > 0) m |= std::uint32_t{1} << r;
    given_masks.push_back(m);
  }
  const auto half = static_cast<int>(n / 2);
  const std::uint32_t all = n == 32 ? ~0u : (std::uint32_t{1} << n) - 1;
  // Two balanced +-1 columns are orthogonal when they agree in exactly n/2 runs.
  auto orthogonal = [&](std::uint32_t a, std::uint32_t b) { return std::popcount(~(a ^ b) & all) == half; };
  std::vector<std::uint32_t> candidates;
  for (std::uint32_t m = 1; m <= all; m += 2) {  // run 0 is +1
    if (std::popcount(m) != half) continue;
    bool ok = true;
    for (std::uint32_t g : given_masks) ok = ok && orthogonal(m, g) && m != g && m != (~g & all);
    if (ok) candidates.push_back(m);
  }
  // Depth-first search for `wanted` mutually orthogonal candidates, with a work limit.
  std::vector<std::uint32_t> chosen;
  long budget = 5'000'000;
  auto search = [&](auto&& self, const std::vector<std::uint32_t>& pool) -> bool {
    if (static_cast<Eigen::Index>(chosen.size()) == wanted) return true;
    if (static_cast<Eigen::Index>(pool.size()) < wanted - static_cast<Eigen::Index>(chosen.size())) return false;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      if (--budget < 0) return false;
      std::vector<std::uint32_t> next;
      for (std::size_t j = i + 1; j < pool.size(); ++j)
        if (orthogonal(pool[i], pool[j])) next.push_back(pool[j]);
      chosen.push_back(pool[i]);
      if (self(self, next)) return true;
      chosen.pop_back();
    }
    return false;
  };
  if (!search(search, candidates))
    throw InputError(fmt::format("the {}-run design cannot be completed to an orthogonal array of {} columns",
                                 n, n - 1));
  Eigen::MatrixXd out(n, wanted);
  for (Eigen::Index c = 0; c < wanted; ++c)
    for (Eigen::Index r = 0; r < n; ++r)
      out(r, c) = (chosen[static_cast<std::size_t>(c)] >> r & 1) ? 1.0 : -1.0;
  return out;
}

}  // namespace tilth::calibration
