// SPDX-License-Identifier: MIT
#include "tilth_calibrate/plots.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <numeric>

#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/errors.hpp"

namespace tilth::calibration {
namespace fs = std::filesystem;
namespace {

// A gnuplot double-quoted string.
std::string gp_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + '"';
}

std::string terminal_lines(const PlotOptions& options, std::string_view stem, int width, int height) {
  if (options.format == "png")
    return fmt::format("set terminal pngcairo size {},{} noenhanced font \"Sans,11\" background rgb \"white\"\n"
                       "set output {}\n",
                       width * 4 / 3, height * 4 / 3, gp_string(std::string(stem) + ".png"));
  return fmt::format("set terminal svg size {},{} dynamic noenhanced font \"Sans,12\" background rgb \"white\"\n"
                     "set output {}\n",
                     width, height, gp_string(std::string(stem) + ".svg"));
}

void check_options(const PlotOptions& options) {
  if (options.format != "svg" && options.format != "png")
    throw InputError(fmt::format("plot format '{}' is not known (use svg or png)", options.format));
  if (options.grid < 2 || options.grid > 1000) throw InputError("the surface grid needs 2 to 1000 points per axis");
  std::error_code ec;
  fs::create_directories(options.directory, ec);
  if (ec || !fs::is_directory(options.directory))
    throw InputError(fmt::format("{}: cannot create the plot directory ({})", options.directory.string(), ec.message()));
}

// Writes data + script, then draws the image if gnuplot is there.
PlotOutput finish(const PlotOptions& options, std::string_view stem, const std::vector<std::pair<std::string, std::string>>& data_files,
                  const std::string& script) {
  PlotOutput out;
  for (const auto& [name, text] : data_files) {
    write_text_file(options.directory / name, text);
    out.files.push_back(options.directory / name);
  }
  const fs::path script_path = options.directory / (std::string(stem) + ".gp");
  write_text_file(script_path, script);
  out.files.push_back(script_path);
  std::string message;
  if (find_program(options.gnuplot).empty()) {
    out.gnuplot_found = false;
    out.messages.push_back(fmt::format("gnuplot ('{}') not found: wrote the data and {}; run `gnuplot {}.gp` in {} "
                                       "to draw it (Debian package gnuplot-nox)",
                                       options.gnuplot, script_path.filename().string(), stem,
                                       options.directory.string()));
    return out;
  }
  if (run_gnuplot(options.gnuplot, script_path, options.directory, message)) {
    const fs::path image = options.directory / (std::string(stem) + "." + options.format);
    out.files.push_back(image);
    out.images.push_back(image);
  } else {
    out.messages.push_back(fmt::format("{}: {}", script_path.string(), message));
  }
  return out;
}

std::string hold_description(const PolynomialModel& model, const std::vector<double>& hold, std::size_t a, std::size_t b) {
  std::string out;
  for (std::size_t f = 0; f < model.factor_count(); ++f) {
    if (f == a || f == b) continue;
    out += fmt::format("{}{} = {:.4g}", out.empty() ? "" : ", ", model.factors[f].name, model.factors[f].to_actual(hold[f]));
  }
  return out;
}

}  // namespace

std::string default_gnuplot() {
  const char* env = std::getenv("TILTH_GNUPLOT");
  return env && *env ? std::string(env) : std::string("gnuplot");
}

void PlotOutput::append(PlotOutput other) {
  files.insert(files.end(), other.files.begin(), other.files.end());
  images.insert(images.end(), other.images.begin(), other.images.end());
  messages.insert(messages.end(), other.messages.begin(), other.messages.end());
  gnuplot_found = gnuplot_found && other.gnuplot_found;
}

fs::path find_program(const std::string& program) {
  if (program.empty()) return {};
  if (program.find('/') != std::string::npos)
    return ::access(program.c_str(), X_OK) == 0 ? fs::path(program) : fs::path();
  const char* path = std::getenv("PATH");
  std::string_view dirs = path ? path : "/usr/bin:/bin";
  while (!dirs.empty()) {
    const std::size_t colon = dirs.find(':');
    const std::string dir(dirs.substr(0, colon));
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
    if (colon == std::string_view::npos) break;
    dirs.remove_prefix(colon + 1);
  }
  return {};
}

bool run_gnuplot(const std::string& program, const fs::path& script, const fs::path& directory, std::string& message) {
  const fs::path exe = find_program(program);
  if (exe.empty()) {
    message = fmt::format("gnuplot ('{}') not found", program);
    return false;
  }
  int err_pipe[2];
  if (::pipe(err_pipe) != 0) {
    message = fmt::format("cannot create a pipe: {}", std::strerror(errno));
    return false;
  }
  const std::string exe_text = exe.string();
  std::error_code resolved;
  const fs::path script_at = fs::absolute(script, resolved);  // the child changes directory first
  if (resolved) {
    message = fmt::format("cannot resolve the script path {}: {}", script.string(), resolved.message());
    return false;
  }
  const std::string script_text = script_at.string();
  const std::string dir_text = directory.string();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(err_pipe[0]);
    ::close(err_pipe[1]);
    message = fmt::format("cannot start gnuplot: {}", std::strerror(errno));
    return false;
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    ::dup2(err_pipe[1], STDERR_FILENO);
    ::dup2(err_pipe[1], STDOUT_FILENO);
    ::close(err_pipe[0]);
    ::close(err_pipe[1]);
    if (::chdir(dir_text.c_str()) != 0) ::_exit(126);
    char* const argv[] = {const_cast<char*>(exe_text.c_str()), const_cast<char*>(script_text.c_str()), nullptr};
    ::execv(exe_text.c_str(), argv);
    ::_exit(127);
  }
  ::close(err_pipe[1]);
  std::string output;
  char buffer[4096];
  for (;;) {
    const ssize_t got = ::read(err_pipe[0], buffer, sizeof buffer);
    if (got > 0) {
      output.append(buffer, static_cast<std::size_t>(got));
    } else if (got < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  ::close(err_pipe[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  while (!output.empty() && (output.back() == '\n' || output.back() == ' ')) output.pop_back();
  message = fmt::format("gnuplot failed ({}){}{}",
                        WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status)) : std::string("killed"),
                        output.empty() ? "" : ": ", output);
  return false;
}

PlotOutput write_pareto_chart(const ModelFit& fit, const PlotOptions& options) {
  check_options(options);
  const EffectScreening screening = standardised_effects(fit, options.alpha);
  std::vector<std::vector<std::string>> rows;
  int rank = 0;
  for (const auto& e : screening.effects)
    rows.push_back({std::to_string(++rank), e.term, format_number(e.t), format_number(std::abs(e.t)),
                    e.t >= 0 ? "1" : "-1", format_number(e.coef_coded)});
  const std::string csv = to_csv({"rank", "term", "t_value", "abs_t_value", "sign", "coef_coded"}, rows);
  std::string script = terminal_lines(options, "pareto", 900, 560);
  script += fmt::format(
      "set datafile separator \",\"\n"
      "set title {}\n"
      "set ylabel {}\n"
      "set style fill solid 0.85 border -1\n"
      "set boxwidth 0.7\n"
      "set xtics rotate by -45 nomirror\n"
      "set grid ytics\n"
      "set key top right\n"
      "set xrange [0.4:{}.6]\n"
      "set yrange [0:*]\n",
      gp_string(fmt::format("Pareto chart of standardised effects on {} ({})", fit.response, screening.method)),
      gp_string("|t-value|"), rows.size());
  const bool limits = std::isfinite(screening.t_limit);
  if (limits)
    script += fmt::format("t_limit = {}\nbonferroni = {}\n", format_number(screening.t_limit),
                          format_number(std::isfinite(screening.bonferroni_limit) ? screening.bonferroni_limit : screening.t_limit));
  script += "plot \"pareto.csv\" skip 1 using 1:($5 > 0 ? $4 : 1/0):xtic(2) with boxes lc rgb \"#c0504d\" title \"positive effect\", \\\n"
            "     \"pareto.csv\" skip 1 using 1:($5 < 0 ? $4 : 1/0):xtic(2) with boxes lc rgb \"#4f81bd\" title \"negative effect\"";
  if (limits)
    script += fmt::format(
        ", \\\n     t_limit with lines dt 2 lw 1.5 lc rgb \"black\" title sprintf(\"t limit (alpha {}) %.3f\", t_limit), \\\n"
        "     bonferroni with lines dt 3 lw 1.5 lc rgb \"#555555\" title sprintf(\"Bonferroni limit %.3f\", bonferroni)",
        options.alpha);
  script += "\n";
  return finish(options, "pareto", {{"pareto.csv", csv}}, script);
}

PlotOutput write_response_surface(const PolynomialModel& model, std::size_t a, std::size_t b, const PlotOptions& options) {
  check_options(options);
  const std::size_t k = model.factor_count();
  if (a >= k || b >= k || a == b) throw InputError("a response surface needs two different factors");
  std::vector<double> hold = options.hold_coded.empty() ? std::vector<double>(k, 0.0) : options.hold_coded;
  if (hold.size() != k) throw InputError("the held levels need one value per factor");
  const FactorRange& fa = model.factors[a];
  const FactorRange& fb = model.factors[b];
  const std::string stem = fmt::format("{}_{}", fa.name, fb.name);

  // Blank lines separate the scans so gnuplot sees a grid (most CSV readers skip them).
  std::string csv = fmt::format("{},{},{}\n", fa.name, fb.name, model.response);
  std::vector<double> x = hold;
  for (int i = 0; i < options.grid; ++i) {
    x[a] = -1.0 + 2.0 * i / (options.grid - 1);
    for (int j = 0; j < options.grid; ++j) {
      x[b] = -1.0 + 2.0 * j / (options.grid - 1);
      csv += fmt::format("{},{},{}\n", format_number(fa.to_actual(x[a])), format_number(fb.to_actual(x[b])),
                         format_number(model.predict_coded(x)));
    }
    csv += "\n";
  }
  // The ranges are the written grid's own extremes, so that no grid line falls outside them
  // by rounding (gnuplot would clip contour lines there).
  const double a_lo = std::min(fa.to_actual(-1.0), fa.to_actual(1.0)), a_hi = std::max(fa.to_actual(-1.0), fa.to_actual(1.0));
  const double b_lo = std::min(fb.to_actual(-1.0), fb.to_actual(1.0)), b_hi = std::max(fb.to_actual(-1.0), fb.to_actual(1.0));
  const std::string held = hold_description(model, hold, a, b);
  const std::string title = fmt::format("{} against {} and {}{}{}", model.response, fa.name, fb.name,
                                        held.empty() ? "" : "; ", held);
  const std::string data = "surface_" + stem + ".csv";
  const std::string common = fmt::format(
      "set datafile separator \",\"\n"
      "set title {}\n"
      "set xlabel {}\n"
      "set ylabel {}\n"
      "set palette rgbformulae 33,13,10\n"
      "set contour base\n"
      "set cntrparam levels auto 10\n"
      "set xrange [{}:{}]\n"
      "set yrange [{}:{}]\n",
      gp_string(title), gp_string(fa.name), gp_string(fb.name), format_number(a_lo), format_number(a_hi),
      format_number(b_lo), format_number(b_hi));

  std::string surface = terminal_lines(options, "surface_" + stem, 820, 640) + common;
  surface += fmt::format(
      "set zlabel {} rotate parallel\n"
      "unset contour\n"  // base contours would show through the surface; the contour plot has them
      "set pm3d at s\n"
      "set xyplane 0\n"
      "set view 60,35\n"
      "set grid\n"
      "unset key\n"
      "splot {} skip 1 using 1:2:3 with pm3d\n",
      gp_string(model.response), gp_string(data));
  PlotOutput out = finish(options, "surface_" + stem, {{data, csv}}, surface);

  std::string contour = terminal_lines(options, "contour_" + stem, 720, 620) + common;
  contour += fmt::format(
      "set view map\n"
      "set pm3d map\n"
      "set cntrlabel onecolor format \"%.4g\" start 5 interval 40\n"
      "set cblabel {}\n"
      "unset key\n"
      "splot {} skip 1 using 1:2:3 with pm3d nocontour, \"\" skip 1 using 1:2:3 with lines nosurface lc rgb \"black\" "
      "lw 1.2, \"\" skip 1 using 1:2:3 with labels nosurface\n",
      gp_string(model.response), gp_string(data));
  out.append(finish(options, "contour_" + stem, {}, contour));
  return out;
}

PlotOutput write_predicted_vs_actual(const ModelFit& fit, const PlotOptions& options) {
  check_options(options);
  std::vector<std::vector<std::string>> rows;
  for (Eigen::Index r = 0; r < fit.observed.size(); ++r)
    rows.push_back({std::to_string(r + 1), format_number(fit.observed(r)), format_number(fit.fitted(r)),
                    format_number(fit.residuals(r)), format_number(fit.leverage(r))});
  const std::string csv = to_csv({"run", "actual", "predicted", "residual", "leverage"}, rows);
  std::string script = terminal_lines(options, "predicted_vs_actual", 640, 600);
  script += fmt::format(
      "set datafile separator \",\"\n"
      "set title {}\n"
      "set xlabel \"actual\"\n"
      "set ylabel \"predicted\"\n"
      "set size ratio -1\n"
      "set grid\n"
      "set key top left\n"
      "lo = {}\nhi = {}\n"
      "set xrange [lo:hi]\nset yrange [lo:hi]\n"
      "plot x with lines dt 2 lc rgb \"#555555\" title \"predicted = actual\", \\\n"
      "     \"predicted_vs_actual.csv\" skip 1 using 2:3 with points pt 7 ps 0.8 lc rgb \"#c0504d\" title \"runs\"\n",
      gp_string(fmt::format("Predicted vs actual: {} (R^2 = {:.4f}{})", fit.response, fit.r2,
                            fit.saturated ? "; saturated model: R^2 is no measure of fit" : "")),
      format_number(std::min(fit.observed.minCoeff(), fit.fitted.minCoeff()) - 0.05 * (fit.observed.maxCoeff() - fit.observed.minCoeff() + 1e-12)),
      format_number(std::max(fit.observed.maxCoeff(), fit.fitted.maxCoeff()) + 0.05 * (fit.observed.maxCoeff() - fit.observed.minCoeff() + 1e-12)));
  return finish(options, "predicted_vs_actual", {{"predicted_vs_actual.csv", csv}}, script);
}

PlotOutput write_residual_plots(const ModelFit& fit, const PlotOptions& options) {
  check_options(options);
  const auto n = static_cast<std::size_t>(fit.observed.size());
  std::vector<std::vector<std::string>> rows;
  for (std::size_t r = 0; r < n; ++r) {
    const auto i = static_cast<Eigen::Index>(r);
    rows.push_back({std::to_string(r + 1), format_number(fit.fitted(i)), format_number(fit.residuals(i)),
                    format_number(fit.studentized_residuals(i))});
  }
  const std::string csv = to_csv({"run", "predicted", "residual", "studentized_residual"}, rows);
  // Normal probability plot: sorted residuals against Blom's normal scores.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return fit.residuals(static_cast<Eigen::Index>(x)) < fit.residuals(static_cast<Eigen::Index>(y));
  });
  const boost::math::normal_distribution<double> normal;
  std::vector<std::vector<std::string>> normal_rows;
  for (std::size_t i = 0; i < n; ++i) {
    const double pos = (static_cast<double>(i) + 1.0 - 0.375) / (static_cast<double>(n) + 0.25);
    normal_rows.push_back({std::to_string(order[i] + 1), format_number(fit.residuals(static_cast<Eigen::Index>(order[i]))),
                           format_number(boost::math::quantile(normal, pos))});
  }
  const std::string normal_csv = to_csv({"run", "residual", "normal_score"}, normal_rows);
  std::string script = terminal_lines(options, "residuals", 1100, 480);
  script += fmt::format(
      "set datafile separator \",\"\n"
      "set multiplot layout 1,2 title {}\n"
      "set grid\n"
      "unset key\n"
      "set title \"residuals vs predicted\"\n"
      "set xlabel \"predicted\"\n"
      "set ylabel \"residual\"\n"
      "plot 0 with lines dt 2 lc rgb \"#555555\", \"residuals.csv\" skip 1 using 2:3 with points pt 7 ps 0.8 lc rgb \"#4f81bd\"\n"
      "set title \"normal probability plot\"\n"
      "set xlabel \"residual\"\n"
      "set ylabel \"normal score\"\n"
      "plot \"residuals_normal.csv\" skip 1 using 2:3 with points pt 7 ps 0.8 lc rgb \"#4f81bd\"\n"
      "unset multiplot\n",
      gp_string(fmt::format("Residuals: {}", fit.response)));
  return finish(options, "residuals", {{"residuals.csv", csv}, {"residuals_normal.csv", normal_csv}}, script);
}

PlotOutput write_all_plots(const ModelFit& fit, const PlotOptions& options) {
  PlotOutput out = write_pareto_chart(fit, options);
  out.append(write_predicted_vs_actual(fit, options));
  out.append(write_residual_plots(fit, options));
  const PolynomialModel model = fit.polynomial();
  for (std::size_t a = 0; a < model.factor_count(); ++a)
    for (std::size_t b = a + 1; b < model.factor_count(); ++b) out.append(write_response_surface(model, a, b, options));
  // One "not found" line is enough.
  std::vector<std::string> unique;
  for (auto& m : out.messages)
    if (std::find(unique.begin(), unique.end(), m) == unique.end()) unique.push_back(m);
  if (!out.gnuplot_found) {
    unique.erase(std::remove_if(unique.begin(), unique.end(), [](const std::string& m) { return m.find("not found") != std::string::npos; }), unique.end());
    unique.insert(unique.begin(), fmt::format("gnuplot ('{}') not found: wrote the CSV data and .gp scripts to {}; run "
                                              "`gnuplot NAME.gp` there to draw them (Debian package gnuplot-nox)",
                                              options.gnuplot, options.directory.string()));
  }
  out.messages = std::move(unique);
  return out;
}

}  // namespace tilth::calibration
