// SPDX-License-Identifier: MIT
#include "tilth/materials.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "tilth/error.hpp"

namespace tilth {

void Material::validate() const {
  auto positive = [&](const char* key, double value) {
    if (!(value > 0.0) || !std::isfinite(value))
      throw Error(fmt::format("material '{}': {} must be a positive number, got {}", name, key, value));
  };
  positive("density", density);
  positive("shear_modulus", shear_modulus);
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    throw Error(fmt::format("material '{}': poisson_ratio must be in (-1, 0.5), got {}", name, poisson_ratio));
}

double rayleigh_time(const Material& material, double radius) {
  return std::numbers::pi * radius * std::sqrt(material.density / material.shear_modulus) /
         (0.1631 * material.poisson_ratio + 0.8766);
}

}  // namespace tilth
