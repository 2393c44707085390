// SPDX-License-Identifier: MIT
#pragma once
// Figures for a fitted model, drawn by gnuplot run as a subprocess on a generated script.
// Every figure also leaves its data as CSV and its script as .gp next to the image, so it
// can be redrawn or restyled; when gnuplot is missing only those are written (and the
// caller is told so), nothing fails.

#include <filesystem>
#include <string>
#include <vector>

#include "tilth_calibrate/anova.hpp"

namespace tilth::calibration {

struct PlotOptions {
  std::filesystem::path directory;
  std::string format = "svg";         // "svg" or "png" (pngcairo)
  std::string gnuplot = "gnuplot";    // program name (searched in PATH) or path
  std::vector<double> hold_coded;     // where the other factors sit in surface plots; empty = centre
  int grid = 41;                      // surface grid points per axis
  double alpha = 0.05;                // for the Pareto chart's limits
};

// The gnuplot program: $TILTH_GNUPLOT if set, else "gnuplot".
std::string default_gnuplot();

struct PlotOutput {
  std::vector<std::filesystem::path> files;   // everything written (CSV, .gp, images)
  std::vector<std::filesystem::path> images;  // images that gnuplot drew
  std::vector<std::string> messages;          // e.g. "gnuplot not found: ..."
  bool gnuplot_found = true;
  void append(PlotOutput other);
};

// Pareto chart of standardised effects (the seed paper's Figure 12).
PlotOutput write_pareto_chart(const ModelFit& fit, const PlotOptions& options);
// Response surface and contour plot of one factor pair, other factors held (Figure 13).
PlotOutput write_response_surface(const PolynomialModel& model, std::size_t first, std::size_t second,
                                  const PlotOptions& options);
PlotOutput write_predicted_vs_actual(const ModelFit& fit, const PlotOptions& options);
// Residuals against predicted values, and their normal probability plot.
PlotOutput write_residual_plots(const ModelFit& fit, const PlotOptions& options);
// All of the above, surfaces for every factor pair.
PlotOutput write_all_plots(const ModelFit& fit, const PlotOptions& options);

// Runs `gnuplot script` in `directory` (where the script's output files go), `script` named as
// the caller sees it: absolute, or relative to the current directory. False (with the reason in
// `message`) when the program cannot be found or fails.
bool run_gnuplot(const std::string& program, const std::filesystem::path& script,
                 const std::filesystem::path& directory, std::string& message);
// Finds a program the way execvp would; empty when it is not there.
std::filesystem::path find_program(const std::string& program);

}  // namespace tilth::calibration
