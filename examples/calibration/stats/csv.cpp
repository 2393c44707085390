// SPDX-License-Identifier: MIT
#include "tilth_calibrate/csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "tilth_calibrate/errors.hpp"

namespace tilth::calibration {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace

std::optional<std::size_t> CsvTable::find_column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvTable::column(std::string_view name) const {
  if (auto i = find_column(name)) return *i;
  throw InputError(fmt::format("{}: no column '{}' (the columns are: {})", source.string(), name,
                               join_names(header)));
}

double CsvTable::number(std::size_t row, std::size_t column_index) const {
  const std::string& text = rows.at(row).at(column_index);
  if (auto v = parse_number(text)) return *v;
  if (trim(text).empty())
    throw InputError(fmt::format("{}:{}: column '{}': the value is missing", source.string(),
                                 line_numbers.at(row), header.at(column_index)));
  throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", source.string(),
                               line_numbers.at(row), header.at(column_index), text));
}

std::vector<double> CsvTable::numeric_column(std::string_view name) const {
  const std::size_t c = column(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) out.push_back(number(r, c));
  return out;
}

CsvTable parse_csv(std::string_view text, const std::filesystem::path& source) {
  CsvTable table;
  table.source = source;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte-order mark

  std::size_t line = 1;
  std::size_t pos = 0;
  bool have_header = false;
  while (pos < text.size()) {
    // One record; a quoted field may span lines.
    const std::size_t record_line = line;
    std::vector<std::string> fields;
    std::string field;
    bool quoted_field = false;
    bool end_of_record = false;
    while (!end_of_record) {
      if (pos >= text.size()) break;
      char ch = text[pos];
      if (ch == '"' && trim(field).empty() && !quoted_field) {
        field.clear();
        quoted_field = true;
        ++pos;
        for (;;) {
          if (pos >= text.size())
            throw InputError(fmt::format("{}:{}: a quoted field is not closed", source.string(),
                                         record_line));
          ch = text[pos++];
          if (ch == '"') {
            if (pos < text.size() && text[pos] == '"') {
              field += '"';
              ++pos;
            } else {
              break;
            }
          } else {
            if (ch == '\n') ++line;
            field += ch;
          }
        }
        // Only blanks may follow the closing quote.
        while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
        if (pos < text.size() && text[pos] != ',' && text[pos] != '\n' && text[pos] != '\r')
          throw InputError(fmt::format("{}:{}: unexpected text after a closing quote",
                                       source.string(), record_line));
        continue;
      }
      ++pos;
      if (ch == ',') {
        fields.push_back(quoted_field ? field : std::string(trim(field)));
        field.clear();
        quoted_field = false;
      } else if (ch == '\n' || ch == '\r') {
        if (ch == '\r' && pos < text.size() && text[pos] == '\n') ++pos;
        ++line;
        end_of_record = true;
      } else {
        field += ch;
      }
    }
    fields.push_back(quoted_field ? field : std::string(trim(field)));
    if (fields.size() == 1 && fields[0].empty() && !quoted_field) continue;  // blank line

    if (!have_header) {
      table.header = std::move(fields);
      have_header = true;
      for (std::size_t i = 0; i < table.header.size(); ++i) {
        if (table.header[i].empty())
          throw InputError(fmt::format("{}:{}: header column {} has no name", source.string(),
                                       record_line, i + 1));
        for (std::size_t j = 0; j < i; ++j)
          if (table.header[j] == table.header[i])
            throw InputError(fmt::format("{}:{}: column '{}' appears twice in the header",
                                         source.string(), record_line, table.header[i]));
      }
      continue;
    }
    if (fields.size() != table.header.size())
      throw InputError(fmt::format("{}:{}: {} fields, but the header has {} columns",
                                   source.string(), record_line, fields.size(),
                                   table.header.size()));
    table.rows.push_back(std::move(fields));
    table.line_numbers.push_back(record_line);
  }
  if (!have_header) throw InputError(fmt::format("{}: the file is empty", source.string()));
  return table;
}

std::string read_text_file(const std::filesystem::path& file) {
  // A folder opens as a stream on Linux and reads as nothing (or throws from the library):
  // every verb would then report an empty file, or the library's own words.
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(fmt::format("{}: is a folder, not a file", file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the file for reading", file.string()));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: read error", file.string()));
  return buffer.str();
}

void require_writable_file(const std::filesystem::path& file) {
  // A folder is refused here: the rename over it would fail in the library's words and leave
  // FILE.part behind; a missing folder would read as "cannot open".
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(fmt::format("{}: is a folder; give the name of a file to write", file.string()));
  const std::filesystem::path parent = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  if (!std::filesystem::exists(parent, ec))
    throw InputError(fmt::format("{}: the folder {} does not exist", file.string(), parent.string()));
  if (!std::filesystem::is_directory(parent, ec)) throw InputError(fmt::format("{}: {} is not a folder", file.string(), parent.string()));
}

void make_output_folder(const std::filesystem::path& folder) {
  if (folder.empty()) throw InputError("the output folder's name is empty");
  std::error_code ec;
  // The nearest part of the path that exists must be a folder: a file there cannot hold one.
  for (std::filesystem::path part = folder; !part.empty(); part = part.parent_path()) {
    if (std::filesystem::exists(part, ec)) {
      if (!std::filesystem::is_directory(part, ec))
        throw InputError(fmt::format("{}: cannot make this folder: {} is not a folder", folder.string(), part.string()));
      break;
    }
    if (part == part.parent_path()) break;
  }
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(fmt::format("{}: cannot make this folder ({})", folder.string(), ec.message()));
}

void write_text_file(const std::filesystem::path& file, std::string_view text) {
  // Through a temporary and a rename: a killed process leaves the old file or the new one,
  // never half of one (resumed commands trust what they find).
  require_writable_file(file);
  std::error_code ec;
  const std::filesystem::path temporary = file.string() + ".part";
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(fmt::format("{}: cannot open the file for writing", file.string()));
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw InputError(fmt::format("{}: write error", file.string()));
  std::filesystem::rename(temporary, file, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);  // no FILE.part left behind
    throw InputError(fmt::format("{}: cannot replace the file ({})", file.string(), ec.message()));
  }
}

CsvTable read_csv(const std::filesystem::path& file) { return parse_csv(read_text_file(file), file); }

namespace {
std::string quote_field(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos && trim(field) == field) return field;
  std::string out = "\"";
  for (char ch : field) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
  return out;
}
}  // namespace

std::string to_csv(const std::vector<std::string>& header,
                   const std::vector<std::vector<std::string>>& rows) {
  std::string out;
  auto append_row = [&out](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i) out += ',';
      out += quote_field(fields[i]);
    }
    out += '\n';
  };
  append_row(header);
  for (const auto& r : rows) append_row(r);
  return out;
}

void write_csv(const std::filesystem::path& file, const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows) {
  write_text_file(file, to_csv(header, rows));
}

std::string format_number(double value) {
  if (!std::isfinite(value)) return "";
  if (value == 0.0) return "0";  // also turns -0 into 0
  return fmt::format("{}", value);  // shortest representation that round-trips
}

std::string format_level(double value) {
  if (!std::isfinite(value)) return "";
  if (value == 0.0) return "0";
  return fmt::format("{:.10g}", value);
}

std::optional<double> parse_number(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  if (!std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace tilth::calibration
