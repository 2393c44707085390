// SPDX-License-Identifier: MIT
#pragma once
// The MPI back end: `mpirun -np N tilth-calibrate run ...`. Rank 0 runs the campaign and owns
// the run store (the same store, the same resume semantics as on one machine); ranks 1..N-1
// each run one simulation at a time in their own process and send back its observable file.
// On a cluster: one rank per node plus rank 0 (mpirun --map-by ppr:1:node), each simulation
// multi-threaded inside its node by the DEM core's OpenMP threads.
//
// Built with MPI when CMake finds it (TILTH_CALIBRATION_HAVE_MPI); without it a campaign
// started under mpirun with several ranks stops with a message saying so.
#include <memory>

#include "runner.hpp"

namespace tilth::calibration::campaign {

class MpiSession {
 public:
  MpiSession();   // MPI_Init when launched by mpirun (and built with MPI)
  ~MpiSession();  // MPI_Finalize
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  [[nodiscard]] int ranks() const { return size_; }
  [[nodiscard]] bool worker() const { return rank_ > 0; }
  // A worker's loop: run what rank 0 sends, each on `threads` DEM threads, until it says stop.
  // Returns the exit status.
  int serve(int threads = 1);
  // Rank 0: the executor that hands runs to the other ranks.
  [[nodiscard]] std::unique_ptr<Executor> executor();
  // Rank 0: tells the workers to stop.
  void finish();

 private:
  int rank_ = 0;
  int size_ = 1;
  bool initialised_ = false;
  bool finished_ = false;
};

}  // namespace tilth::calibration::campaign
