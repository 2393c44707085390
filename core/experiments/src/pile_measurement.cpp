// SPDX-License-Identifier: MIT
// The repose-angle measurement operator: the silhouette path shared by simulated piles and
// photos, the 3-D sector fit, the core packing, and the observables.
#include "tilth/experiments/pile_measurement.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

#include "tilth/error.hpp"

namespace tilth::experiments {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg_per_rad = 180.0 / pi;

// ---------------------------------------------------------------------------------------------
// Input checks

void check_silhouette(const Silhouette& s) {
  if (s.width <= 0 || s.height <= 0 ||
      s.mask.size() != static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height)) {
    throw Error(fmt::format("pile silhouette: malformed, {} x {} pixels with {} mask bytes", s.width, s.height,
                            s.mask.size()));
  }
  if (!std::isfinite(s.metres_per_pixel) || s.metres_per_pixel <= 0.0) {
    throw Error(fmt::format("pile silhouette: the scale must be a positive number of metres per pixel, not {}",
                            s.metres_per_pixel));
  }
  if (!std::isfinite(s.axis_column)) {
    throw Error("pile silhouette: the axis column is not finite");
  }
}

void check_window(const ProfileOptions& o) {
  if (!(o.window_low >= 0.0 && o.window_low < o.window_high && o.window_high <= 1.0)) {
    throw Error(fmt::format("pile measurement: the fit window must satisfy 0 <= low < high <= 1 (fractions of the "
                            "pile height), not low {} and high {}",
                            o.window_low, o.window_high));
  }
  if (o.toe_exclusion_height && !(std::isfinite(*o.toe_exclusion_height) && *o.toe_exclusion_height >= 0.0)) {
    throw Error(fmt::format("pile measurement: the toe exclusion height must be a length >= 0 m, not {}",
                            *o.toe_exclusion_height));
  }
}

// The fit window in metres; throws when the toe exclusion or the fractions leave none.
std::pair<double, double> window_of(const ProfileOptions& o, double pile_height, double toe, const char* what) {
  const auto window = fit_window_heights(o.window_low, o.window_high, pile_height, toe);
  if (!window) {
    throw Error(fmt::format("{}: the pile is {:.4g} m high, so the fit window {:.0f} %..{:.0f} % of the height "
                            "above the toe exclusion of {:.4g} m is empty",
                            what, pile_height, 100.0 * o.window_low, 100.0 * o.window_high, toe));
  }
  return *window;
}

void check_particles(std::span<const Vec3> centres, std::span<const double> radii, const char* what) {
  if (centres.empty()) {
    throw Error(fmt::format("{}: there are no particles (empty pile)", what));
  }
  if (centres.size() != radii.size()) {
    throw Error(fmt::format("{}: {} centres but {} radii", what, centres.size(), radii.size()));
  }
  for (std::size_t i = 0; i < centres.size(); ++i) {
    if (!centres[i].allFinite() || !std::isfinite(radii[i]) || radii[i] <= 0.0) {
      throw Error(fmt::format("{}: particle {} has centre ({}, {}, {}) m and radius {} m; need finite values and "
                              "a positive radius",
                              what, i, centres[i].x(), centres[i].y(), centres[i].z(), radii[i]));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Least squares

struct LineFit {
  double intercept = 0.0;  // y at x = 0
  double slope = 0.0;      // dy/dx
  double slope_se = 0.0;
  double rms = 0.0;
};

// Ordinary least squares y = a + b x, with centred sums for accuracy. Needs n >= 3, spread x.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0.0;
  double sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  LineFit f;
  f.slope = sxx > 0.0 ? sxy / sxx : 0.0;
  f.intercept = my - f.slope * mx;
  double ssr = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = y[i] - f.intercept - f.slope * x[i];
    ssr += e * e;
  }
  f.rms = std::sqrt(ssr / n);
  f.slope_se = (x.size() > 2 && sxx > 0.0) ? std::sqrt(ssr / (n - 2.0) / sxx) : not_measured;
  return f;
}

// The quadratic coefficient q2 of y = q0 + q1 x + q2 x^2 (x centred and scaled, so that the
// columns are well conditioned); NaN when the points cannot determine it.
double quadratic_term(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<Eigen::Index>(x.size());
  if (n < 3) {
    return not_measured;
  }
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  double var = 0.0;
  for (const double v : x) {
    var += (v - mx) * (v - mx);
  }
  const double sx = std::sqrt(var / static_cast<double>(n));
  if (!(sx > 0.0)) {
    return not_measured;
  }
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = (x[static_cast<std::size_t>(i)] - mx) / sx;
    a(i, 0) = 1.0;
    a(i, 1) = t;
    a(i, 2) = t * t;
    b(i) = y[static_cast<std::size_t>(i)];
  }
  const auto qr = a.colPivHouseholderQr();
  if (qr.rank() < 3) {
    return not_measured;
  }
  const Eigen::VectorXd c = qr.solve(b);
  return c(2) / (sx * sx);
}

const char* side_name(PileSides side) { return side == PileSides::left ? "left" : "right"; }

// ---------------------------------------------------------------------------------------------
// One flank of the silhouette

FlankFit fit_flank(PileSides side, std::vector<BoundaryPoint> boundary, double lo, double hi, double pile_height,
                   double metres_per_pixel) {
  FlankFit f;
  f.side = side;
  f.boundary = std::move(boundary);
  std::vector<double> h;
  std::vector<double> u;
  std::vector<double> r;
  double toe = 0.0;
  for (auto& p : f.boundary) {
    toe = std::max(toe, std::abs(p.u));
    p.in_window = p.h >= lo && p.h <= hi;
    if (p.in_window) {
      h.push_back(p.h);
      u.push_back(p.u);
      r.push_back(std::abs(p.u));
    }
  }
  f.n_fit = h.size();
  if (f.n_fit < 3) {
    throw Error(fmt::format("pile silhouette: the {} flank has {} boundary rows in the fit window {:.4g}..{:.4g} m "
                            "(pile {:.4g} m high, {:.3g} m per pixel); at least 3 are needed",
                            side_name(side), f.n_fit, lo, hi, pile_height, metres_per_pixel));
  }
  // Regress u on h: the window chooses rows by h, the regressor (see FlankFit).
  const LineFit line = fit_line(h, u);
  f.run_intercept = line.intercept;
  f.run_per_rise = line.slope;
  f.rms_residual = line.rms;
  const double c1 = line.slope;
  f.angle_deg = std::atan2(1.0, std::abs(c1)) * deg_per_rad;
  f.angle_se_deg = line.slope_se / (1.0 + c1 * c1) * deg_per_rad;  // |d atan(1/c) / dc| = 1 / (1 + c^2)
  if (c1 != 0.0) {
    f.slope = 1.0 / c1;
    f.intercept = -line.intercept / c1;
    f.apex_deficit = f.intercept - pile_height;
  } else {
    f.slope = std::copysign(std::numeric_limits<double>::infinity(), side == PileSides::left ? 1.0 : -1.0);
  }
  f.base_radius = std::abs(line.intercept);
  f.toe_radius = toe;
  f.toe_runout = f.toe_radius - f.base_radius;
  f.curvature = quadratic_term(r, h);
  if (std::isfinite(f.curvature)) {
    const auto [rmin, rmax] = std::minmax_element(r.begin(), r.end());
    f.sagitta = f.curvature * (*rmax - *rmin) * (*rmax - *rmin) / 4.0;
  }
  return f;
}

// ---------------------------------------------------------------------------------------------
// Core packing

// Area of the intersection of two circles of radii a and b whose centres are d apart.
double lens_area(double a, double b, double d) {
  if (a <= 0.0 || b <= 0.0 || d >= a + b) {
    return 0.0;
  }
  if (d <= std::abs(a - b)) {
    const double m = std::min(a, b);
    return pi * m * m;
  }
  const double ca = std::clamp((d * d + a * a - b * b) / (2.0 * d * a), -1.0, 1.0);
  const double cb = std::clamp((d * d + b * b - a * a) / (2.0 * d * b), -1.0, 1.0);
  const double k = std::max(0.0, (-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b));
  return a * a * std::acos(ca) + b * b * std::acos(cb) - 0.5 * std::sqrt(k);
}

// Volume of the part of a sphere (radius r, centre at height zc, distance d from the axis) that
// lies in the cylinder of radius rc between heights z1 and z2.
double sphere_in_cylinder(double r, double zc, double d, double rc, double z1, double z2) {
  const double ta = std::max(z1 - zc, -r);
  const double tb = std::min(z2 - zc, r);
  if (tb <= ta || d >= rc + r) {
    return 0.0;
  }
  if (d + r <= rc) {  // the cylinder wall misses the sphere: a slab of the sphere, exactly
    return pi * (r * r * (tb - ta) - (tb * tb * tb - ta * ta * ta) / 3.0);
  }
  // Slices of height t have radius rho = sqrt(r^2 - t^2). With t = r sin(alpha) the integrand
  // lens(r cos alpha) r cos alpha is smooth except where the slice circle starts or stops
  // crossing the wall (rho = |rc - d|, rho = rc + d): split there and use 8-point Gauss-Legendre
  // on each piece, which is then exact to rounding for practical purposes.
  static constexpr std::array<double, 8> gx = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                               -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                               0.7966664774136267,  0.9602898564975363};
  static constexpr std::array<double, 8> gw = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                               0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                               0.2223810344533745, 0.1012285362903763};
  const double aa = std::asin(std::clamp(ta / r, -1.0, 1.0));
  const double ab = std::asin(std::clamp(tb / r, -1.0, 1.0));
  std::vector<double> cuts = {aa, ab};
  for (const double rho : {std::abs(rc - d), rc + d}) {
    if (rho < r) {
      const double alpha = std::acos(rho / r);
      for (const double c : {-alpha, alpha}) {
        if (c > aa && c < ab) {
          cuts.push_back(c);
        }
      }
    }
  }
  std::sort(cuts.begin(), cuts.end());
  double volume = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double half = 0.5 * (cuts[k + 1] - cuts[k]);
    const double mid = 0.5 * (cuts[k + 1] + cuts[k]);
    for (std::size_t q = 0; q < gx.size(); ++q) {
      const double alpha = mid + half * gx[q];
      const double rho = r * std::cos(alpha);
      volume += gw[q] * half * lens_area(rho, rc, d) * rho;  // dt = r cos(alpha) d alpha = rho d alpha
    }
  }
  return volume;
}

Estimate two_sided(double left, double right) {
  Estimate e;
  const bool l = std::isfinite(left);
  const bool r = std::isfinite(right);
  if (l && r) {
    e.value = 0.5 * (left + right);
    e.sd = std::abs(left - right) / std::sqrt(2.0);  // sample sd of two values
    e.n = 2;
  } else if (l || r) {
    e.value = l ? left : right;
    e.n = 1;
  }
  return e;
}

Estimate single(double value) {
  Estimate e;
  if (std::isfinite(value)) {
    e.value = value;
    e.n = 1;
  }
  return e;
}

// ---------------------------------------------------------------------------------------------
// Drawing for the overlay

struct Canvas {
  Image image;
  void set(int x, int y, std::array<std::uint8_t, 3> rgb) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) {
      return;
    }
    for (int c = 0; c < 3; ++c) {
      image.at(x, y, c) = rgb[static_cast<std::size_t>(c)];
    }
  }
  // A segment between continuous canvas coordinates, sampled every half pixel; `dash` > 0
  // leaves gaps of that many pixels.
  void line(double x0, double y0, double x1, double y1, std::array<std::uint8_t, 3> rgb, int dash = 0) {
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) {
      return;
    }
    // Clip the sampling to a generous box so that a near-horizontal line far off the canvas
    // does not cost millions of samples.
    const double length = std::hypot(x1 - x0, y1 - y0);
    const double limit = 4.0 * (image.width + image.height);
    const int steps = static_cast<int>(std::min(length, limit) * 2.0) + 1;
    for (int i = 0; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      const double along = t * std::min(length, limit);
      if (dash > 0 && (static_cast<int>(along) / dash) % 2 == 1) {
        continue;
      }
      set(static_cast<int>(std::floor(x0 + t * (x1 - x0))), static_cast<int>(std::floor(y0 + t * (y1 - y0))), rgb);
    }
  }
};

}  // namespace

// -------------------------------------------------------------------------------------------------

ProfileMeasurement measure_profile(const Silhouette& silhouette, const ProfileOptions& options) {
  check_silhouette(silhouette);
  check_window(options);
  ProfileMeasurement m;
  m.silhouette = select_pile_component(silhouette, options.base_contact_rows);
  const Silhouette& s = m.silhouette;
  m.metres_per_pixel = s.metres_per_pixel;

  int top_row = -1;
  for (int row = 0; row < s.base_row && top_row < 0; ++row) {
    for (int col = 0; col < s.width; ++col) {
      if (s.filled(col, row)) {
        top_row = row;
        break;
      }
    }
  }
  // select_pile_component guarantees a pixel above the base, so top_row >= 0 here.
  m.pile_height = (s.base_row - top_row) * s.metres_per_pixel;
  const double toe = options.toe_exclusion_height.value_or(0.0);
  std::tie(m.window_low, m.window_high) = window_of(options, m.pile_height, toe, "pile silhouette");

  // The outer boundary contour, one point per row and side. Rows rather than columns: the fit
  // window is a band of heights, so with one point per row the window selects on the
  // regressor (h) and the least-squares slope stays unbiased, and the outermost pixel of a row
  // is the paper's outer contour even where grains overhang. The outermost pixel of a row does
  // not depend on where exactly the axis is (except in the top rows, outside the window), so
  // an axis guessed from a photo does not move the angle.
  std::vector<BoundaryPoint> left;
  std::vector<BoundaryPoint> right;
  for (int row = top_row; row < s.base_row; ++row) {
    int first = -1;
    int last = -1;
    for (int col = 0; col < s.width; ++col) {
      if (s.filled(col, row)) {
        if (first < 0) {
          first = col;
        }
        last = col;
      }
    }
    if (first < 0) {
      continue;  // a row with no pile pixel inside the pile's height: only possible with holes in a photo
    }
    const double h = s.row_centre_height(row);
    // The outer edge of the outermost pixel: with centre sampling it is an unbiased estimate of
    // the outline (the outermost centre lies up to a pixel inside it).
    if (first < s.axis_column) {
      left.push_back({s.offset_of(first), h, false});
    }
    if (last + 1 > s.axis_column) {
      right.push_back({s.offset_of(last + 1.0), h, false});
    }
  }
  if (options.sides != PileSides::right) {
    m.left = fit_flank(PileSides::left, std::move(left), m.window_low, m.window_high, m.pile_height,
                       s.metres_per_pixel);
  }
  if (options.sides != PileSides::left) {
    m.right = fit_flank(PileSides::right, std::move(right), m.window_low, m.window_high, m.pile_height,
                        s.metres_per_pixel);
  }
  if (m.left && m.right) {
    // u_L(h) = u_R(h) where the two fitted lines cross.
    const double den = m.left->run_per_rise - m.right->run_per_rise;
    if (std::abs(den) > 1e-12) {
      const double h_cross = (m.right->run_intercept - m.left->run_intercept) / den;
      m.apex_rounding = h_cross - m.pile_height;
    }
  } else {
    m.apex_rounding = (m.left ? m.left : m.right)->apex_deficit;
  }
  return m;
}

SectorMeasurement fit_surface_sectors(std::span<const Vec3> centres, std::span<const double> radii,
                                      const Eigen::Vector2d& axis, double base_height, const ProfileOptions& window,
                                      const SectorOptions& options) {
  check_particles(centres, radii, "pile sectors");
  check_window(window);
  if (options.count < 1 || options.count > 360) {
    throw Error(fmt::format("pile sectors: the sector count must be 1..360, not {}", options.count));
  }
  if (!std::isfinite(options.bin_width) || options.bin_width < 0.0 || !std::isfinite(options.azimuth_offset_deg) ||
      !axis.allFinite() || !std::isfinite(base_height)) {
    throw Error(fmt::format("pile sectors: need a finite axis, base height, azimuth offset and a bin width >= 0 m "
                            "(got bin width {} m)",
                            options.bin_width));
  }
  const double r_mean = mean_radius(radii);
  const double bin = options.bin_width > 0.0 ? options.bin_width : 2.0 * r_mean;
  const double toe = window.toe_exclusion_height.value_or(4.0 * r_mean);

  SectorMeasurement m;
  m.pile_height = 0.0;
  double r_far = 0.0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const double top = centres[i].z() + radii[i] - base_height;
    if (top > 0.0) {
      m.pile_height = std::max(m.pile_height, top);
      r_far = std::max(r_far, std::hypot(centres[i].x() - axis.x(), centres[i].y() - axis.y()));
    }
  }
  if (!(m.pile_height > 0.0)) {
    throw Error(fmt::format("pile sectors: all {} particles lie below the base height z = {} m", centres.size(),
                            base_height));
  }
  std::tie(m.window_low, m.window_high) = window_of(window, m.pile_height, toe, "pile sectors");
  const double bins_d = std::floor(r_far / bin) + 1.0;
  if (bins_d * options.count > 5.0e7) {
    throw Error(fmt::format("pile sectors: a particle lies {:.4g} m from the axis, {:.0f} bins of {:.3g} m; is a "
                            "particle far from the pile?",
                            r_far, bins_d, bin));
  }
  const auto n_bins = static_cast<std::size_t>(bins_d);
  const auto n_sectors = static_cast<std::size_t>(options.count);
  const double sector_width = 2.0 * pi / options.count;
  const double offset = options.azimuth_offset_deg / deg_per_rad;

  // The top-most sphere of every (sector, radial bin).
  std::vector<SurfacePoint> best(n_sectors * n_bins, SurfacePoint{0.0, -1.0, false});
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const double top = centres[i].z() + radii[i] - base_height;
    if (top <= 0.0) {
      continue;
    }
    const double dx = centres[i].x() - axis.x();
    const double dy = centres[i].y() - axis.y();
    const double r = std::hypot(dx, dy);
    double psi = std::fmod(std::atan2(dy, dx) - offset, 2.0 * pi);
    if (psi < 0.0) {
      psi += 2.0 * pi;
    }
    const auto k = std::min(n_sectors - 1, static_cast<std::size_t>(psi / sector_width));
    const auto b = std::min(n_bins - 1, static_cast<std::size_t>(r / bin));
    auto& cell = best[k * n_bins + b];
    if (top > cell.h) {
      cell = SurfacePoint{r, top, false};
    }
  }

  std::vector<double> angles;
  for (std::size_t k = 0; k < n_sectors; ++k) {
    SectorFit fit;
    fit.azimuth_from_deg = options.azimuth_offset_deg + static_cast<double>(k) * 360.0 / options.count;
    fit.azimuth_to_deg = fit.azimuth_from_deg + 360.0 / options.count;
    for (std::size_t b = 0; b < n_bins; ++b) {
      if (best[k * n_bins + b].h > 0.0) {
        fit.profile.push_back(best[k * n_bins + b]);
      }
    }
    // Start from the bins in the height window, then choose bins by r where the line is in the
    // window, until the choice settles (a few rounds; capped against a two-cycle).
    std::vector<char> chosen(fit.profile.size());
    for (std::size_t j = 0; j < fit.profile.size(); ++j) {
      chosen[j] = fit.profile[j].h >= m.window_low && fit.profile[j].h <= m.window_high ? 1 : 0;
    }
    LineFit line;
    bool ok = false;
    for (int round = 0; round < 20; ++round) {
      std::vector<double> r;
      std::vector<double> h;
      for (std::size_t j = 0; j < fit.profile.size(); ++j) {
        if (chosen[j] != 0) {
          r.push_back(fit.profile[j].r);
          h.push_back(fit.profile[j].h);
        }
      }
      if (r.size() < 3) {
        ok = false;
        break;
      }
      line = fit_line(r, h);
      ok = line.slope < 0.0;
      if (!ok) {
        break;
      }
      const double r_in = (m.window_high - line.intercept) / line.slope;
      const double r_out = (m.window_low - line.intercept) / line.slope;
      bool changed = false;
      for (std::size_t j = 0; j < fit.profile.size(); ++j) {
        const char c = fit.profile[j].r >= r_in && fit.profile[j].r <= r_out ? 1 : 0;
        changed = changed || c != chosen[j];
        chosen[j] = c;
      }
      if (!changed) {
        break;
      }
    }
    if (ok) {
      fit.fitted = true;
      fit.slope = line.slope;
      fit.intercept = line.intercept;
      fit.angle_deg = std::atan(std::abs(line.slope)) * deg_per_rad;
      for (std::size_t j = 0; j < fit.profile.size(); ++j) {
        fit.profile[j].in_window = chosen[j] != 0;
        fit.n_fit += chosen[j] != 0 ? 1U : 0U;
      }
      angles.push_back(fit.angle_deg);
    }
    m.sectors.push_back(std::move(fit));
  }
  if (!angles.empty()) {
    const double mean = std::accumulate(angles.begin(), angles.end(), 0.0) / static_cast<double>(angles.size());
    double ss = 0.0;
    for (const double a : angles) {
      ss += (a - mean) * (a - mean);
    }
    m.angle.value = mean;
    m.angle.sd = angles.size() > 1 ? std::sqrt(ss / static_cast<double>(angles.size() - 1)) : not_measured;
    m.angle.n = static_cast<int>(angles.size());
  }
  return m;
}

CorePacking measure_core_packing(std::span<const Vec3> centres, std::span<const double> radii,
                                 const Eigen::Vector2d& axis, double base_height, double radius, double height_low,
                                 double height_high, double particle_density, int sectors) {
  check_particles(centres, radii, "pile core packing");
  if (!(std::isfinite(radius) && radius > 0.0) || !std::isfinite(height_low) || !std::isfinite(height_high) ||
      !(height_high > height_low) || !axis.allFinite() || !std::isfinite(base_height)) {
    throw Error(fmt::format("pile core packing: need a cylinder of positive radius and height, got radius {} m "
                            "between {} m and {} m above the base",
                            radius, height_low, height_high));
  }
  if (sectors < 1 || sectors > 360) {
    throw Error(fmt::format("pile core packing: the sector count must be 1..360, not {}", sectors));
  }
  if (!std::isnan(particle_density) && !(std::isfinite(particle_density) && particle_density > 0.0)) {
    throw Error(fmt::format("pile core packing: the particle density must be positive (kg/m^3), not {}",
                            particle_density));
  }
  CorePacking c;
  c.radius = radius;
  c.height_low = height_low;
  c.height_high = height_high;
  std::vector<double> volume(static_cast<std::size_t>(sectors), 0.0);
  const double sector_width = 2.0 * pi / sectors;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const double dx = centres[i].x() - axis.x();
    const double dy = centres[i].y() - axis.y();
    const double v = sphere_in_cylinder(radii[i], centres[i].z() - base_height, std::hypot(dx, dy), radius,
                                        height_low, height_high);
    if (v <= 0.0) {
      continue;
    }
    const double d = std::hypot(dx, dy);
    double psi = std::atan2(dy, dx);
    if (psi < 0.0) {
      psi += 2.0 * pi;
    }
    const auto n = static_cast<std::size_t>(sectors);
    const auto k = std::min(n - 1, static_cast<std::size_t>(psi / sector_width));
    if (n == 1) {
      volume[0] += v;
      continue;
    }
    // A sphere astride a sector boundary is shared by the cap beyond the boundary's plane (the
    // boundary is a half-plane from the axis; away from the axis it cuts the sphere as a
    // plane). Counting it whole in its centre's sector would make the sd over sectors measure
    // where lattice rows meet the boundaries rather than how the packing varies.
    const auto beyond = [&](double s) {  // fraction of the sphere beyond a plane s (>= 0) from its centre
      if (s >= radii[i]) {
        return 0.0;
      }
      const double a = radii[i] - s;
      return a * a * (2.0 * radii[i] + s) / (4.0 * radii[i] * radii[i] * radii[i]);
    };
    const double lower = static_cast<double>(k) * sector_width;
    const double f_lo = std::cos(psi - lower) > 0.0 ? beyond(d * std::sin(psi - lower)) : 0.0;
    const double f_hi = std::cos(lower + sector_width - psi) > 0.0 ? beyond(d * std::sin(lower + sector_width - psi)) : 0.0;
    const double scale = f_lo + f_hi > 1.0 ? 1.0 / (f_lo + f_hi) : 1.0;  // only for spheres on the axis
    volume[(k + n - 1) % n] += v * f_lo * scale;
    volume[(k + 1) % n] += v * f_hi * scale;
    volume[k] += v * (1.0 - (f_lo + f_hi) * scale);
  }
  const double cylinder = pi * radius * radius * (height_high - height_low);
  const double total = std::accumulate(volume.begin(), volume.end(), 0.0);
  c.solid_fraction.value = total / cylinder;
  c.solid_fraction.n = sectors;
  if (sectors > 1) {
    double ss = 0.0;
    for (const double v : volume) {
      const double phi = v / (cylinder / sectors);
      ss += (phi - c.solid_fraction.value) * (phi - c.solid_fraction.value);
    }
    c.solid_fraction.sd = std::sqrt(ss / (sectors - 1));
  }
  if (std::isfinite(particle_density)) {
    c.bulk_density.value = c.solid_fraction.value * particle_density;
    c.bulk_density.sd = c.solid_fraction.sd * particle_density;
    c.bulk_density.n = c.solid_fraction.n;
  }
  return c;
}

PileMeasurement summarise_pile(ProfileMeasurement profile, std::optional<SectorMeasurement> sectors,
                               std::optional<CorePacking> core) {
  PileMeasurement p;
  const auto value = [](const std::optional<FlankFit>& f, double FlankFit::*member) {
    return f ? (*f).*member : not_measured;
  };
  const auto& l = profile.left;
  const auto& r = profile.right;
  p.repose_angle = two_sided(value(l, &FlankFit::angle_deg), value(r, &FlankFit::angle_deg));
  p.repose_angle_left = single(value(l, &FlankFit::angle_deg));
  p.repose_angle_right = single(value(r, &FlankFit::angle_deg));
  if (l && r) {
    p.asymmetry = single(l->angle_deg - r->angle_deg);
  }
  p.pile_height = single(profile.pile_height);
  p.pile_base_radius = two_sided(value(l, &FlankFit::base_radius), value(r, &FlankFit::base_radius));
  p.pile_toe_radius = two_sided(value(l, &FlankFit::toe_radius), value(r, &FlankFit::toe_radius));
  p.toe_runout = two_sided(value(l, &FlankFit::toe_runout), value(r, &FlankFit::toe_runout));
  p.flank_curvature = two_sided(value(l, &FlankFit::curvature), value(r, &FlankFit::curvature));
  p.flank_sagitta = two_sided(value(l, &FlankFit::sagitta), value(r, &FlankFit::sagitta));
  p.apex_rounding = single(profile.apex_rounding);
  if (sectors) {
    p.repose_angle_sectors = sectors->angle;
    p.repose_angle_sectors_sd = Estimate{sectors->angle.sd, not_measured, sectors->angle.n};
  }
  if (core) {
    p.core_solid_fraction = core->solid_fraction;
    p.bulk_density = core->bulk_density;
  }
  p.profile = std::move(profile);
  p.sectors = std::move(sectors);
  p.core = std::move(core);
  return p;
}

namespace {
struct PileObservable {
  const char* name;
  Estimate PileMeasurement::*estimate;
  const char* unit;
};
constexpr std::array<PileObservable, 15> pile_observables = {{
    {"repose_angle", &PileMeasurement::repose_angle, "deg"},
    {"repose_angle_left", &PileMeasurement::repose_angle_left, "deg"},
    {"repose_angle_right", &PileMeasurement::repose_angle_right, "deg"},
    {"repose_angle_sectors", &PileMeasurement::repose_angle_sectors, "deg"},
    {"repose_angle_sectors_sd", &PileMeasurement::repose_angle_sectors_sd, "deg"},
    {"asymmetry", &PileMeasurement::asymmetry, "deg"},
    {"pile_height", &PileMeasurement::pile_height, "m"},
    {"pile_base_radius", &PileMeasurement::pile_base_radius, "m"},
    {"pile_toe_radius", &PileMeasurement::pile_toe_radius, "m"},
    {"toe_runout", &PileMeasurement::toe_runout, "m"},
    {"flank_curvature", &PileMeasurement::flank_curvature, "1/m"},
    {"flank_sagitta", &PileMeasurement::flank_sagitta, "m"},
    {"apex_rounding", &PileMeasurement::apex_rounding, "m"},
    {"core_solid_fraction", &PileMeasurement::core_solid_fraction, "1"},
    {"bulk_density", &PileMeasurement::bulk_density, "kg/m^3"},
}};
}  // namespace

std::vector<Observable> PileMeasurement::observables() const {
  std::vector<Observable> out;
  for (const auto& [name, estimate, unit] : pile_observables) {
    if (std::isfinite((this->*estimate).value)) {
      out.push_back(Observable{name, this->*estimate, unit});
    }
  }
  return out;
}

std::vector<ObservableSpec> PileMeasurement::observable_specs() {
  std::vector<ObservableSpec> specs;
  for (const auto& entry : pile_observables) specs.push_back({entry.name, entry.unit});
  return specs;
}

double mean_radius(std::span<const double> radii) {
  return std::accumulate(radii.begin(), radii.end(), 0.0) / static_cast<double>(radii.size());
}

std::optional<std::pair<double, double>> fit_window_heights(double window_low, double window_high, double pile_height,
                                                            double toe_exclusion_height) {
  const double lo = std::max(window_low * pile_height, toe_exclusion_height);
  const double hi = window_high * pile_height;
  if (!(hi > lo)) return std::nullopt;
  return std::pair{lo, hi};
}

bool core_inside_cone(double core_radius_fraction, double core_top_fraction) {
  return core_radius_fraction + core_top_fraction <= 1.0 + 1e-12;
}

PileMeasurement measure_simulated_pile(std::span<const Vec3> centres, std::span<const double> radii,
                                       const SimulatedPileOptions& options) {
  check_particles(centres, radii, "pile measurement");
  ProfileOptions profile_options = options.profile;
  if (!profile_options.toe_exclusion_height) {
    profile_options.toe_exclusion_height = 4.0 * mean_radius(radii);  // two mean diameters
  }
  if (!(options.core_radius_fraction > 0.0 && options.core_radius_fraction <= 1.0) ||
      !(options.core_top_fraction > 0.0 && options.core_top_fraction <= 1.0)) {
    throw Error(fmt::format("pile measurement: the core fractions must lie in (0, 1], not radius {} and top {}",
                            options.core_radius_fraction, options.core_top_fraction));
  }
  // A core reaching above the flank would count the air over its rim as pile.
  if (!core_inside_cone(options.core_radius_fraction, options.core_top_fraction)) {
    throw Error(fmt::format("pile measurement: core_radius_fraction + core_top_fraction must be at most 1 (the core's rim "
                            "inside the cone), not {} + {}",
                            options.core_radius_fraction, options.core_top_fraction));
  }
  const Silhouette silhouette = render_pile_silhouette(centres, radii, options.view);
  ProfileMeasurement profile = measure_profile(silhouette, profile_options);
  SectorMeasurement sectors = fit_surface_sectors(centres, radii, options.view.axis, options.view.base_height,
                                                  profile_options, options.sectors);
  std::optional<CorePacking> core;
  double base_radius = 0.0;
  int sides = 0;
  for (const auto* f : {&profile.left, &profile.right}) {
    if (*f) {
      base_radius += (*f)->base_radius;
      ++sides;
    }
  }
  base_radius /= sides;
  const double core_low = *profile_options.toe_exclusion_height;
  const double core_high = options.core_top_fraction * profile.pile_height;
  // A pile lower than twice the toe exclusion has no core slab: no bulk density then.
  if (core_high > core_low && base_radius > 0.0) {
    core = measure_core_packing(centres, radii, options.view.axis, options.view.base_height,
                                options.core_radius_fraction * base_radius, core_low, core_high,
                                options.particle_density, options.sectors.count);
  }
  return summarise_pile(std::move(profile), std::move(sectors), std::move(core));
}

Image profile_overlay_image(const ProfileMeasurement& profile, int scale) {
  const Silhouette& s = profile.silhouette;
  check_silhouette(s);
  if (scale < 1 || scale > 64) {
    throw Error(fmt::format("pile overlay: the scale must be 1..64, not {}", scale));
  }
  const int rows = std::max(s.height, s.base_row + 1);  // room for the base line below a rendered pile
  Canvas canvas{Image(s.width * scale, rows * scale, 3, 255)};
  for (int row = 0; row < s.height; ++row) {
    for (int col = 0; col < s.width; ++col) {
      if (s.filled(col, row)) {
        for (int dy = 0; dy < scale; ++dy) {
          for (int dx = 0; dx < scale; ++dx) {
            canvas.set(col * scale + dx, row * scale + dy, {200, 200, 200});
          }
        }
      }
    }
  }
  const double mpp = s.metres_per_pixel;
  const auto x_of = [&](double u) { return (s.axis_column + u / mpp) * scale; };
  const auto y_of = [&](double h) { return (s.base_row - h / mpp) * scale; };
  const double w = canvas.image.width;
  canvas.line(0.0, s.base_row * scale, w, s.base_row * scale, {0, 0, 0});
  canvas.line(x_of(0.0), 0.0, x_of(0.0), rows * scale, {0, 0, 0}, 4);
  for (const double h : {profile.window_low, profile.window_high}) {
    canvas.line(0.0, y_of(h), w, y_of(h), {0, 160, 0}, 4);
  }
  for (const auto* f : {&profile.left, &profile.right}) {
    if (!*f) {
      continue;
    }
    for (const auto& p : (*f)->boundary) {
      const std::array<std::uint8_t, 3> colour = p.in_window ? std::array<std::uint8_t, 3>{220, 0, 0}
                                                             : std::array<std::uint8_t, 3>{255, 150, 0};
      const double x = x_of(p.u);
      const double y = y_of(p.h);
      canvas.set(static_cast<int>(std::floor(x)) - (p.u > 0 ? 1 : 0), static_cast<int>(std::floor(y)), colour);
    }
    const double h_top = profile.pile_height;
    const auto u_at = [&](double h) { return (*f)->run_intercept + (*f)->run_per_rise * h; };
    canvas.line(x_of(u_at(0.0)), y_of(0.0), x_of(u_at(h_top)), y_of(h_top), {0, 60, 220});
  }
  return std::move(canvas.image);
}

void save_profile_overlay_png(const ProfileMeasurement& profile, const std::filesystem::path& file, int scale) {
  write_png(profile_overlay_image(profile, scale), file);
}

}  // namespace tilth::experiments
