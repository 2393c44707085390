// SPDX-License-Identifier: MIT
#pragma once
// A Gaussian-process emulator of an expensive, noisy simulation: a few tens to a few hundred
// runs, a handful of inputs (best scaled to [0, 1]^d or [-1, 1]^d), one output.
//
//   y(x) = h(x)' beta + f(x) + eps,   f ~ GP(0, k),   eps ~ N(0, sigma_n^2) independent
//
// with k a Matern 5/2 or squared-exponential kernel with one length scale per input (ARD,
// Rasmussen & Williams 2006, eq. 4.17 and 5.1), h(x) = 1 (constant mean) or (1, x) (linear
// mean), and the nugget sigma_n^2 standing for the seed-to-seed scatter of repeated runs.
// The trend coefficients beta are integrated out under a flat prior, which is universal
// kriging: beta-hat is the generalised least-squares estimate and the predictive variance
// carries the extra term of its uncertainty (R&W Sec. 2.7, eq. 2.41, 2.42). The length scales,
// signal variance sigma_f^2 and nugget maximise the log marginal likelihood of R&W eq. 2.45
// (NLopt L-BFGS with analytic gradients from several seeded starts; same data and seed, same
// fit). Closed-form leave-one-out follows R&W Sec. 5.4.2 (eq. 5.12), extended to the
// estimated trend.

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "tilth_calibrate/json.hpp"

namespace tilth::calibration {

enum class GaussianProcessKernel { matern52, squared_exponential };
enum class GaussianProcessMean { constant, linear };

std::string_view kernel_name(GaussianProcessKernel kernel);  // "matern52", "squared_exponential"
std::string_view mean_name(GaussianProcessMean mean);        // "constant", "linear"
// Inverses of the names; throw InputError listing the accepted names.
GaussianProcessKernel parse_kernel(std::string_view name);
GaussianProcessMean parse_mean(std::string_view name);

// Hyperparameters in the units of the data (inputs as given, output as given).
struct GaussianProcessHyperparameters {
  std::vector<double> length_scales;  // one per input
  double signal_variance = 1.0;       // sigma_f^2: k(x, x)
  double noise_variance = 0.0;        // sigma_n^2: variance of a run about the latent function
};

struct GaussianProcessOptions {
  GaussianProcessKernel kernel = GaussianProcessKernel::matern52;
  GaussianProcessMean mean = GaussianProcessMean::constant;
  // false: the nugget is fixed at noise_variance (output units) and only the kernel is fitted.
  bool estimate_noise = true;
  double noise_variance = 0.0;
  // Set: no optimisation at all, these values are used as given (they must be positive and
  // finite, the noise non-negative; of the bounds below only the noise floor applies).
  std::optional<GaussianProcessHyperparameters> hyperparameters;

  int starts = 8;              // local searches: one from a default point, the rest seeded
  std::uint64_t seed = 1;
  int max_evaluations = 400;   // likelihood evaluations per start
  // Search box, relative to the data: length scale l_k in [min, max] x (range of input k);
  // signal variance in [min, max] x (output variance); noise variance in [min, max] x
  // (output variance). The noise floor keeps K = sigma_f^2 C + sigma_n^2 I factorisable; it
  // also applies to a fixed noise variance.
  double min_length_scale = 0.01;
  double max_length_scale = 100.0;
  double min_signal_variance = 1e-6;
  double max_signal_variance = 1e4;
  double min_noise_variance = 1e-10;
  double max_noise_variance = 10.0;
};

// The emulator at one point: the latent function f(x) ~ N(mean, variance) (the emulator's own
// uncertainty v), and the nugget, to be added for the distribution of a new run at x.
struct GaussianProcessPrediction {
  double mean = 0.0;
  double variance = 0.0;        // latent variance v(x), trend uncertainty included
  double noise_variance = 0.0;  // sigma_n^2 (plus any jitter the factorisation needed)
  double sd() const;                      // sqrt(variance)
  double predictive_variance() const { return variance + noise_variance; }  // of a new run
};

struct GaussianProcessBatchPrediction {
  Eigen::VectorXd mean;      // one per row of the points
  Eigen::VectorXd variance;  // latent variance
  double noise_variance = 0.0;
};

// Leave-one-out predictions of each training output from all the others, with the same
// hyperparameters (and the trend re-estimated without the point), in closed form.
struct GaussianProcessLeaveOneOut {
  Eigen::VectorXd mean;                    // mean of f(x_i) (= of y_i) given the other runs
  Eigen::VectorXd variance;                // latent variance of f(x_i) given the other runs
  Eigen::VectorXd predictive_variance;     // variance of y_i: variance + noise
  Eigen::VectorXd standardised_residuals;  // (y_i - mean_i) / sqrt(predictive_variance_i)
  double noise_variance = 0.0;
  // Mean over the runs of (y_i - mean_i)^2 - predictive_variance_i, or 0 when negative: the
  // variance of the emulator's error that its own predictive variance leaves out (a response
  // rougher than the kernel, a trend it cannot follow); in output units squared.
  [[nodiscard]] double excess_variance() const;
};

struct GaussianProcessFitInfo {
  int starts = 0;          // local searches run (0: hyperparameters given)
  int evaluations = 0;     // likelihood evaluations in all
  double jitter = 0.0;     // added to the diagonal of K (output units) for the Cholesky factor
  std::vector<double> start_log_likelihoods;  // best value reached from each start (data units)
};

class GaussianProcess {
public:
  GaussianProcess() = default;
  // Same as default construction followed by fit.
  GaussianProcess(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& outputs,
                  const GaussianProcessOptions& options = {});

  // inputs: n x d, one run a row; outputs: n. Throws InputError for mismatched sizes, fewer
  // than 2 runs (for a linear mean, fewer than d + 2), non-finite values, a linear mean with
  // an input that does not vary, or bad options.
  void fit(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& outputs, const GaussianProcessOptions& options = {});

  bool fitted() const { return n_ > 0; }
  Eigen::Index size() const { return n_; }         // runs
  Eigen::Index dimension() const { return d_; }    // inputs
  const Eigen::MatrixXd& inputs() const { return x_; }
  const Eigen::VectorXd& outputs() const { return y_; }
  const GaussianProcessOptions& options() const { return options_; }

  // Throws InputError unless x has dimension() values, all finite (or before fit).
  GaussianProcessPrediction predict(std::span<const double> x) const;
  GaussianProcessPrediction predict(const Eigen::VectorXd& x) const;
  // One prediction per row of points (m x d). Pass a named Eigen::MatrixXd: an Eigen
  // expression converts to both VectorXd and MatrixXd and the call is ambiguous.
  GaussianProcessBatchPrediction predict(const Eigen::MatrixXd& points) const;

  // The fitted hyperparameters (the nugget without jitter).
  const GaussianProcessHyperparameters& hyperparameters() const { return hyper_; }
  // GLS trend estimate in data units: (beta_0) or (beta_0, beta_1, ..., beta_d) for
  // mean beta_0 + sum_k beta_k x_k.
  const std::vector<double>& trend_coefficients() const { return beta_; }
  // R&W eq. 2.45 in data units (the trend integrated out with a flat prior on beta for the
  // basis (1, x) as given): the restricted log likelihood maximised by fit.
  double log_marginal_likelihood() const;
  const GaussianProcessFitInfo& fit_info() const { return info_; }

  GaussianProcessLeaveOneOut leave_one_out() const;

  // The training data, kernel, mean and hyperparameters; from_json refits with them fixed,
  // which reproduces the emulator to rounding. from_json throws InputError on a bad document.
  json::Value to_json() const;
  static GaussianProcess from_json(const json::Value& document);

private:
  Eigen::MatrixXd basis(const Eigen::MatrixXd& u) const;
  void factorise();

  GaussianProcessOptions options_;
  Eigen::Index n_ = 0;
  Eigen::Index d_ = 0;
  Eigen::MatrixXd x_;        // as given
  Eigen::VectorXd y_;
  // Internal units: inputs u = (x - lower) / range per column, outputs (y - shift) / scale.
  Eigen::VectorXd lower_;
  Eigen::VectorXd range_;
  double shift_ = 0.0;
  double scale_ = 1.0;
  Eigen::MatrixXd u_;        // n x d
  Eigen::VectorXd ys_;       // standardised outputs
  Eigen::MatrixXd h_;        // n x m basis (1, u)
  // Internal hyperparameters: length scales in u units, variances in standardised units.
  Eigen::VectorXd length_;
  double signal_ = 1.0;
  double noise_ = 0.0;       // nugget (floored), standardised
  double jitter_ = 0.0;      // added to the diagonal for the Cholesky factor, standardised
  // Factorisation at the fitted hyperparameters.
  Eigen::LLT<Eigen::MatrixXd> chol_;      // K = L L'
  Eigen::MatrixXd kinv_h_;                // K^-1 H
  Eigen::LLT<Eigen::MatrixXd> chol_a_;    // A = H' K^-1 H
  Eigen::VectorXd beta_s_;                // GLS trend, internal units
  Eigen::VectorXd alpha_;                 // P y = K^-1 (y - H beta)
  double log_likelihood_s_ = 0.0;         // eq. 2.45, standardised units
  GaussianProcessHyperparameters hyper_;
  std::vector<double> beta_;
  GaussianProcessFitInfo info_;
};

}  // namespace tilth::calibration
