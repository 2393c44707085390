// SPDX-License-Identifier: MIT
#pragma once
// Output writers and progress: the observers a run usually wants.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "tilth/simulation.hpp"

namespace tilth {

// Writes `text` to `file` through a temporary (file.part) and a rename, so a reader never sees
// half a file; throws tilth::Error, leaving `file` as it was, when writing or closing fails.
void write_atomically(const std::filesystem::path& file, const std::string& text);

// VTK XML PolyData frames of the particles (frame_NNNNN.vtp, with id, radius, velocity,
// angular velocity, material) and of the geometry surfaces (geometry_NNNNN.vtp), each series
// indexed by a .pvd file that ParaView opens. The .pvd is rewritten after every frame, so the
// frames written before a crash stay readable.
class VtkWriter final : public Observer {
 public:
  VtkWriter(std::filesystem::path directory, double interval_s);
  void on_start(const Simulation& simulation) override;
  void on_step(const Simulation& simulation) override;
  void on_finish(const Simulation& simulation) override;
  [[nodiscard]] std::size_t frames_written() const { return times_.size(); }

 private:
  void write_frame(const Simulation& simulation);
  std::filesystem::path directory_;
  double interval_;
  double next_time_ = 0.0;
  std::vector<double> times_;
};

// Force and torque on every geometry body, one CSV row per body and sample:
// time_s,geometry,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,tz_Nm,x_m,y_m,z_m. Flushed after each sample.
class GeometryForceWriter final : public Observer {
 public:
  GeometryForceWriter(std::filesystem::path file, double interval_s);
  void on_start(const Simulation& simulation) override;
  void on_step(const Simulation& simulation) override;

 private:
  std::filesystem::path file_;
  std::ofstream out_;
  double interval_;
  double next_time_ = 0.0;
};

// A progress line on stderr about once a second: simulated time, steps/s, particles, ETA.
class ProgressReporter final : public Observer {
 public:
  explicit ProgressReporter(std::optional<double> end_time_s, std::FILE* stream = stderr);
  void on_start(const Simulation& simulation) override;
  void on_step(const Simulation& simulation) override;
  void on_finish(const Simulation& simulation) override;

 private:
  void print(const Simulation& simulation, bool final_line);
  std::optional<double> end_time_;
  std::FILE* stream_;
  std::chrono::steady_clock::time_point started_, last_print_;
  std::uint64_t steps_at_start_ = 0;
  bool interactive_ = false;
};

}  // namespace tilth
