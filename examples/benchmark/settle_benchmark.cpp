// SPDX-License-Identifier: MIT
// The settle benchmark that tilth is compared on with LIGGGHTS, LAMMPS and Yade: spheres on a
// loose lattice (from a LAMMPS data file, so every engine starts from the same state) fall into
// a 0.12 m x 0.12 m box and settle. Prints a table row and one RESULT line.
//
//   settle_benchmark --data FILE [--model hm|jkr] [--steps N] [--threads N] [--surface-energy G] [--final FILE]
#include <algorithm>
#include <tilth/shapes.hpp>
#include <tilth/simulation.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

struct Options {
  std::string data;
  std::string model = "hm";
  std::uint64_t steps = 20000;
  int threads = 1;
  double surface_energy = 0.4;  // J/m^2, for jkr
  std::string final_state;      // "x y z r" per sphere at the end, for the shared coordination count
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "settle_benchmark: %s\nusage: settle_benchmark --data FILE [--model hm|jkr] [--steps N] [--threads N]\n", why.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (k + 1 >= argc) usage("missing value for " + a);
    const std::string v = argv[++k];
    if (a == "--data") o.data = v;
    else if (a == "--model") o.model = v;
    else if (a == "--steps") o.steps = std::stoull(v);
    else if (a == "--threads") o.threads = std::stoi(v);
    else if (a == "--surface-energy") o.surface_energy = std::stod(v);
    else if (a == "--final") o.final_state = v;
    else usage("unknown option " + a);
  }
  if (o.data.empty()) usage("--data is required");
  if (o.model != "hm" && o.model != "jkr") usage("--model must be hm or jkr");
  return o;
}

// The box side from the data file's "0.0 L xlo xhi" line (gen_lattice.py), 0.12 m without one.
double box_side(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("xlo xhi") != std::string::npos) {
      std::istringstream fields(line);
      double lo = 0.0, hi = 0.0;
      if (fields >> lo >> hi && hi > lo) return hi - lo;
    }
    if (line.rfind("Atoms", 0) == 0) break;
  }
  return 0.12;
}

// Reads "id type diameter density x y z" atoms and "id vx vy vz wx wy wz" velocities.
void read_lammps_data(const std::string& file, tilth::Simulation& simulation, tilth::MaterialId material) {
  std::ifstream in(file);
  if (!in) usage("cannot open " + file);
  std::string line, section;
  std::vector<tilth::Vec3> velocity;
  auto& particles = simulation.particles();
  while (std::getline(in, line)) {
    if (line.rfind("Atoms", 0) == 0 || line.rfind("Velocities", 0) == 0) {
      section = line.substr(0, line.find(' '));
      continue;
    }
    std::istringstream fields(line);
    if (section == "Atoms") {
      long id = 0, type = 0;
      double diameter = 0, density = 0, x = 0, y = 0, z = 0;
      if (fields >> id >> type >> diameter >> density >> x >> y >> z) simulation.add_particle({x, y, z}, 0.5 * diameter, material);
    } else if (section == "Velocities") {
      long id = 0;
      double vx = 0, vy = 0, vz = 0;
      if (fields >> id >> vx >> vy >> vz) particles.velocity.at(static_cast<std::size_t>(id - 1)) = {vx, vy, vz};
    }
  }
}

double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb / 1024.0;
    }
  }
  return 0.0;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  tilth::Simulation simulation;
  auto& settings = simulation.settings();
  settings.time_step = 1.4e-5;
  settings.skin = 3e-4;
  settings.threads = o.threads;
  settings.sort_particles = true;
  const auto soil = simulation.add_material({"soil", 2610.0, 1.15e7, 0.41});
  tilth::Parameters parameters;
  // LIGGGHTS' cdt convention (R*, relative angular velocity), as the peers' decks run it.
  parameters.set("restitution", 0.522).set("friction", 0.6).set("rolling_friction", 0.04).set("rolling_model", std::string("cdt"));
  const std::string model = o.model == "hm" ? "hertz_mindlin" : "jkr";
  if (o.model == "jkr") parameters.set("surface_energy", o.surface_energy);
  simulation.set_interaction(soil, soil, model, parameters);

  const double side = box_side(o.data);
  auto wall = [&](const tilth::Vec3& at, const tilth::Vec3& normal) {
    tilth::GeometryBody body;
    body.name = "wall";
    body.shape = tilth::make_plane();
    body.material = soil;
    body.position = at;
    body.orientation = tilth::Quaternion::FromTwoVectors(tilth::Vec3::UnitZ(), normal);
    simulation.add_geometry(std::move(body));
  };
  wall({0, 0, 0}, tilth::Vec3::UnitZ());
  wall({0, 0, 0}, tilth::Vec3::UnitX());
  wall({side, 0, 0}, -tilth::Vec3::UnitX());
  wall({0, 0, 0}, tilth::Vec3::UnitY());
  wall({0, side, 0}, -tilth::Vec3::UnitY());
  read_lammps_data(o.data, simulation, soil);

  tilth::StopConditions stop;
  stop.max_steps = o.steps;
  const auto result = simulation.run(stop);
  const std::size_t n = simulation.particles().size();
  if (!o.final_state.empty()) {
    std::ofstream out(o.final_state);
    const auto& p = simulation.particles();
    std::vector<std::size_t> by_id(n);  // in the data file's order, whatever the slots became
    for (std::size_t k = 0; k < n; ++k) by_id[k] = k;
    std::sort(by_id.begin(), by_id.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    for (const std::size_t k : by_id)
      out << p.position[k].x() << ' ' << p.position[k].y() << ' ' << p.position[k].z() << ' ' << p.radius[k] << '\n';
  }
  std::printf("RESULT engine=tilth model=%s particles=%zu steps=%llu threads=%d wall_s=%.3f particle_steps_per_s=%.4g coordination=%.3f peak_rss_mb=%.1f rebuilds=%llu\n",
              o.model.c_str(), n, static_cast<unsigned long long>(result.steps), o.threads, result.wall_seconds,
              result.particle_steps_per_second, simulation.mean_coordination(), peak_rss_mb(),
              static_cast<unsigned long long>(simulation.neighbour_rebuilds()));
  return 0;
} catch (const std::exception& error) {
  std::fprintf(stderr, "settle_benchmark: %s\n", error.what());
  return 1;
}
