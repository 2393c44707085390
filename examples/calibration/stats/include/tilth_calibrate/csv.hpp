// SPDX-License-Identifier: MIT
#pragma once
// Reading and writing the small comma-separated tables the calibration workflow exchanges
// (designs, responses, plot data). RFC 4180 quoting, a header row, '.' as decimal point.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tilth::calibration {

struct CsvTable {
  std::filesystem::path source;  // for messages only
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> line_numbers;  // 1-based source line of each row

  std::optional<std::size_t> find_column(std::string_view name) const;
  // Throws InputError naming the file and listing the columns it has.
  std::size_t column(std::string_view name) const;
  // Throws InputError "file:line: column 'name': 'text' is not a number".
  double number(std::size_t row, std::size_t column_index) const;
  std::vector<double> numeric_column(std::string_view name) const;
};

CsvTable parse_csv(std::string_view text, const std::filesystem::path& source);
CsvTable read_csv(const std::filesystem::path& file);

// Writes header + rows; fields with commas, quotes or line breaks are quoted.
void write_csv(const std::filesystem::path& file, const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows);
std::string to_csv(const std::vector<std::string>& header,
                   const std::vector<std::vector<std::string>>& rows);

// Shortest text that reads back to the same double; "nan"/"inf" become "" (a missing value).
std::string format_number(double value);
// A factor level for people to type into a simulation: 10 significant digits, so that
// 0.2 + 0.15 shows as 0.35 rather than 0.35000000000000003.
std::string format_level(double value);
// Whole-string decimal number (leading '+' and surrounding blanks allowed); nullopt otherwise.
std::optional<double> parse_number(std::string_view text);

std::string read_text_file(const std::filesystem::path& file);
// A name write_text_file can write: not a folder, in a folder that exists (it makes none).
// Callers that compute for long check it first, so a bad name is refused before the work.
void require_writable_file(const std::filesystem::path& file);
// Makes an output folder and its parents, refused in the program's words (an empty name, a file
// in the way, no permission) rather than the standard library's.
void make_output_folder(const std::filesystem::path& folder);
// Whole or not at all (a temporary FILE.part renamed over FILE).
void write_text_file(const std::filesystem::path& file, std::string_view text);

}  // namespace tilth::calibration
