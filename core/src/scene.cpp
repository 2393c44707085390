// SPDX-License-Identifier: MIT
#include "tilth/scene.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "tilth/error.hpp"
#include "tilth/insertion.hpp"
#include "tilth/observers.hpp"

namespace tilth {

namespace fs = std::filesystem;

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// Where the nodes came from: the scene file, and the `--set` overrides that replaced parts of
// it (by key path, in the readers' `a.b[0].c` form), so that messages about an overridden
// value name the override instead of a position in the file.
class Origin {
 public:
  explicit Origin(std::string file) : file_(std::move(file)) {}

  void overridden(const std::string& path, const std::string& assignment) {
    // A later override replaces whatever earlier ones set inside it.
    std::erase_if(overrides_, [&](const auto& item) { return inside(item.first, path); });
    overrides_[path] = assignment;
  }
  // The override that the value at `path` comes from, if any (the innermost one).
  [[nodiscard]] const std::string* override_for(const std::string& path) const {
    const std::string* found = nullptr;
    std::size_t length = 0;
    for (const auto& [prefix, assignment] : overrides_)
      if (inside(path, prefix) && (found == nullptr || prefix.size() > length)) {
        found = &assignment;
        length = prefix.size();
      }
    return found;
  }
  // `file:line:column` of a mark, or the override `path` comes from.
  [[nodiscard]] std::string where(const YAML::Mark& mark, const std::string& path) const {
    if (const std::string* assignment = override_for(path)) return fmt::format("--set '{}'", *assignment);
    return mark.is_null() ? file_ : fmt::format("{}:{}:{}", file_, mark.line + 1, mark.column + 1);
  }

 private:
  static bool inside(const std::string& path, const std::string& prefix) {
    if (prefix.empty()) return true;
    return path.starts_with(prefix) && (path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[');
  }
  std::string file_;
  std::map<std::string, std::string> overrides_;
};

// A YAML node with the path and position it came from, for messages; `finish()` refuses keys
// nobody read. A mapping is checked as it is taken up: every key must be plain text, given once.
class Reader {
 public:
  Reader(YAML::Node node, std::shared_ptr<const Origin> origin, std::string path)
      : node_(std::move(node)), origin_(std::move(origin)), path_(std::move(path)) {
    if (node_.IsMap()) check_keys();
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(node_.Mark(), path_, what); }
  // `file:line:column`, or the `--set` override the node comes from.
  [[nodiscard]] std::string position() const { return origin_->where(node_.Mark(), path_); }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const YAML::Node& node() const { return node_; }

  [[nodiscard]] bool has(const std::string& key) const { return node_.IsMap() && node_[key]; }
  Reader child(const std::string& key) {
    if (!node_.IsMap()) fail("expected a mapping");
    used_.insert(key);
    YAML::Node value = node_[key];
    if (!value) fail(fmt::format("missing key '{}'", key));
    return Reader(value, origin_, join(key));
  }
  std::optional<Reader> optional(const std::string& key) {
    if (!node_.IsMap()) fail("expected a mapping");
    if (!node_[key]) return std::nullopt;
    return child(key);
  }
  std::vector<Reader> items() {
    if (!node_.IsSequence()) fail("expected a list");
    std::vector<Reader> result;
    for (std::size_t k = 0; k < node_.size(); ++k) result.emplace_back(node_[k], origin_, fmt::format("{}[{}]", path_, k));
    return result;
  }
  std::vector<std::pair<std::string, Reader>> entries() {
    if (!node_.IsMap()) fail("expected a mapping");
    std::vector<std::pair<std::string, Reader>> result;
    for (const auto& item : node_) {
      const auto key = item.first.as<std::string>();
      used_.insert(key);
      result.emplace_back(key, Reader(item.second, origin_, join(key)));
    }
    return result;
  }

  [[nodiscard]] double as_number(double low = -infinity, double high = infinity, const char* range_text = nullptr) const {
    if (!node_.IsScalar()) fail("expected a number");
    double value = 0.0;
    try {
      value = node_.as<double>();
    } catch (const YAML::Exception&) {
      fail(fmt::format("expected a number, got '{}'", node_.Scalar()));
    }
    if (!std::isfinite(value)) fail(fmt::format("expected a finite number, got {}", node_.Scalar()));
    if (value < low || value > high)
      fail(fmt::format("expected a number {}, got {}", range_text != nullptr ? range_text : fmt::format("in [{}, {}]", low, high), node_.Scalar()));
    return value;
  }
  [[nodiscard]] double as_positive() const {
    const double value = as_number(0.0, infinity, "> 0");
    if (!(value > 0.0)) fail(fmt::format("expected a number > 0, got {}", node_.Scalar()));
    return value;
  }
  [[nodiscard]] std::string as_text() const {
    if (!node_.IsScalar()) fail("expected a text value");
    return node_.Scalar();
  }
  [[nodiscard]] bool as_bool() const {
    bool value = false;
    if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) fail("expected true or false");
    return value;
  }
  [[nodiscard]] std::uint64_t as_count() const {
    const double value = as_number(0.0, 1e15, "in [0, 1e15]");
    if (value != std::floor(value)) fail(fmt::format("expected a whole number, got {}", node_.Scalar()));
    return static_cast<std::uint64_t>(value);
  }
  [[nodiscard]] Vec3 as_vec3() const {
    if (!node_.IsSequence() || node_.size() != 3) fail("expected a list of three numbers [x, y, z]");
    Vec3 v = Vec3::Zero();
    for (int d = 0; d < 3; ++d) v[d] = Reader(node_[d], origin_, fmt::format("{}[{}]", path_, d)).as_number();
    return v;
  }

  double number(const std::string& key, double low = -infinity, double high = infinity, const char* range_text = nullptr) {
    return child(key).as_number(low, high, range_text);
  }
  double positive(const std::string& key) { return child(key).as_positive(); }
  std::string text(const std::string& key) { return child(key).as_text(); }
  Vec3 vec3(const std::string& key) { return child(key).as_vec3(); }

  void finish(const std::string& accepted) const {
    if (!node_.IsMap()) return;
    for (const auto& item : node_) {
      const auto key = item.first.as<std::string>();
      if (!used_.contains(key)) Reader(item.first, origin_, join(key)).fail(fmt::format("unknown key (accepted here: {})", accepted));
    }
  }

 private:
  [[nodiscard]] std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail_at(const YAML::Mark& mark, const std::string& path, const std::string& what) const {
    throw SceneError(fmt::format("{}: key '{}': {}", origin_->where(mark, path), path.empty() ? std::string("(top level)") : path, what));
  }
  // yaml-cpp keeps every entry of a mapping whose key repeats, and `node[key]` would silently
  // take one of them; a key that is a list or mapping cannot be looked up at all.
  void check_keys() const {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& item : node_) {
      if (item.first.IsSequence() || item.first.IsMap()) fail_at(item.first.Mark(), path_, "a key must be plain text, not a list or mapping");
      const auto key = item.first.as<std::string>();
      // yaml-cpp reads `<<` as a plain key: the keys it should merge would silently be missing.
      if (key == "<<")
        fail_at(item.first.Mark(), join(key), "YAML merge keys (<<) are not supported: write the keys out, or use an alias (*name) for the whole mapping");
      const auto [first, inserted] = seen.emplace(key, item.first.Mark());
      if (inserted) continue;
      const YAML::Mark& mark = first->second;
      const std::string path = join(key);
      const bool from_file = origin_->override_for(path) == nullptr && !mark.is_null();
      fail_at(item.first.Mark(), path, from_file ? fmt::format("given twice (first at line {}, column {})", mark.line + 1, mark.column + 1) : std::string("given twice"));
    }
  }
  YAML::Node node_;
  std::shared_ptr<const Origin> origin_;
  std::string path_;
  std::set<std::string> used_;
};

// The parameter a contact model's error names (plugin::ParameterReader writes "parameter 'x': ..."
// and "unknown parameter 'x' (...)"), or "" when it names none.
std::string named_parameter(const std::string& message) {
  constexpr std::string_view marker = "parameter '";
  const auto begin = message.find(marker);
  if (begin == std::string::npos) return "";
  const auto end = message.find('\'', begin + marker.size());
  return end == std::string::npos ? "" : message.substr(begin + marker.size(), end - begin - marker.size());
}

// Fails at the parameter a plugin's (or a built-in shape's) error names, where the entry gives
// it (its line, or its --set); else at the entry's `parameters:` mapping; else at `fallback`.
[[noreturn]] void fail_at_parameter(Reader& entry, const Reader& fallback, const std::string& message) {
  if (!entry.has("parameters")) fallback.fail(message);
  Reader listed = entry.child("parameters");
  if (const std::string key = named_parameter(message); !key.empty() && listed.has(key)) listed.child(key).fail(message);
  listed.fail(message);
}

// Applies one `a.b.0.c=value` override to the tree; returns the key path it set, as the readers
// spell it (`a.b[0].c`).
// The places (key paths) of the tree under `node` that hold `target` itself: more than one
// where a YAML alias (*name) shares the node.
void places_of(const YAML::Node& node, const YAML::Node& target, const std::string& path, std::vector<std::string>& places) {
  if (node.is(target)) {
    places.push_back(path);
    return;
  }
  if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
      places_of(entry.second, target, path.empty() ? key : path + "." + key, places);
    }
  } else if (node.IsSequence()) {
    for (std::size_t k = 0; k < node.size(); ++k) places_of(node[k], target, fmt::format("{}[{}]", path, k), places);
  }
}

// An override below a node that an alias shares would change every place that holds it.
void require_unshared(const YAML::Node& root, const YAML::Node& node, const std::string& assignment) {
  std::vector<std::string> places;
  places_of(root, node, "", places);
  if (places.size() > 1)
    throw SceneError(fmt::format("--set '{}': {} is one YAML node shared by an alias with {}; the override would change them all: "
                                 "write it out in full where it should differ",
                                 assignment, places.front(), fmt::join(places.begin() + 1, places.end(), ", ")));
}

std::string apply_override(YAML::Node root, const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    throw SceneError(fmt::format("--set '{}': expected key.path=value", assignment));
  const std::string path = assignment.substr(0, equals);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(equals + 1));
  } catch (const YAML::Exception& error) {
    throw SceneError(fmt::format("--set '{}': the value is not valid YAML: {}", assignment, error.msg));
  }
  std::vector<std::string> keys;
  std::stringstream stream(path);
  for (std::string key; std::getline(stream, key, '.');) keys.push_back(key);
  YAML::Node node = root;
  std::string set_path;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const bool last = k + 1 == keys.size();
    if (node.IsSequence()) {
      std::size_t index = 0;
      const std::string& key = keys[k];
      // The whole key, digits only: "1abc", "-1" and " 1" are not indices.
      if (const auto [end, error] = std::from_chars(key.data(), key.data() + key.size(), index);
          key.empty() || error != std::errc{} || end != key.data() + key.size())
        throw SceneError(fmt::format("--set '{}': '{}' must be a list index (0, 1, ...)", assignment, key));
      if (index >= node.size()) throw SceneError(fmt::format("--set '{}': index {} is beyond the list's {} items", assignment, index, node.size()));
      set_path += fmt::format("[{}]", index);
      if (last) {
        node[index] = value;
        return set_path;
      }
      node.reset(node[index]);
      require_unshared(root, node, assignment);
    } else {
      if (!node.IsMap() && !node.IsNull() && node.IsDefined())
        throw SceneError(fmt::format("--set '{}': '{}' is not a mapping", assignment, fmt::join(keys.begin(), keys.begin() + static_cast<long>(k), ".")));
      set_path += set_path.empty() ? keys[k] : "." + keys[k];
      if (last) {
        node[keys[k]] = value;
        return set_path;
      }
      YAML::Node next = node[keys[k]];
      if (!next) throw SceneError(fmt::format("--set '{}': the scene has no key '{}'", assignment, fmt::join(keys.begin(), keys.begin() + static_cast<long>(k) + 1, ".")));
      node.reset(next);
      require_unshared(root, node, assignment);
    }
  }
  return set_path;
}

// Reads a `parameters:` mapping into the ABI form: numbers and texts, true and false as the
// texts "true" and "false" (so that a model asking for a number refuses them by name).
Parameters read_parameters(std::optional<Reader> reader, const fs::path& base) {
  Parameters parameters;
  if (!reader) return parameters;
  for (auto& [key, value] : reader->entries()) {
    if (!value.node().IsScalar()) value.fail("expected a number, true/false or a text");
    double number = 0.0;
    bool flag = false;
    if (YAML::convert<double>::decode(value.node(), number)) {
      parameters.set(key, number);
    } else if (YAML::convert<bool>::decode(value.node(), flag)) {
      parameters.set(key, std::string(flag ? "true" : "false"));
    } else {
      std::string text = value.as_text();
      // File names are relative to the scene file.
      if ((key == "file" || key.ends_with("_file")) && fs::path(text).is_relative()) text = (base / text).string();
      parameters.set(key, text);
    }
  }
  return parameters;
}

Quaternion read_rotation(Reader reader) {
  const Vec3 axis = reader.vec3("axis");
  if (axis.norm() == 0.0) reader.fail("rotation axis must not be zero");
  const double angle = reader.number("angle_deg");
  reader.finish("axis, angle_deg");
  return Quaternion(Eigen::AngleAxisd(angle * std::numbers::pi / 180.0, axis.normalized()));
}

RigidBodyDynamics read_dynamics(Reader reader) {
  RigidBodyDynamics dynamics;
  dynamics.mass = reader.positive("mass");
  if (auto value = reader.optional("principal_inertia")) {
    dynamics.principal_inertia = value->as_vec3();
    if (!(dynamics.principal_inertia.array() > 0.0).all()) value->fail("expected three positive moments of inertia (kg m^2)");
  }
  if (auto value = reader.optional("free_translation")) {
    auto axes = value->items();
    if (axes.size() != 3) value->fail("expected three booleans [x, y, z]");
    for (int d = 0; d < 3; ++d) dynamics.free_translation[static_cast<std::size_t>(d)] = axes[static_cast<std::size_t>(d)].as_bool();
  }
  if (auto value = reader.optional("free_rotation")) {
    dynamics.free_rotation = value->as_bool();
    if (dynamics.free_rotation && !reader.has("principal_inertia")) value->fail("a rotating body needs principal_inertia");
  }
  if (auto value = reader.optional("gravity")) dynamics.gravity = value->as_bool();
  reader.finish("mass, principal_inertia, free_translation, free_rotation, gravity");
  return dynamics;
}

InsertionRegion read_region(Reader reader) {
  InsertionRegion region;
  if (reader.has("box") && reader.has("cylinder")) reader.fail("give one of 'box' or 'cylinder', not both");
  if (reader.has("box")) {
    Reader box = reader.child("box");
    region.shape = InsertionRegion::Shape::box;
    region.lower = box.vec3("min");
    region.upper = box.vec3("max");
    if (((region.upper - region.lower).array() <= 0.0).any()) box.fail("box max must exceed min in every direction");
    box.finish("min, max");
  } else if (reader.has("cylinder")) {
    Reader cylinder = reader.child("cylinder");
    region.shape = InsertionRegion::Shape::cylinder;
    const Vec3 centre = cylinder.vec3("centre");
    region.centre = centre;
    region.radius = cylinder.positive("radius");
    region.z_min = cylinder.number("z_min");
    region.z_max = cylinder.number("z_max");
    if (region.z_max <= region.z_min) cylinder.fail("z_max must exceed z_min");
    cylinder.finish("centre, radius, z_min, z_max");
  } else {
    reader.fail("expected 'box' or 'cylinder'");
  }
  reader.finish("box, cylinder");
  return region;
}

Scene read_scene(YAML::Node root, const std::string& name, const fs::path& base, const SceneOptions& options) {
  auto origin = std::make_shared<Origin>(name);
  for (const auto& assignment : options.set) origin->overridden(apply_override(root, assignment), assignment);
  Reader top(root, origin, "");
  if (!root.IsMap()) top.fail("a scene must be a mapping with keys materials, interactions, ...");

  Scene scene;
  scene.file = name;
  auto host = options.plugins ? options.plugins : std::make_shared<PluginHost>();
  if (auto plugins = top.optional("plugins")) {
    for (auto& item : plugins->items()) {
      fs::path file = item.as_text();
      // Relative to the scene's folder, made absolute so that a message names where it looked.
      if (file.is_relative()) file = fs::absolute(base / file);
      try {
        host->load(file);
      } catch (const PluginError& error) {
        item.fail(error.what());
      }
    }
  }
  if (auto seed = top.optional("seed")) scene.seed = seed->as_count();
  if (options.seed) scene.seed = *options.seed;
  scene.simulation = std::make_unique<Simulation>(host);
  Simulation& simulation = *scene.simulation;
  auto& settings = simulation.settings();

  if (auto section = top.optional("simulation")) {
    if (auto gravity = section->optional("gravity")) settings.gravity = gravity->as_vec3();
    // A fixed step replaces the Rayleigh fraction: given both, one would be ignored. A --set of
    // one replaces the file's other; both in the file (or both set) is refused.
    auto step = section->optional("time_step");
    auto fraction = section->optional("rayleigh_fraction");
    if (step && fraction) {
      const bool step_set = origin->override_for("simulation.time_step") != nullptr;
      if (step_set == (origin->override_for("simulation.rayleigh_fraction") != nullptr))
        fraction->fail("give time_step or rayleigh_fraction, not both (a fixed time_step ignores the fraction)");
      (step_set ? fraction : step).reset();
    }
    if (step) settings.time_step = step->as_positive();
    if (fraction) settings.rayleigh_fraction = fraction->as_number(1e-6, 1.0, "in (0, 1]");
    if (auto skin = section->optional("skin")) settings.skin = skin->as_positive();
    if (auto sort = section->optional("sort_particles")) settings.sort_particles = sort->as_bool();
    if (auto domain = section->optional("domain")) {
      const Vec3 lower = domain->vec3("min"), upper = domain->vec3("max");
      if (((upper - lower).array() <= 0.0).any()) domain->fail("domain max must exceed min in every direction");
      domain->finish("min, max");
      settings.domain = std::pair(lower, upper);
    }
    section->finish("gravity, time_step, rayleigh_fraction, skin, sort_particles, domain");
  }
  if (options.threads) settings.threads = *options.threads;

  {
    Reader stop = top.child("stop");
    if (auto value = stop.optional("end_time")) {
      scene.stop.end_time = value->as_positive();
      scene.end_time_position = value->position();
    }
    if (auto value = stop.optional("max_steps")) scene.stop.max_steps = value->as_count();
    if (auto value = stop.optional("kinetic_energy_per_particle")) scene.stop.kinetic_energy_per_particle = value->as_positive();
    if (auto value = stop.optional("max_speed")) scene.stop.max_speed = value->as_positive();
    if (auto value = stop.optional("settle_after")) scene.stop.settle_after = value->as_number(0.0, infinity, ">= 0");
    if (auto value = stop.optional("check_interval")) scene.stop.check_interval = std::max<std::uint64_t>(1, value->as_count());
    if (!scene.stop.end_time && !scene.stop.max_steps) stop.fail("needs end_time or max_steps, so that a run always ends");
    stop.finish("end_time, max_steps, kinetic_energy_per_particle, max_speed, settle_after, check_interval");
  }

  for (auto& [material_name, entry] : top.child("materials").entries()) {
    Material material{material_name, entry.positive("density"), entry.positive("shear_modulus"),
                      entry.number("poisson_ratio", -1.0, 0.5, "in (-1, 0.5)")};
    if (material.poisson_ratio <= -1.0 || material.poisson_ratio >= 0.5)
      entry.child("poisson_ratio").fail(fmt::format("expected a number in (-1, 0.5), got {}", material.poisson_ratio));
    entry.finish("density, shear_modulus, poisson_ratio");
    try {
      simulation.add_material(material);
    } catch (const Error& error) {
      entry.fail(error.what());
    }
  }
  auto material_of = [&](Reader reader) {
    const std::string material_name = reader.as_text();
    try {
      return simulation.material_id(material_name);
    } catch (const Error&) {
      std::vector<std::string> names;
      for (const auto& m : simulation.materials()) names.push_back(m.name);
      reader.fail(fmt::format("unknown material '{}' (defined: {})", material_name, fmt::join(names, ", ")));
    }
  };

  // Each pair once, in either order: a second entry would silently replace the first.
  std::map<std::pair<MaterialId, MaterialId>, std::string> pairs_given;
  for (auto& entry : top.child("interactions").items()) {
    Reader pair = entry.child("materials");
    auto names = pair.items();
    if (names.size() != 2) pair.fail("expected two material names [a, b]");
    const MaterialId a = material_of(names[0]), b = material_of(names[1]);
    const auto [given, inserted] = pairs_given.emplace(std::minmax(a, b), fmt::format("'{}' ({})", pair.path(), pair.position()));
    if (!inserted)
      pair.fail(fmt::format("the pair [{}, {}] is given twice, first at {}", names[0].as_text(), names[1].as_text(), given->second));
    Reader model = entry.child("model");
    const Parameters parameters = read_parameters(entry.optional("parameters"), base);
    try {
      simulation.set_interaction(a, b, model.as_text(), parameters);
    } catch (const PluginError& error) {
      model.fail(error.what());
    } catch (const Error& error) {
      fail_at_parameter(entry, model, error.what());
    }
    entry.finish("materials, model, parameters");
  }

  if (auto section = top.optional("geometry")) {
    for (auto& entry : section->items()) {
      GeometryBody body;
      body.name = entry.text("name");
      Reader kind = entry.child("kind");
      body.material = material_of(entry.child("material"));
      if (auto value = entry.optional("position")) body.position = value->as_vec3();
      if (auto value = entry.optional("rotation")) body.orientation = read_rotation(*value);
      if (auto value = entry.optional("velocity")) body.velocity = value->as_vec3();
      if (auto value = entry.optional("angular_velocity")) body.angular_velocity = value->as_vec3();
      if (auto value = entry.optional("dynamics")) body.dynamics = read_dynamics(*value);
      const Parameters parameters = read_parameters(entry.optional("parameters"), base);
      try {
        body.shape = host->create_geometry(kind.as_text(), parameters);
      } catch (const PluginError& error) {
        kind.fail(error.what());
      } catch (const Error& error) {
        fail_at_parameter(entry, kind, error.what());
      }
      for (const auto& existing : simulation.geometry())
        if (existing.name == body.name) entry.child("name").fail(fmt::format("geometry '{}' is defined twice", body.name));
      entry.finish("name, kind, material, position, rotation, velocity, angular_velocity, dynamics, parameters");
      simulation.add_geometry(std::move(body));
    }
  }

  // Without particles there is nothing to step: said at the key (the set-up would say it without a line).
  if (!top.has("particles")) top.fail("no 'particles': a scene needs at least one particle source");
  {
    Reader section = top.child("particles");
    std::vector<Reader> sources = section.items();
    if (sources.empty()) section.fail("no particle source is given: a scene needs at least one");
    std::uint64_t source_index = 0;
    std::vector<MaterialId> particle_materials;
    for (auto& entry : sources) {
      Reader material_key = entry.child("material");
      const MaterialId material = material_of(material_key);
      // Every pair of materials that can touch needs an interaction: said here, at the particles'
      // material, rather than by the set-up without a line.
      auto require_interaction = [&](MaterialId other, const std::string& touching) {
        if (!pairs_given.contains(std::pair<MaterialId, MaterialId>(std::minmax(material, other))))
          material_key.fail(fmt::format("no interaction is defined between materials '{}' and '{}' ({}): add one under interactions",
                                        simulation.materials()[material].name, simulation.materials()[other].name, touching));
      };
      require_interaction(material, "these particles touch one another");
      for (const MaterialId other : particle_materials) require_interaction(other, "another source's particles");
      for (const GeometryBody& body : simulation.geometry()) require_interaction(body.material, fmt::format("geometry '{}'", body.name));
      particle_materials.push_back(material);
      // Each source draws from its own stream, derived from the scene seed.
      const std::uint64_t seed = scene.seed * 0x9E3779B97F4A7C15ULL + (++source_index);
      if (entry.has("kind")) {
        Reader kind = entry.child("kind");
        const Parameters parameters = read_parameters(entry.optional("parameters"), base);
        try {
          simulation.add_source(host->create_particle_source(kind.as_text(), parameters, seed), material);
        } catch (const PluginError& error) {
          kind.fail(error.what());
        } catch (const Error& error) {
          fail_at_parameter(entry, kind, error.what());
        }
        entry.finish("kind, material, parameters");
        continue;
      }
      InsertionSettings insertion;
      insertion.region = read_region(entry.child("region"));
      insertion.count = entry.child("count").as_count();
      if (auto value = entry.optional("rate")) insertion.rate = value->as_number(0.0, infinity, ">= 0");
      if (auto value = entry.optional("start_time")) insertion.start_time = value->as_number(0.0, infinity, ">= 0");
      if (auto value = entry.optional("velocity")) insertion.velocity = value->as_vec3();
      if (entry.has("radius") == entry.has("size_distribution")) entry.fail("give exactly one of 'radius' or 'size_distribution'");
      try {
        if (auto value = entry.optional("radius")) {
          insertion.sizes = SizeDistribution::fixed(value->as_positive());
        } else {
          std::vector<SieveClass> classes;
          for (auto& item : entry.child("size_distribution").items()) {
            classes.push_back({item.positive("d_min"), item.positive("d_max"), item.number("mass_fraction", 0.0, infinity, ">= 0")});
            if (classes.back().d_max < classes.back().d_min) item.fail("d_max must be >= d_min");
            item.finish("d_min, d_max, mass_fraction");
          }
          insertion.sizes = SizeDistribution::sieve(std::move(classes));
        }
        simulation.add_source(make_insertion(insertion, seed), material);
      } catch (const SceneError&) {
        throw;
      } catch (const Error& error) {
        entry.fail(error.what());
      }
      entry.finish("material, region, count, rate, start_time, velocity, radius, size_distribution");
    }
  }

  if (auto section = top.optional("output")) {
    if (auto value = section->optional("frame_interval")) scene.output.frame_interval = value->as_positive();
    if (auto value = section->optional("geometry_force_interval")) scene.output.geometry_force_interval = value->as_positive();
    if (auto value = section->optional("progress")) scene.output.progress = value->as_bool();
    section->finish("frame_interval, geometry_force_interval, progress");
  }
  top.finish("plugins, seed, simulation, stop, materials, interactions, geometry, particles, output");
  try {
    simulation.initialise();
  } catch (const SceneError&) {
    throw;
  } catch (const Error& error) {
    throw SceneError(fmt::format("{}: {}", name, error.what()));
  }
  return scene;
}

}  // namespace

Scene load_scene_text(const std::string& yaml, const std::string& name, const fs::path& base, const SceneOptions& options) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(yaml);
  } catch (const YAML::Exception& error) {
    throw SceneError(fmt::format("{}:{}:{}: not valid YAML: {}", name, error.mark.line + 1, error.mark.column + 1, error.msg));
  }
  // A second document (after `---`) would be ignored without a word.
  if (documents.size() > 1) {
    const int line = documents[1].Mark().line;
    throw SceneError(fmt::format("{}{}: a second YAML document (after '---'): a scene file holds one", name,
                                 line >= 0 ? fmt::format(":{}", line + 1) : ""));
  }
  return read_scene(documents.empty() ? YAML::Node() : documents.front(), name, base, options);
}

Scene load_scene(const fs::path& file, const SceneOptions& options) {
  std::error_code error;
  if (fs::is_directory(file, error)) throw SceneError(fmt::format("{}: is a folder, not a scene file", file.string()));
  std::ifstream in(file);
  if (!in) throw SceneError(fmt::format("{}: cannot open the scene file", file.string()));
  std::stringstream text;
  text << in.rdbuf();
  return load_scene_text(text.str(), file.string(), file.parent_path(), options);
}

void attach_outputs(Scene& scene, const fs::path& directory) {
  fs::create_directories(directory);
  if (scene.output.frame_interval) scene.simulation->add_observer(std::make_shared<VtkWriter>(directory / "frames", *scene.output.frame_interval));
  if (scene.output.geometry_force_interval)
    scene.simulation->add_observer(std::make_shared<GeometryForceWriter>(directory / "geometry_forces.csv", *scene.output.geometry_force_interval));
  if (scene.output.progress) scene.simulation->add_observer(std::make_shared<ProgressReporter>(scene.stop.end_time));
}

}  // namespace tilth
