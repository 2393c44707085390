// SPDX-License-Identifier: MIT
#pragma once
// Helpers shared by the calibration tests: where the paper's tables are, scratch
// directories, and comparison of a computed number with a number as printed in the paper.

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <unistd.h>

#include "tilth_calibrate/csv.hpp"

namespace calibration_test {

inline std::filesystem::path paper_data(std::string_view file) {
  return std::filesystem::path(TILTH_PAPER_DATA_DIR) / std::string(file);
}

inline tilth::calibration::CsvTable paper_table(std::string_view file) {
  return tilth::calibration::read_csv(paper_data(file));
}

// A fresh, empty directory under the system temporary directory.
inline std::filesystem::path scratch_directory(std::string_view name) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   fmt::format("tilth-calibration-test-{}-{}-{}", ::getpid(), name, counter++);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Digits after the decimal point in a printed number ("0.9075" -> 4, "657" -> 0).
inline int printed_decimals(std::string_view printed) {
  const auto dot = printed.find('.');
  return dot == std::string_view::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
}

// True when `value` rounds to the printed number: within half a unit of its last digit
// (a hair more, for halves like 3.7825 printed as 3.78). "<0.0001" means below 0.0001.
inline bool matches_printed(double value, std::string_view printed) {
  if (printed.substr(0, 1) == "<") {
    const auto bound = tilth::calibration::parse_number(printed.substr(1));
    return bound && value < *bound;
  }
  const auto number = tilth::calibration::parse_number(printed);
  if (!number) return false;
  const double half_unit = 0.5 * std::pow(10.0, -printed_decimals(printed));
  return std::abs(value - *number) <= half_unit * (1.0 + 1e-9) + 1e-12 * std::abs(value);
}

#define CHECK_PRINTED(value, printed)                                                          \
  do {                                                                                         \
    const double check_printed_value_ = (value);                                               \
    const std::string check_printed_text_ = (printed);                                         \
    INFO("computed " << fmt::format("{:.10g}", check_printed_value_) << ", printed "         \
                     << check_printed_text_);                                                  \
    CHECK(calibration_test::matches_printed(check_printed_value_, check_printed_text_));       \
  } while (false)

// Factor columns of a table as a matrix (rows = runs).
inline Eigen::MatrixXd columns(const tilth::calibration::CsvTable& table, const std::vector<std::string>& names) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(table.rows.size()), static_cast<Eigen::Index>(names.size()));
  for (std::size_t c = 0; c < names.size(); ++c) {
    const auto values = table.numeric_column(names[c]);
    for (std::size_t r = 0; r < values.size(); ++r) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r];
  }
  return m;
}

inline Eigen::VectorXd column(const tilth::calibration::CsvTable& table, const std::string& name) {
  const auto values = table.numeric_column(name);
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace calibration_test
