// SPDX-License-Identifier: MIT
#pragma once
// The campaign, stage by stage: Plackett-Burman screening -> steepest ascent on the chosen
// factors -> Box-Behnken around the best step -> optimisation to the target -> verification
// at the optimum; then the report (Markdown and HTML) with the paper's tables and figures.
// Every stage is a pure function of the campaign and the stored results of the stages
// before it, so a resumed campaign plans exactly the runs an uninterrupted one would, finds
// the finished ones in the store, and writes the same report.
#include <filesystem>
#include <string>

#include "campaign.hpp"
#include "runner.hpp"

namespace tilth::calibration::campaign {

struct DriverOptions {
  std::filesystem::path out;
  std::string stop_after;  // "", "screening", "steepest", "box-behnken", "optimum"
};

// Runs the stages and writes DIR/report.md, DIR/report.html, DIR/figures/, DIR/tables/.
// Returns the report's Markdown path.
std::filesystem::path run_campaign(const Campaign& campaign, Runner& runner, ProgressDisplay& display,
                                   const DriverOptions& options);

}  // namespace tilth::calibration::campaign
