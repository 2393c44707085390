// SPDX-License-Identifier: MIT
// Figures: data CSV and gnuplot scripts always written; images when gnuplot is present; a
// missing gnuplot is reported, never fatal.

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>

#include "test_support.hpp"
#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/plots.hpp"
#include "tilth_calibrate/random.hpp"

using namespace tilth::calibration;
namespace fs = std::filesystem;

namespace {

ModelFit example_fit() {
  const Design d = box_behnken(3, 3);
  const std::vector<FactorRange> ranges{{"G", 0.2, 0.5}, {"C", 0.02, 0.05}, {"E", 0.3, 0.6}};
  SeededRandom rng(8);
  Eigen::VectorXd y(d.runs());
  for (Eigen::Index r = 0; r < y.size(); ++r)
    y(r) = 35 + 4 * d.coded(r, 0) + 2 * d.coded(r, 1) - d.coded(r, 2) + 1.5 * d.coded(r, 0) * d.coded(r, 0) + 0.3 * rng.uniform();
  return fit_model(ranges, model_terms("quadratic", factor_names(ranges)), coded_to_actual(d.coded, ranges), y, "Y_deg");
}

std::string head(const fs::path& file, std::size_t n) {
  std::ifstream in(file, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

}  // namespace

TEST_SUITE("plots") {
  TEST_CASE("without gnuplot the data and scripts are written and the caller is told") {
    const ModelFit fit = example_fit();
    PlotOptions options;
    options.directory = calibration_test::scratch_directory("no-gnuplot");
    options.gnuplot = "/nonexistent/bin/gnuplot";
    PlotOutput out;
    CHECK_NOTHROW(out = write_all_plots(fit, options));
    CHECK_FALSE(out.gnuplot_found);
    CHECK(out.images.empty());
    REQUIRE(out.messages.size() == 1);
    CHECK(out.messages[0].find("not found") != std::string::npos);
    for (const char* f : {"pareto.csv", "pareto.gp", "surface_G_C.csv", "surface_G_C.gp", "contour_G_C.gp",
                          "predicted_vs_actual.csv", "residuals.csv", "residuals_normal.csv", "residuals.gp"})
      CHECK(fs::exists(options.directory / f));
    CHECK_FALSE(fs::exists(options.directory / "pareto.svg"));
    fs::remove_all(options.directory);
  }

  TEST_CASE("the plot data are the model's numbers") {
    const ModelFit fit = example_fit();
    PlotOptions options;
    options.directory = calibration_test::scratch_directory("data");
    options.gnuplot = "/nonexistent/bin/gnuplot";
    options.grid = 11;
    write_all_plots(fit, options);
    // Pareto: |t| = |coef / se|, largest first.
    const CsvTable pareto = read_csv(options.directory / "pareto.csv");
    CHECK(pareto.rows.size() == fit.terms.size() - 1);
    double previous = INFINITY;
    for (std::size_t r = 0; r < pareto.rows.size(); ++r) {
      const TermEstimate& t = fit.term(pareto.rows[r][pareto.column("term")]);
      CHECK(pareto.number(r, pareto.column("t_value")) == doctest::Approx(t.coef_coded / t.se_coded));
      const double a = pareto.number(r, pareto.column("abs_t_value"));
      CHECK(a <= previous);
      previous = a;
    }
    // Surface: an 11 x 11 grid of model predictions with E held at its centre.
    const CsvTable surface = read_csv(options.directory / "surface_G_C.csv");
    CHECK(surface.rows.size() == 121);
    const PolynomialModel m = fit.polynomial();
    for (std::size_t r = 0; r < surface.rows.size(); r += 7) {
      const double g = surface.number(r, surface.column("G")), c = surface.number(r, surface.column("C"));
      CHECK(surface.number(r, surface.column("Y_deg")) == doctest::Approx(m.predict_actual(std::vector<double>{g, c, 0.45})));
    }
    const CsvTable pva = read_csv(options.directory / "predicted_vs_actual.csv");
    CHECK(pva.rows.size() == fit.runs());
    fs::remove_all(options.directory);
  }

  TEST_CASE("with gnuplot the images are drawn (SVG and PNG)") {
    if (find_program(default_gnuplot()).empty()) {
      MESSAGE("gnuplot not installed: image test skipped");
      return;
    }
    const ModelFit fit = example_fit();
    for (const char* format : {"svg", "png"}) {
      PlotOptions options;
      options.directory = calibration_test::scratch_directory(format);
      options.format = format;
      options.gnuplot = default_gnuplot();
      options.grid = 15;
      const PlotOutput out = write_all_plots(fit, options);
      for (const auto& m : out.messages) MESSAGE(m);
      CHECK(out.messages.empty());
      CHECK(out.images.size() == 3 + 2 * 3);  // Pareto, predicted vs actual, residuals, 3 pairs x (surface, contour)
      for (const auto& image : out.images) {
        CAPTURE(image.string());
        REQUIRE(fs::exists(image));
        CHECK(fs::file_size(image) > 1000);
        if (std::string(format) == "svg") CHECK(head(image, 200).find("<svg") != std::string::npos);
        else CHECK(head(image, 4) == "\x89PNG");
      }
      fs::remove_all(options.directory);
    }
  }

  TEST_CASE("a failing gnuplot script is reported with gnuplot's message") {
    if (find_program(default_gnuplot()).empty()) return;
    const fs::path dir = calibration_test::scratch_directory("bad-script");
    write_text_file(dir / "bad.gp", "plot sin(x) with nosuchstyle\n");
    std::string message;
    CHECK_FALSE(run_gnuplot(default_gnuplot(), "bad.gp", dir, message));
    CHECK(message.find("gnuplot failed") != std::string::npos);
    fs::remove_all(dir);
  }
}
