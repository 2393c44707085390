// SPDX-License-Identifier: MIT
#pragma once
// Command-line value parsing shared by the `tilth` verbs.
#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <thread>

#include "tilth/error.hpp"

namespace tilth::cli {

// Wrong use of the command line (a missing or malformed option value): main prints it with a
// pointer to the verb's --help and exits 2, as for an unknown option; other errors exit 1.
class UsageError : public tilth::Error {
 public:
  using tilth::Error::Error;
};

// A whole number >= 0, all of `text`; throws UsageError naming `option` otherwise.
inline std::uint64_t whole_number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    value = std::stoull(text, &used);
  } catch (...) {
    used = 0;
  }
  if (text.empty() || text[0] == '-' || used != text.size())
    throw UsageError(fmt::format("{} expects a whole number, got '{}'", option, text));
  return value;
}

// A stepping-thread count, 1 to 1024 (more would be a typo: each thread spins at barriers).
inline int thread_count(const std::string& option, const std::string& text) {
  const std::uint64_t n = whole_number(option, text);
  if (n < 1 || n > 1024) throw UsageError(fmt::format("{} must be 1 .. 1024, got {}", option, text));
  // More threads than cores share them, and every step waits at its barriers for the slowest:
  // slower, not faster (allowed, for a machine shared with other work, but said).
  if (const unsigned cores = std::thread::hardware_concurrency(); cores > 0 && n > cores)
    fmt::print(stderr, "tilth: warning: {} {} is more than the {} cores here: the threads share cores and the run is slower, not faster\n",
               option, n, cores);
  return static_cast<int>(n);
}

// `text` as a double-quoted YAML scalar (a newline becomes a space): names and notes may hold
// ':', '#', ',' or quotes.
inline std::string yaml_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

}  // namespace tilth::cli
