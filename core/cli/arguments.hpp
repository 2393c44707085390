// SPDX-License-Identifier: MIT
#pragma once
// Command-line value parsing shared by the `tilth` verbs.
#include <fmt/format.h>

#include <cstdint>
#include <string>

#include "tilth/error.hpp"

namespace tilth::cli {

// A whole number >= 0, all of `text`; throws tilth::Error naming `option` otherwise.
inline std::uint64_t whole_number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    value = std::stoull(text, &used);
  } catch (...) {
    used = 0;
  }
  if (text.empty() || text[0] == '-' || used != text.size())
    throw tilth::Error(fmt::format("{} expects a whole number, got '{}'", option, text));
  return value;
}

}  // namespace tilth::cli
