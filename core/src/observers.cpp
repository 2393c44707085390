// SPDX-License-Identifier: MIT
#include "tilth/observers.hpp"

#include <fmt/format.h>
#include <fmt/os.h>
#include <unistd.h>

#include "tilth/error.hpp"

namespace tilth {

namespace fs = std::filesystem;

void write_atomically(const fs::path& file, const std::string& text) {
  const fs::path temporary = file.string() + ".part";
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(fmt::format("cannot write {}", temporary.string()));
  out << text;
  // The last of the text reaches the file only at close: check after it, before the rename
  // puts a possibly truncated file in place of a good one.
  out.close();
  std::error_code ec;
  if (!out) {
    fs::remove(temporary, ec);
    throw Error(fmt::format("writing {} failed (disk full?); {} is left as it was", temporary.string(), file.string()));
  }
  fs::rename(temporary, file, ec);
  if (ec) throw Error(fmt::format("cannot rename {} to {}: {}", temporary.string(), file.string(), ec.message()));
}

namespace {

std::string pvd(const std::vector<double>& times, const char* prefix) {
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (std::size_t k = 0; k < times.size(); ++k)
    text += fmt::format("<DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}_{:05d}.vtp\"/>\n", times[k], prefix, k);
  text += "</Collection>\n</VTKFile>\n";
  return text;
}

template <class Get>
void data_array(std::string& text, const char* name, int components, std::size_t count, const char* type, Get get) {
  text += fmt::format("<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n", type, name, components);
  for (std::size_t k = 0; k < count; ++k) {
    get(text, k);
    text += '\n';
  }
  text += "</DataArray>\n";
}

}  // namespace

VtkWriter::VtkWriter(fs::path directory, double interval_s) : directory_(std::move(directory)), interval_(interval_s) {
  if (!(interval_ > 0.0)) throw Error("VTK frame interval must be positive");
}

void VtkWriter::on_start(const Simulation& simulation) {
  fs::create_directories(directory_);
  next_time_ = simulation.time();
}

void VtkWriter::on_step(const Simulation& simulation) {
  if (simulation.time() + 0.5 * simulation.time_step() < next_time_) return;
  write_frame(simulation);
  next_time_ += interval_;
}

void VtkWriter::on_finish(const Simulation& simulation) {
  if (times_.empty() || times_.back() < simulation.time()) write_frame(simulation);
}

void VtkWriter::write_frame(const Simulation& simulation) {
  const auto& p = simulation.particles();
  const std::size_t n = p.size();
  const std::size_t frame = times_.size();
  std::string text;
  text.reserve(200 * n + 1024);
  text += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  text += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n", n, n);
  text += "<PointData Scalars=\"radius\">\n";
  data_array(text, "id", 1, n, "UInt64", [&](std::string& t, std::size_t k) { t += fmt::format("{}", p.id[k]); });
  data_array(text, "radius", 1, n, "Float64", [&](std::string& t, std::size_t k) { t += fmt::format("{:.9g}", p.radius[k]); });
  data_array(text, "material", 1, n, "UInt32", [&](std::string& t, std::size_t k) { t += fmt::format("{}", p.material[k]); });
  auto vector = [&](const char* name, const std::vector<Vec3>& values) {
    data_array(text, name, 3, n, "Float64", [&](std::string& t, std::size_t k) {
      t += fmt::format("{:.9g} {:.9g} {:.9g}", values[k].x(), values[k].y(), values[k].z());
    });
  };
  vector("velocity", p.velocity);
  vector("angular_velocity", p.angular_velocity);
  text += "</PointData>\n<Points>\n";
  data_array(text, "position", 3, n, "Float64", [&](std::string& t, std::size_t k) {
    t += fmt::format("{:.9g} {:.9g} {:.9g}", p.position[k].x(), p.position[k].y(), p.position[k].z());
  });
  text += "</Points>\n<Verts>\n";
  data_array(text, "connectivity", 1, n, "Int64", [&](std::string& t, std::size_t k) { t += fmt::format("{}", k); });
  data_array(text, "offsets", 1, n, "Int64", [&](std::string& t, std::size_t k) { t += fmt::format("{}", k + 1); });
  text += "</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_atomically(directory_ / fmt::format("frame_{:05d}.vtp", frame), text);

  // Geometry surfaces, placed at their current pose.
  std::vector<Vec3> vertices;
  std::vector<double> buffer;
  for (const auto& body : simulation.geometry()) {
    const std::size_t count = body.shape->surface_triangles(nullptr, 0);
    buffer.resize(9 * count);
    (void)body.shape->surface_triangles(buffer.data(), count);
    for (std::size_t v = 0; v < 3 * count; ++v) vertices.push_back(body.to_world(Vec3(buffer[3 * v], buffer[3 * v + 1], buffer[3 * v + 2])));
  }
  const std::size_t triangles = vertices.size() / 3;
  text.clear();
  text += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  text += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
                      vertices.size(), triangles);
  text += "<Points>\n";
  data_array(text, "position", 3, vertices.size(), "Float64",
             [&](std::string& t, std::size_t k) { t += fmt::format("{:.9g} {:.9g} {:.9g}", vertices[k].x(), vertices[k].y(), vertices[k].z()); });
  text += "</Points>\n<Polys>\n";
  data_array(text, "connectivity", 1, vertices.size(), "Int64", [&](std::string& t, std::size_t k) { t += fmt::format("{}", k); });
  data_array(text, "offsets", 1, triangles, "Int64", [&](std::string& t, std::size_t k) { t += fmt::format("{}", 3 * (k + 1)); });
  text += "</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_atomically(directory_ / fmt::format("geometry_{:05d}.vtp", frame), text);

  times_.push_back(simulation.time());
  write_atomically(directory_ / "particles.pvd", pvd(times_, "frame"));
  write_atomically(directory_ / "geometry.pvd", pvd(times_, "geometry"));
}

GeometryForceWriter::GeometryForceWriter(fs::path file, double interval_s) : file_(std::move(file)), interval_(interval_s) {
  if (!(interval_ > 0.0)) throw Error("geometry force interval must be positive");
}

void GeometryForceWriter::on_start(const Simulation& simulation) {
  if (file_.has_parent_path()) fs::create_directories(file_.parent_path());
  out_.open(file_, std::ios::trunc);
  if (!out_) throw Error(fmt::format("cannot write {}", file_.string()));
  out_ << "time_s,geometry,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,tz_Nm,x_m,y_m,z_m\n" << std::flush;
  if (!out_) throw Error(fmt::format("writing {} failed (disk full?)", file_.string()));
  next_time_ = simulation.time();
}

namespace {

// A CSV field (RFC 4180): quoted where it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void GeometryForceWriter::on_step(const Simulation& simulation) {
  if (simulation.time() + 0.5 * simulation.time_step() < next_time_) return;
  next_time_ += interval_;
  for (const auto& body : simulation.geometry())
    out_ << fmt::format("{:.9g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", simulation.time(), csv_field(body.name),
                        body.force.x(), body.force.y(), body.force.z(), body.torque.x(), body.torque.y(), body.torque.z(),
                        body.position.x(), body.position.y(), body.position.z());
  out_.flush();
  if (!out_) throw Error(fmt::format("writing {} failed (disk full?)", file_.string()));
}

ProgressReporter::ProgressReporter(std::optional<double> end_time_s, std::FILE* stream) : end_time_(end_time_s), stream_(stream) {}

void ProgressReporter::on_start(const Simulation& simulation) {
  started_ = last_print_ = std::chrono::steady_clock::now();
  steps_at_start_ = simulation.step_count();
  interactive_ = isatty(fileno(stream_)) != 0;
}

void ProgressReporter::on_step(const Simulation& simulation) {
  if ((simulation.step_count() & 63U) != 0) return;  // look at the clock only now and then
  const auto now = std::chrono::steady_clock::now();
  if (now - last_print_ < std::chrono::seconds(1)) return;
  last_print_ = now;
  print(simulation, false);
}

void ProgressReporter::on_finish(const Simulation& simulation) { print(simulation, true); }

void ProgressReporter::print(const Simulation& simulation, bool final_line) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const double steps = static_cast<double>(simulation.step_count() - steps_at_start_);
  const double rate = wall > 0.0 ? steps / wall : 0.0;
  std::string eta = "?";
  if (end_time_ && rate > 0.0) {
    const double remaining_steps = std::max(0.0, (*end_time_ - simulation.time()) / simulation.time_step());
    eta = fmt::format("{:.0f} s", remaining_steps / rate);
  }
  const std::string line = fmt::format("t = {:.4f}{} s  step {}  {:.0f} steps/s  {} particles  {} contacts  wall {:.1f} s  ETA {}",
                                       simulation.time(), end_time_ ? fmt::format(" / {:.4f}", *end_time_) : std::string(),
                                       simulation.step_count(), rate, simulation.particles().size(), simulation.contact_count(), wall,
                                       final_line ? std::string("done") : eta);
  // On a terminal, one line redrawn in place; in a log, one line per report.
  if (interactive_)
    fmt::print(stream_, "\r{:<110}{}", line, final_line ? "\n" : "");
  else
    fmt::print(stream_, "{}\n", line);
  std::fflush(stream_);
}

}  // namespace tilth
