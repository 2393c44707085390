// SPDX-License-Identifier: MIT
#pragma once
// Small helpers shared by the experiments' sources (private: not installed).
#include <filesystem>
#include <string>

namespace tilth::experiments {

// A path for an error message, quoted so that spaces and empty names stay visible.
inline std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

}  // namespace tilth::experiments
