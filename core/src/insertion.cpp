// SPDX-License-Identifier: MIT
#include "tilth/insertion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "tilth/error.hpp"
#include "tilth/plugin/plugin.hpp"

namespace tilth {

SizeDistribution SizeDistribution::fixed(double radius) {
  if (!(radius > 0.0)) throw Error(fmt::format("particle radius must be positive, got {}", radius));
  return sieve({{2.0 * radius, 2.0 * radius, 1.0}});
}

SizeDistribution SizeDistribution::sieve(std::vector<SieveClass> classes) {
  if (classes.empty()) throw Error("a size distribution needs at least one class");
  double total = 0.0;
  for (const auto& c : classes) {
    if (!(c.d_min > 0.0) || !(c.d_max >= c.d_min))
      throw Error(fmt::format("sieve class [{}, {}] m: diameters must satisfy 0 < d_min <= d_max", c.d_min, c.d_max));
    if (!(c.mass_fraction >= 0.0)) throw Error("sieve class mass fractions must be >= 0");
    total += c.mass_fraction;
  }
  if (!(total > 0.0)) throw Error("sieve class mass fractions add up to zero");
  SizeDistribution distribution;
  std::vector<double> number(classes.size());
  for (std::size_t k = 0; k < classes.size(); ++k) {
    auto& c = classes[k];
    c.mass_fraction /= total;
    // E[d^3] for d uniform in [a, b] is (b^4 - a^4) / (4 (b - a)); a^3 when a = b.
    const double a = c.d_min, b = c.d_max;
    const double mean_cube = b > a ? (b * b * b * b - a * a * a * a) / (4.0 * (b - a)) : a * a * a;
    number[k] = c.mass_fraction / mean_cube;
  }
  const double number_total = std::accumulate(number.begin(), number.end(), 0.0);
  double running = 0.0;
  for (double n : number) {
    running += n / number_total;
    distribution.cumulative_number_fraction_.push_back(running);
  }
  distribution.cumulative_number_fraction_.back() = 1.0;
  distribution.classes_ = std::move(classes);
  return distribution;
}

double SizeDistribution::min_radius() const {
  double r = classes_.front().d_min;
  for (const auto& c : classes_) r = std::min(r, c.d_min);
  return 0.5 * r;
}
double SizeDistribution::max_radius() const {
  double r = 0.0;
  for (const auto& c : classes_) r = std::max(r, c.d_max);
  return 0.5 * r;
}
double SizeDistribution::radius(double u_class, double u_size) const {
  const auto found = std::upper_bound(cumulative_number_fraction_.begin(), cumulative_number_fraction_.end(), u_class);
  const auto& c = classes_[std::min<std::size_t>(found - cumulative_number_fraction_.begin(), classes_.size() - 1)];
  return 0.5 * (c.d_min + u_size * (c.d_max - c.d_min));
}

namespace {
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31U);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Random::Random(std::uint64_t seed) {
  for (auto& s : state_) s = splitmix64(seed);
}
std::uint64_t Random::next() {
  const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17U;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45);
  return result;
}
double Random::uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }

namespace {

class Insertion final : public abi::ParticleSource {
 public:
  Insertion(InsertionSettings settings, std::uint64_t seed) : settings_(std::move(settings)), random_(seed) {
    const auto& region = settings_.region;
    const double r = settings_.sizes.max_radius();
    if (region.shape == InsertionRegion::Shape::box) {
      if (((region.upper - region.lower).array() < 2.0 * r).any())
        throw Error("insertion box is smaller than a particle diameter in some direction");
    } else if (!(region.radius > r) || !(region.z_max - region.z_min >= 2.0 * r)) {
      throw Error("insertion cylinder is smaller than a particle diameter");
    }
  }
  double min_radius() const noexcept override { return settings_.sizes.min_radius(); }
  double max_radius() const noexcept override { return settings_.sizes.max_radius(); }
  bool finished() const noexcept override { return created_ >= settings_.count; }

  std::size_t emit(double time, abi::ParticleView existing, abi::NewParticle* out, std::size_t capacity) noexcept override {
    if (finished() || time < settings_.start_time) return 0;
    const double elapsed = time - settings_.start_time;
    // Compared as doubles: a rate of 1e25 /s makes elapsed * rate exceed any integer type, and
    // converting such a double to one is undefined (it gave a single particle).
    const double due_by_rate = std::floor(elapsed * settings_.rate) + 1.0;
    const std::size_t due = settings_.rate > 0.0 && due_by_rate < static_cast<double>(settings_.count)
                                ? static_cast<std::size_t>(due_by_rate)
                                : settings_.count;
    if (due <= created_) return 0;
    std::size_t wanted = std::min(due - created_, capacity);
    try {
      index_existing(existing);
    } catch (...) {
      return 0;
    }
    std::size_t made = 0;
    for (; made < wanted; ++made) {
      bool placed = false;
      const double radius = settings_.sizes.radius(random_.uniform(), random_.uniform());
      for (std::size_t attempt = 0; attempt < settings_.attempts && !placed; ++attempt) {
        const Vec3 centre = draw_centre(radius);
        if (overlaps(centre, radius, existing, out, made)) continue;
        for (int d = 0; d < 3; ++d) {
          out[made].position[d] = centre[d];
          out[made].velocity[d] = settings_.velocity[d];
        }
        out[made].radius = radius;
        placed = true;
      }
      if (!placed) break;  // the region is full for now; try again at a later step
    }
    created_ += made;
    return made;
  }

 private:
  Vec3 draw_centre(double radius) {
    const auto& region = settings_.region;
    if (region.shape == InsertionRegion::Shape::box) {
      Vec3 p;
      for (int d = 0; d < 3; ++d) p[d] = region.lower[d] + radius + random_.uniform() * (region.upper[d] - region.lower[d] - 2.0 * radius);
      return p;
    }
    // Uniform in the disc by rejection from its square, so draws stay platform-independent.
    const double reach = region.radius - radius;
    double x = 0.0, y = 0.0;
    do {
      x = (2.0 * random_.uniform() - 1.0) * reach;
      y = (2.0 * random_.uniform() - 1.0) * reach;
    } while (x * x + y * y > reach * reach);
    const double z = region.z_min + radius + random_.uniform() * (region.z_max - region.z_min - 2.0 * radius);
    return {region.centre.x() + x, region.centre.y() + y, z};
  }

  // Hash of the existing particles that can touch the region, in cells of the largest diameter.
  void index_existing(const abi::ParticleView& existing) {
    cell_size_ = 2.0 * settings_.sizes.max_radius();
    cells_.clear();
    const auto& region = settings_.region;
    Vec3 lower = region.lower, upper = region.upper;
    if (region.shape == InsertionRegion::Shape::cylinder) {
      lower = region.centre + Vec3(-region.radius, -region.radius, 0.0);
      upper = region.centre + Vec3(region.radius, region.radius, 0.0);
      lower.z() = region.z_min;
      upper.z() = region.z_max;
    }
    for (std::size_t k = 0; k < existing.count; ++k) {
      const Vec3 p(existing.position[3 * k], existing.position[3 * k + 1], existing.position[3 * k + 2]);
      const double reach = existing.radius[k] + cell_size_;
      // A non-finite position (a blown-up run, which the simulation stops) has no cell.
      if (!p.allFinite() || ((p.array() + reach) < lower.array()).any() || ((p.array() - reach) > upper.array()).any()) continue;
      max_existing_radius_ = std::max(max_existing_radius_, existing.radius[k]);
      cells_[key(p)].push_back(k);
    }
  }
  [[nodiscard]] std::int64_t key(const Vec3& p) const {
    auto c = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cell_size_)) & 0x1FFFFF; };
    return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
  }
  bool overlaps(const Vec3& centre, double radius, const abi::ParticleView& existing, const abi::NewParticle* made,
                std::size_t made_count) const {
    const double reach = radius + std::max(max_existing_radius_, settings_.sizes.max_radius());
    const int span = static_cast<int>(std::ceil(reach / cell_size_));
    for (int dx = -span; dx <= span; ++dx)
      for (int dy = -span; dy <= span; ++dy)
        for (int dz = -span; dz <= span; ++dz) {
          auto found = cells_.find(key(centre + cell_size_ * Vec3(dx, dy, dz)));
          if (found == cells_.end()) continue;
          for (std::size_t k : found->second) {
            const Vec3 p(existing.position[3 * k], existing.position[3 * k + 1], existing.position[3 * k + 2]);
            const double contact = radius + existing.radius[k];
            if ((p - centre).squaredNorm() < contact * contact) return true;
          }
        }
    for (std::size_t k = 0; k < made_count; ++k) {
      const Vec3 p(made[k].position[0], made[k].position[1], made[k].position[2]);
      const double contact = radius + made[k].radius;
      if ((p - centre).squaredNorm() < contact * contact) return true;
    }
    return false;
  }

  InsertionSettings settings_;
  Random random_;
  std::size_t created_ = 0;
  double cell_size_ = 1.0;
  double max_existing_radius_ = 0.0;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

}  // namespace

std::shared_ptr<abi::ParticleSource> make_insertion(const InsertionSettings& settings, std::uint64_t seed) {
  return std::make_shared<Insertion>(settings, seed);
}


}  // namespace tilth
