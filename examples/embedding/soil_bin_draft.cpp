// SPDX-License-Identifier: MIT
// A soil bin built in code (no scene file): soil spheres settle in a steel box, then a
// vertical tool plate is dragged through them at constant speed and the draft force (the
// force against the direction of travel) is printed as it goes.
//
//   soil_bin_draft [--particles N] [--settle S] [--drag S] [--speed V]
#include <tilth/insertion.hpp>
#include <tilth/shapes.hpp>
#include <tilth/simulation.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace {

struct Options {
  std::size_t particles = 3000;
  double settle_s = 0.4;   // s to pour and settle
  double drag_s = 0.3;     // s of dragging
  double speed = 0.1;      // m/s, tool speed
};

constexpr const char* usage = "usage: soil_bin_draft [--particles N] [--settle S] [--drag S] [--speed V]\n";

// A whole positive number or a positive finite one, else an error naming the option.
double positive_number(const std::string& name, const char* text) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value > 0.0) || !std::isfinite(value))
    throw std::runtime_error(name + " needs a positive number, not '" + text + "'");
  return value;
}

// nullopt: --help was asked for.
std::optional<Options> parse(int argc, char** argv) {
  Options options;
  for (int k = 1; k < argc; ++k) {
    const std::string name = argv[k];
    if (name == "--help" || name == "-h") return std::nullopt;
    if (name != "--particles" && name != "--settle" && name != "--drag" && name != "--speed")
      throw std::runtime_error("unknown option " + name + "\n" + usage);
    if (k + 1 >= argc) throw std::runtime_error(name + " needs a value\n" + usage);
    const char* value = argv[++k];
    const double x = positive_number(name, value);
    if (name == "--particles") {
      if (x != std::floor(x) || x > 1e9) throw std::runtime_error("--particles needs a whole number up to 1e9, not '" + std::string(value) + "'");
      options.particles = static_cast<std::size_t>(x);
    } else if (name == "--settle") {
      options.settle_s = x;
    } else if (name == "--drag") {
      options.drag_s = x;
    } else {
      options.speed = x;
    }
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) try {
  const auto parsed = parse(argc, argv);
  if (!parsed) {
    std::fputs(usage, stdout);
    return 0;
  }
  const Options& options = *parsed;
  tilth::Simulation simulation;  // finds the installed plugins by itself
  const auto soil = simulation.add_material({"soil", 2610.0, 1.15e7, 0.41});
  const auto steel = simulation.add_material({"steel_65mn", 7865.0, 7.9e10, 0.3});
  tilth::Parameters soil_soil, soil_steel;
  soil_soil.set("restitution", 0.5).set("friction", 0.6).set("rolling_friction", 0.1);
  soil_steel.set("restitution", 0.5).set("friction", 0.4).set("rolling_friction", 0.05);
  simulation.set_interaction(soil, soil, "hertz_mindlin", soil_soil);
  simulation.set_interaction(soil, steel, "hertz_mindlin", soil_steel);

  // The bin: 0.16 m long (x), 0.06 m wide (y), floor at z = 0, four rectangular walls.
  const double length = 0.16, width = 0.06, wall_height = 0.08;
  auto add_wall = [&](const char* name, std::shared_ptr<tilth::abi::GeometryShape> shape, const tilth::Vec3& at,
                      const tilth::Quaternion& turn) {
    tilth::GeometryBody body;
    body.name = name;
    body.shape = std::move(shape);
    body.material = steel;
    body.position = at;
    body.orientation = turn;
    return simulation.add_geometry(std::move(body));
  };
  const tilth::Quaternion upright_x(Eigen::AngleAxisd(0.5 * std::numbers::pi, tilth::Vec3::UnitY()));  // normal along x
  const tilth::Quaternion upright_y(Eigen::AngleAxisd(0.5 * std::numbers::pi, tilth::Vec3::UnitX()));  // normal along y
  add_wall("floor", tilth::make_rectangle(length, width), tilth::Vec3::Zero(), tilth::Quaternion::Identity());
  add_wall("wall_x0", tilth::make_rectangle(wall_height, width), {-0.5 * length, 0, 0.5 * wall_height}, upright_x);
  add_wall("wall_x1", tilth::make_rectangle(wall_height, width), {0.5 * length, 0, 0.5 * wall_height}, upright_x);
  add_wall("wall_y0", tilth::make_rectangle(length, wall_height), {0, -0.5 * width, 0.5 * wall_height}, upright_y);
  add_wall("wall_y1", tilth::make_rectangle(length, wall_height), {0, 0.5 * width, 0.5 * wall_height}, upright_y);

  tilth::InsertionSettings pour;
  pour.region.lower = {-0.5 * length + 0.002, -0.5 * width + 0.002, 0.005};
  pour.region.upper = {0.5 * length - 0.002, 0.5 * width - 0.002, 0.075};
  pour.sizes = tilth::SizeDistribution::sieve({{3e-3, 4e-3, 0.5}, {4e-3, 5e-3, 0.5}});
  pour.count = options.particles;
  simulation.add_source(tilth::make_insertion(pour, 42), soil);

  // The tool: a vertical plate 0.04 m wide reaching 0.03 m into the soil, standing near the
  // x0 wall while the soil settles around it, then moving along +x. Its rectangle's normal
  // faces the direction of travel.
  tilth::GeometryBody tool;
  tool.name = "tool";
  tool.shape = tilth::make_rectangle(0.03, 0.04);
  tool.material = steel;
  tool.position = {-0.5 * length + 0.012, 0.0, 0.015};
  tool.orientation = upright_x;
  const auto tool_id = simulation.add_geometry(std::move(tool));
  simulation.settings().domain = std::pair(tilth::Vec3(-length, -width, -0.01), tilth::Vec3(length, width, 0.2));

  tilth::StopConditions settle;
  settle.end_time = options.settle_s;
  auto settled = simulation.run(settle);
  std::printf("settled %zu spheres in %.2f s wall (%.3g particle-steps/s)\n", simulation.particles().size(), settled.wall_seconds,
              settled.particle_steps_per_second);
  simulation.geometry()[tool_id].velocity = {options.speed, 0.0, 0.0};

  std::printf("%10s %12s %12s\n", "time_s", "tool_x_m", "draft_N");
  const double end = simulation.time() + options.drag_s;
  double next_report = simulation.time();
  double draft_sum = 0.0;
  std::size_t samples = 0;
  while (simulation.time() < end) {
    simulation.step();
    const auto& body = simulation.geometry()[tool_id];
    draft_sum += -body.force.x();  // the soil pushes back against +x travel
    ++samples;
    if (simulation.time() >= next_report) {
      std::printf("%10.4f %12.4f %12.5f\n", simulation.time(), body.position.x(), -body.force.x());
      next_report += 0.02;
    }
  }
  std::printf("mean draft force over the drag: %.5f N\n", draft_sum / static_cast<double>(samples));
  return 0;
} catch (const std::exception& error) {
  std::fprintf(stderr, "soil_bin_draft: %s\n", error.what());
  return 1;
}
