// SPDX-License-Identifier: MIT
#include "tilth_calibrate/json.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/errors.hpp"

namespace tilth::calibration::json {
namespace {

const char* kind_name(Value::Kind kind) {
  switch (kind) {
    case Value::Kind::null: return "null";
    case Value::Kind::boolean: return "a boolean";
    case Value::Kind::number: return "a number";
    case Value::Kind::string: return "a string";
    case Value::Kind::array: return "an array";
    case Value::Kind::object: return "an object";
  }
  return "?";
}

[[noreturn]] void wrong_kind(std::string_view what, const char* expected, Value::Kind got) {
  throw InputError(fmt::format("{}: expected {}, found {}", what, expected, kind_name(got)));
}

}  // namespace

Value Value::numbers(const std::vector<double>& values) {
  Value v = array();
  for (double x : values) v.push_back(x);
  return v;
}

double Value::as_number(std::string_view what) const {
  if (kind_ != Kind::number) wrong_kind(what, "a number", kind_);
  return number_;
}
bool Value::as_bool(std::string_view what) const {
  if (kind_ != Kind::boolean) wrong_kind(what, "a boolean", kind_);
  return boolean_;
}
const std::string& Value::as_string(std::string_view what) const {
  if (kind_ != Kind::string) wrong_kind(what, "a string", kind_);
  return text_;
}
const std::vector<Value>& Value::items(std::string_view what) const {
  if (kind_ != Kind::array) wrong_kind(what, "an array", kind_);
  return items_;
}
const std::vector<Value::Member>& Value::members(std::string_view what) const {
  if (kind_ != Kind::object) wrong_kind(what, "an object", kind_);
  return members_;
}

const Value* Value::find(std::string_view key) const {
  if (kind_ != Kind::object) return nullptr;
  for (const auto& [k, v] : members_)
    if (k == key) return &v;
  return nullptr;
}

const Value& Value::at(std::string_view key) const {
  if (kind_ != Kind::object) wrong_kind(key, "an object holding it", kind_);
  if (const Value* v = find(key)) return *v;
  throw InputError(fmt::format("missing member '{}'", key));
}

Value& Value::set(std::string key, Value value) {
  if (kind_ == Kind::null) kind_ = Kind::object;
  if (kind_ != Kind::object) wrong_kind(key, "an object", kind_);
  for (auto& [k, v] : members_)
    if (k == key) return v = std::move(value);
  members_.emplace_back(std::move(key), std::move(value));
  return members_.back().second;
}

void Value::push_back(Value value) {
  if (kind_ == Kind::null) kind_ = Kind::array;
  if (kind_ != Kind::array) wrong_kind("push_back", "an array", kind_);
  items_.push_back(std::move(value));
}

bool operator==(const Value& a, const Value& b) {
  // A non-finite number is written as null, so compare it equal to null.
  auto effective = [](const Value& v) {
    return v.is_number() && !std::isfinite(v.as_number()) ? Value::Kind::null : v.kind();
  };
  const Value::Kind ka = effective(a);
  if (ka != effective(b)) return false;
  switch (ka) {
    case Value::Kind::null: return true;
    case Value::Kind::boolean: return a.boolean_ == b.boolean_;
    case Value::Kind::number: return a.number_ == b.number_;
    case Value::Kind::string: return a.text_ == b.text_;
    case Value::Kind::array: return a.items_ == b.items_;
    case Value::Kind::object: return a.members_ == b.members_;
  }
  return false;
}

// ---------------------------------------------------------------- writer

namespace {

void write_string(std::string& out, std::string_view s) {
  out += '"';
  for (unsigned char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (ch < 0x20)
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(ch));
        else
          out += static_cast<char>(ch);
    }
  }
  out += '"';
}

void write_value(std::string& out, const Value& v, int indent, int depth) {
  auto newline = [&](int d) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent * d), ' ');
  };
  switch (v.kind()) {
    case Value::Kind::null: out += "null"; break;
    case Value::Kind::boolean: out += v.as_bool() ? "true" : "false"; break;
    case Value::Kind::number: {
      const double x = v.as_number();
      out += std::isfinite(x) ? format_number(x) : "null";
      break;
    }
    case Value::Kind::string: write_string(out, v.as_string()); break;
    case Value::Kind::array: {
      const auto& items = v.items();
      if (items.empty()) {
        out += "[]";
        break;
      }
      // Arrays of scalars stay on one line: coefficient vectors and points read better so.
      bool scalars = true;
      for (const auto& item : items) scalars = scalars && !item.is_array() && !item.is_object();
      out += '[';
      for (std::size_t i = 0; i < items.size(); ++i) {
        if (i) out += (scalars && indent >= 0) ? ", " : ",";
        if (!scalars) newline(depth + 1);
        write_value(out, items[i], indent, depth + 1);
      }
      if (!scalars) newline(depth);
      out += ']';
      break;
    }
    case Value::Kind::object: {
      const auto& members = v.members();
      if (members.empty()) {
        out += "{}";
        break;
      }
      out += '{';
      for (std::size_t i = 0; i < members.size(); ++i) {
        if (i) out += ',';
        newline(depth + 1);
        write_string(out, members[i].first);
        out += indent < 0 ? ":" : ": ";
        write_value(out, members[i].second, indent, depth + 1);
      }
      newline(depth);
      out += '}';
      break;
    }
  }
}

// ---------------------------------------------------------------- parser

class Parser {
public:
  Parser(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  Value parse_document() {
    skip_blanks();
    Value v = parse_value(0);
    skip_blanks();
    if (pos_ != text_.size()) fail("unexpected text after the JSON value");
    return v;
  }

private:
  static constexpr int max_depth = 200;

  [[noreturn]] void fail(std::string_view what) const {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < pos_ && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw InputError(fmt::format("{}: line {}, column {}: {}", source_, line, column, what));
  }

  void skip_blanks() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
      ++pos_;
  }

  bool consume(std::string_view word) {
    if (text_.substr(pos_, word.size()) == word) {
      pos_ += word.size();
      return true;
    }
    return false;
  }

  Value parse_value(int depth) {
    if (depth > max_depth) fail("nested too deeply");
    if (pos_ >= text_.size()) fail("expected a value, found the end of the text");
    const char ch = text_[pos_];
    if (ch == '{') return parse_object(depth);
    if (ch == '[') return parse_array(depth);
    if (ch == '"') return Value(parse_string());
    if (ch == '-' || (ch >= '0' && ch <= '9')) return Value(parse_number());
    if (consume("true")) return Value(true);
    if (consume("false")) return Value(false);
    if (consume("null")) return Value(nullptr);
    fail(fmt::format("unexpected character '{}'", ch));
  }

  Value parse_object(int depth) {
    ++pos_;  // '{'
    Value object = Value::object();
    skip_blanks();
    if (pos_ < text_.size() && text_[pos_] == '}') {
      ++pos_;
      return object;
    }
    for (;;) {
      skip_blanks();
      if (pos_ >= text_.size() || text_[pos_] != '"') fail("expected a member name in quotes");
      std::string key = parse_string();
      if (object.find(key)) fail(fmt::format("member '{}' appears twice", key));
      skip_blanks();
      if (pos_ >= text_.size() || text_[pos_] != ':') fail("expected ':' after the member name");
      ++pos_;
      skip_blanks();
      object.set(std::move(key), parse_value(depth + 1));
      skip_blanks();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == '}') {
        ++pos_;
        return object;
      }
      fail("expected ',' or '}' in an object");
    }
  }

  Value parse_array(int depth) {
    ++pos_;  // '['
    Value array = Value::array();
    skip_blanks();
    if (pos_ < text_.size() && text_[pos_] == ']') {
      ++pos_;
      return array;
    }
    for (;;) {
      skip_blanks();
      array.push_back(parse_value(depth + 1));
      skip_blanks();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == ']') {
        ++pos_;
        return array;
      }
      fail("expected ',' or ']' in an array");
    }
  }

  unsigned parse_hex4() {
    if (pos_ + 4 > text_.size()) fail("incomplete \\u escape");
    unsigned code = 0;
    for (int i = 0; i < 4; ++i) {
      const char h = text_[pos_++];
      code <<= 4;
      if (h >= '0' && h <= '9') code |= static_cast<unsigned>(h - '0');
      else if (h >= 'a' && h <= 'f') code |= static_cast<unsigned>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F') code |= static_cast<unsigned>(h - 'A' + 10);
      else fail("bad hexadecimal digit in a \\u escape");
    }
    return code;
  }

  static void append_utf8(std::string& out, unsigned code) {
    if (code < 0x80) {
      out += static_cast<char>(code);
    } else if (code < 0x800) {
      out += static_cast<char>(0xC0 | (code >> 6));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      out += static_cast<char>(0xE0 | (code >> 12));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (code >> 18));
      out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }

  std::string parse_string() {
    ++pos_;  // opening quote
    std::string out;
    for (;;) {
      if (pos_ >= text_.size()) fail("a string is not closed");
      const char ch = text_[pos_++];
      if (ch == '"') return out;
      if (static_cast<unsigned char>(ch) < 0x20) fail("control character inside a string");
      if (ch != '\\') {
        out += ch;
        continue;
      }
      if (pos_ >= text_.size()) fail("a string is not closed");
      const char esc = text_[pos_++];
      switch (esc) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned code = parse_hex4();
          if (code >= 0xD800 && code < 0xDC00) {
            if (!consume("\\u")) fail("a high surrogate without its low surrogate");
            const unsigned low = parse_hex4();
            if (low < 0xDC00 || low >= 0xE000) fail("a bad low surrogate");
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
          } else if (code >= 0xDC00 && code < 0xE000) {
            fail("a low surrogate without its high surrogate");
          }
          append_utf8(out, code);
          break;
        }
        default: fail(fmt::format("unknown escape '\\{}'", esc));
      }
    }
  }

  double parse_number() {
    // Check the JSON grammar first (from_chars is more permissive), then convert.
    const std::size_t start = pos_;
    auto digits = [&] {
      const std::size_t s = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
      return pos_ - s;
    };
    if (text_[pos_] == '-') ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '0') {
      ++pos_;
    } else if (digits() == 0) {
      fail("bad number");
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (digits() == 0) fail("bad number: no digits after '.'");
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (digits() == 0) fail("bad number: no digits in the exponent");
    }
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text_.data() + start, text_.data() + pos_, value);
    if (ec != std::errc() || end != text_.data() + pos_) fail("number out of range");
    return value;
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string dump(const Value& value, int indent) {
  std::string out;
  write_value(out, value, indent, 0);
  if (indent >= 0) out += '\n';
  return out;
}

Value parse(std::string_view text, std::string_view source) {
  return Parser(text, source).parse_document();
}

Value read_file(const std::filesystem::path& file) {
  return parse(read_text_file(file), file.string());
}

void write_file(const std::filesystem::path& file, const Value& value) {
  write_text_file(file, dump(value));
}

}  // namespace tilth::calibration::json
