// SPDX-License-Identifier: MIT
#pragma once
// A small JSON document model, writer and parser: enough for the model and result files of
// tilth-calibrate. Numbers are doubles written in their shortest round-trip form; NaN and
// infinities are written as null. Object members keep their insertion order.

#include <concepts>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace tilth::calibration::json {

class Value {
public:
  enum class Kind { null, boolean, number, string, array, object };
  using Member = std::pair<std::string, Value>;

  Value() = default;
  Value(std::nullptr_t) {}
  Value(bool b) : kind_(Kind::boolean), boolean_(b) {}
  template <class T>
    requires(std::is_arithmetic_v<T> && !std::same_as<T, bool>)
  Value(T number) : kind_(Kind::number), number_(static_cast<double>(number)) {}
  Value(const char* text) : kind_(Kind::string), text_(text) {}
  Value(std::string text) : kind_(Kind::string), text_(std::move(text)) {}
  Value(std::string_view text) : kind_(Kind::string), text_(text) {}

  static Value array() {
    Value v;
    v.kind_ = Kind::array;
    return v;
  }
  static Value object() {
    Value v;
    v.kind_ = Kind::object;
    return v;
  }
  // An array of numbers (NaN entries become null when written).
  static Value numbers(const std::vector<double>& values);

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::null; }
  bool is_number() const { return kind_ == Kind::number; }
  bool is_string() const { return kind_ == Kind::string; }
  bool is_array() const { return kind_ == Kind::array; }
  bool is_object() const { return kind_ == Kind::object; }
  bool is_bool() const { return kind_ == Kind::boolean; }

  // Typed access; a wrong kind throws InputError naming `what` (for example "terms[3].coef").
  double as_number(std::string_view what = "value") const;
  bool as_bool(std::string_view what = "value") const;
  const std::string& as_string(std::string_view what = "value") const;
  const std::vector<Value>& items(std::string_view what = "value") const;
  const std::vector<Member>& members(std::string_view what = "value") const;

  // Object access. find returns nullptr when absent; at throws InputError.
  const Value* find(std::string_view key) const;
  const Value& at(std::string_view key) const;
  // Adds or replaces a member (object) and returns it.
  Value& set(std::string key, Value value);
  // Appends to an array.
  void push_back(Value value);

  friend bool operator==(const Value& a, const Value& b);

private:
  Kind kind_ = Kind::null;
  bool boolean_ = false;
  double number_ = 0.0;
  std::string text_;
  std::vector<Value> items_;
  std::vector<Member> members_;
};

// indent < 0 writes everything on one line.
std::string dump(const Value& value, int indent = 2);
// Throws InputError "source: line L, column C: ..." on malformed text.
Value parse(std::string_view text, std::string_view source = "<json>");
Value read_file(const std::filesystem::path& file);
void write_file(const std::filesystem::path& file, const Value& value);

}  // namespace tilth::calibration::json
