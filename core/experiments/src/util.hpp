// SPDX-License-Identifier: MIT
#pragma once
// Small helpers shared by the experiments' sources (private: not installed).
#include <fmt/format.h>

#include <filesystem>
#include <string>

namespace tilth::experiments {

// A path for an error message, quoted so that spaces and empty names stay visible.
// (fmt rather than "'" + s + "'", which trips a false -Wrestrict in GCC 12's std::string.)
inline std::string quoted(const std::filesystem::path& path) { return fmt::format("'{}'", path.string()); }

}  // namespace tilth::experiments
