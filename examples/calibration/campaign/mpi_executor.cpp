// SPDX-License-Identifier: MIT
#include "mpi_executor.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#ifdef TILTH_CALIBRATION_HAVE_MPI
#include <mpi.h>
#endif

namespace tilth::calibration::campaign {

#ifdef TILTH_CALIBRATION_HAVE_MPI
namespace {

enum Tag : int { job_tag = 1, result_tag = 2, stop_tag = 3 };

void send_text(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// A message is "job index\nexperiment\nseed\nkey=value lines"; a result is
// "job index\nok|failed\nwall seconds\nobservable file or message".
class MpiExecutor final : public Executor {
 public:
  explicit MpiExecutor(int size) : size_(size) {}
  [[nodiscard]] int slots() const override { return size_ - 1; }
  [[nodiscard]] std::string describe() const override { return fmt::format("MPI: rank 0 and {} worker rank(s)", size_ - 1); }

  void execute(const std::vector<RunRequest>& jobs, const JobEvents& events) override {
    std::vector<int> idle;
    for (int r = 1; r < size_; ++r) idle.push_back(r);
    std::size_t next = 0, outstanding = 0;
    while (next < jobs.size() || outstanding > 0) {
      while (next < jobs.size() && !idle.empty()) {
        const RunRequest& r = jobs[next];
        events.started(next);
        send_text(fmt::format("{}\n{}\n{}\n{}", next, r.experiment, r.seed, encode_parameters(r.parameters)), idle.back(), job_tag);
        idle.pop_back();
        ++next;
        ++outstanding;
      }
      int ready = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, result_tag, MPI_COMM_WORLD, &ready, &status);
      if (!ready) {
        // Polling rather than a blocking receive keeps rank 0 off a busy core's run queue.
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      const std::string text = receive_text(status);
      idle.push_back(status.MPI_SOURCE);
      --outstanding;
      const auto a = text.find('\n'), b = text.find('\n', a + 1), c = text.find('\n', b + 1);
      const std::size_t job = std::stoul(text.substr(0, a));
      const std::string state = text.substr(a + 1, b - a - 1);
      const double wall = std::stod(text.substr(b + 1, c - b - 1));
      const std::string body = text.substr(c + 1);
      if (state == "ok") events.done(job, body, wall);
      else events.failed(job, fmt::format("rank {}: {}", status.MPI_SOURCE, body), wall);
    }
  }

 private:
  int size_;
};

}  // namespace

MpiSession::MpiSession() {
  // Only under a launcher: a plain `tilth-calibrate run` must not need an MPI runtime.
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE") && !std::getenv("PMIX_RANK")) return;
  MPI_Init(nullptr, nullptr);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (!initialised_) return;
  finish();
  MPI_Finalize();
}

void MpiSession::finish() {
  if (!initialised_ || rank_ != 0 || finished_) return;
  finished_ = true;
  for (int r = 1; r < size_; ++r) send_text("", r, stop_tag);
}

int MpiSession::serve(int threads) {
  for (;;) {
    MPI_Status status;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    const std::string text = receive_text(status);
    if (status.MPI_TAG == stop_tag) return 0;
    const auto a = text.find('\n'), b = text.find('\n', a + 1), c = text.find('\n', b + 1);
    const std::string job = text.substr(0, a);
    const std::string experiment = text.substr(a + 1, b - a - 1);
    const std::uint64_t seed = std::stoull(text.substr(b + 1, c - b - 1));
    const double start = now();
    std::string reply;
    try {
      const std::string observables = run_in_process(experiment, decode_parameters(text.substr(c + 1)), seed, false, threads);
      reply = fmt::format("{}\nok\n{}\n{}", job, now() - start, observables);
    } catch (const std::exception& e) {
      reply = fmt::format("{}\nfailed\n{}\n{}", job, now() - start, e.what());
    }
    send_text(reply, 0, result_tag);
  }
}

std::unique_ptr<Executor> MpiSession::executor() { return std::make_unique<MpiExecutor>(size_); }

#else  // built without MPI

MpiSession::MpiSession() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!size) size = std::getenv("PMI_SIZE");
  if (size && std::atoi(size) > 1)
    throw CampaignError("tilth-calibrate was built without MPI (CMake found no MPI), so it cannot run under mpirun with "
                        "several ranks: install libopenmpi-dev and reconfigure, or run without mpirun (--jobs N)");
}
MpiSession::~MpiSession() = default;
void MpiSession::finish() {}
int MpiSession::serve(int /*threads*/) { return 0; }
std::unique_ptr<Executor> MpiSession::executor() { return nullptr; }

#endif

}  // namespace tilth::calibration::campaign
