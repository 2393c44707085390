// SPDX-License-Identifier: MIT
#pragma once
// Analytic piles made of spheres for the measurement tests: lattices of equal spheres kept
// where the whole sphere lies under a known surface, so that the outline of their union runs
// parallel to that surface (inset by about a radius) and its angle is known exactly.
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "tilth/types.hpp"

namespace tilth::testing {

struct Spheres {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  void add(const Vec3& c, double r) {
    centres.push_back(c);
    radii.push_back(r);
  }
  void append(const Spheres& other) {
    centres.insert(centres.end(), other.centres.begin(), other.centres.end());
    radii.insert(radii.end(), other.radii.begin(), other.radii.end());
  }
  [[nodiscard]] std::size_t size() const { return centres.size(); }
};

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

// A test of whether a sphere (centre, radius) lies wholly inside the pile.
using Inside = std::function<bool(const Vec3& centre, double r)>;

// Simple cubic lattice, spacing 2r, over a box, shifted by a seeded random phase so that no
// lattice plane sits exactly on the axis (which would make every test case the same).
inline Spheres cubic_lattice(const Inside& inside, double r, double x_half, double y_half, double z_top,
                             std::uint32_t seed, double z0 = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * r);
  const double px = phase(rng);
  const double py = phase(rng);
  Spheres s;
  const double a = 2.0 * r;
  const int nx = static_cast<int>(std::ceil(x_half / a)) + 1;
  const int ny = static_cast<int>(std::ceil(y_half / a)) + 1;
  for (double z = z0 + r; z <= z0 + z_top; z += a) {
    for (int j = -ny; j <= ny; ++j) {
      for (int i = -nx; i <= nx; ++i) {
        const Vec3 c(i * a + px, j * a + py, z);
        if (inside(c, r)) {
          s.add(c, r);
        }
      }
    }
  }
  return s;
}

// Triangular (hexagonal) lattice of touching spheres in x-z, repeated along y every 2r: the
// densest packing of the x-z section, a different layering than the cubic lattice.
inline Spheres hexagonal_xz_lattice(const Inside& inside, double r, double x_half, double y_half, double z_top,
                                    std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * r);
  const double px = phase(rng);
  Spheres s;
  const double dz = std::sqrt(3.0) * r;
  const int nx = static_cast<int>(std::ceil(x_half / (2.0 * r))) + 1;
  const int ny = static_cast<int>(std::ceil(y_half / (2.0 * r)));
  int layer = 0;
  for (double z = r; z <= z_top; z += dz, ++layer) {
    const double shift = (layer % 2 == 0) ? 0.0 : r;
    for (int j = -ny; j <= ny; ++j) {
      for (int i = -nx; i <= nx; ++i) {
        const Vec3 c(2.0 * r * i + shift + px, 2.0 * r * j, z);
        if (inside(c, r)) {
          s.add(c, r);
        }
      }
    }
  }
  return s;
}

// Whole sphere under a cone of flank angle theta whose flank meets the base at radius rb
// around (ax, ay): the centre at least r below the surface, measured normal to it.
inline Inside under_cone(double theta_deg, double rb, double ax = 0.0, double ay = 0.0) {
  const double t = std::tan(deg(theta_deg));
  const double cos_t = std::cos(deg(theta_deg));
  const double h = rb * t;
  return [=](const Vec3& c, double r) {
    const double rho = std::hypot(c.x() - ax, c.y() - ay);
    return (h - rho * t - c.z()) * cos_t >= r;
  };
}

// Two half cones of one height: flank angle `left_deg` for x < ax, `right_deg` for x >= ax.
inline Inside under_asymmetric_cone(double left_deg, double right_deg, double height, double ax = 0.0) {
  return [=](const Vec3& c, double r) {
    const double a = deg(c.x() < ax ? left_deg : right_deg);
    const double rho = std::hypot(c.x() - ax, c.y());
    return (height - rho * std::tan(a) - c.z()) * std::cos(a) >= r;
  };
}

// A ridge: triangle of flank angle theta and half-width rb in x-z, for |y| <= y_half.
inline Inside under_ridge(double theta_deg, double rb, double y_half) {
  const double t = std::tan(deg(theta_deg));
  const double cos_t = std::cos(deg(theta_deg));
  const double h = rb * t;
  return [=](const Vec3& c, double r) { return std::abs(c.y()) <= y_half && (h - std::abs(c.x()) * t - c.z()) * cos_t >= r; };
}

// A lattice-filled cone, the workhorse: flank angle theta, base radius rb, spheres of radius r.
inline Spheres cone_pile(double theta_deg, double rb, double r, std::uint32_t seed, double ax = 0.0, double ay = 0.0) {
  const double h = rb * std::tan(deg(theta_deg));
  return cubic_lattice(under_cone(theta_deg, rb, ax, ay), r, rb + std::abs(ax) + 2 * r, rb + std::abs(ay) + 2 * r,
                       h, seed);
}

}  // namespace tilth::testing
