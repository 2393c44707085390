// SPDX-License-Identifier: MIT
#pragma once
// Experimental designs in coded units (-1 low, +1 high, 0 centre).

#include <Eigen/Dense>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tilth_calibrate/model.hpp"

namespace tilth::calibration {

struct Design {
  std::string description;          // e.g. "Plackett-Burman, 12 runs, 7 factors + 4 dummy columns"
  Eigen::MatrixXd coded;            // runs x factors
  Eigen::MatrixXd dummy;            // runs x unassigned two-level columns (Plackett-Burman)
  std::vector<int> standard_order;  // 1-based standard-order number of each row
  std::vector<std::string> generators;  // fractional factorials: "E = ABC", ...
  int resolution = 0;               // fractional factorials; 0 when not applicable

  Eigen::Index runs() const { return coded.rows(); }
  Eigen::Index factors() const { return coded.cols(); }
  bool is_centre_run(Eigen::Index row) const;
};

// The Plackett & Burman (1946) generator rows for N = 12, 20, 24, cycled N-1 times, plus a row
// of minus signs. Factors take the first columns; the rest are the dummy columns, whose
// effects estimate the error. runs = 0 takes the smallest N with N - 1 >= factors.
Design plackett_burman(int factors, int runs, int centre_points);
std::vector<int> plackett_burman_run_options();

// Box & Behnken (1960): 3, 4, 5 factors from all pairs at +-1 (12, 24, 40 edge runs); 6 and 7
// factors from the published blocks of three factors at +-1 (48 and 56 runs).
Design box_behnken(int factors, int centre_points);

enum class CcdAlpha { face_centred, rotatable, spherical };
// Axial distance: 1, (2^k)^(1/4) or sqrt(k) for a full 2^k factorial core.
double ccd_alpha(CcdAlpha kind, int factors);
// Full 2^k factorial core, 2k axial runs at +-alpha, centre runs.
Design central_composite(int factors, double alpha, int centre_points);

// Latin hypercube in [-1, 1]: each column has one point in each of the `runs` equal strata.
// Of `candidates` random hypercubes the one with the largest smallest distance between runs
// (maximin) is kept and then improved by seeded swaps within columns. Same seed, same design.
Design latin_hypercube(int factors, int runs, std::uint64_t seed, int candidates = 64);

// All level combinations; levels equally spaced in [-1, 1]; the first factor changes fastest.
Design full_factorial(int factors, int levels, int centre_points);

// 2^(k-p) two-level fractional factorial from the minimum-aberration generators tabulated
// by Montgomery (Design and Analysis of Experiments, Table 8.14). runs = 2^k gives the full
// factorial. Throws InputError listing the available run counts for k factors.
Design fractional_factorial(int factors, int runs, int centre_points);
std::vector<int> fractional_factorial_run_options(int factors);
// Resolution from generator words (each a list of base-factor indices plus the new factor).
int resolution_of_generators(const std::vector<std::vector<int>>& generator_words);

// Shuffles the rows (seeded); standard_order keeps track of where each row came from.
void randomize_run_order(Design& design, std::uint64_t seed);
Design with_centre_points(Design design, int centre_points);

Eigen::MatrixXd coded_to_actual(const Eigen::MatrixXd& coded, std::span<const FactorRange> factors);
Eigen::MatrixXd actual_to_coded(const Eigen::MatrixXd& actual, std::span<const FactorRange> factors);

// Two-level design properties.
bool columns_balanced(const Eigen::MatrixXd& two_level, double tolerance = 1e-9);
bool columns_orthogonal(const Eigen::MatrixXd& columns, double tolerance = 1e-9);
// Smallest Euclidean distance between two rows.
double min_row_distance(const Eigen::MatrixXd& points);

// Adds +-1 columns, balanced and orthogonal to each other and to the given two-level
// columns, until there are runs-1 columns in all (a saturated orthogonal array): the dummy
// columns of a Plackett-Burman design whose unused columns were not kept. Throws InputError
// when the design is not an orthogonal two-level array or cannot be completed.
Eigen::MatrixXd complete_orthogonal_array(const Eigen::MatrixXd& two_level);

}  // namespace tilth::calibration
