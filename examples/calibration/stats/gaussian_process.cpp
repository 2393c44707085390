// SPDX-License-Identifier: MIT
// Gaussian-process emulator. Notation of Rasmussen & Williams (2006), "Gaussian Processes for
// Machine Learning" (R&W), except that the basis matrix H here is n x m (one row h(x_i)' per
// run), the transpose of R&W's m x n H.
//
// Internally the inputs are scaled per column to u = (x - min) / range (so the length-scale
// bounds are relative to each input's range) and the output is standardised,
// y_s = (y - mean) / sd; the kernel and the basis see only u and y_s. Because the basis always
// holds the constant (and, for the linear mean, the inputs), both scalings leave the
// predictions unchanged for given hyperparameters in data units.

#include "tilth_calibrate/gaussian_process.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>
#include <string>
#include <utility>

#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/random.hpp"

namespace tilth::calibration {
namespace {

// Correlation c(r) of the scaled distance r^2 = sum_k (u_k - u'_k)^2 / l_k^2 and
// g = -(dc/dr) / r, so that dc/d(log l_k) = g (u_k - u'_k)^2 / l_k^2.
//   squared exponential (R&W eq. 4.9 with ARD, eq. 5.1): c = exp(-r^2 / 2),         g = c
//   Matern 5/2 (R&W eq. 4.17), s = sqrt(5) r:  c = (1 + s + s^2 / 3) exp(-s),  g = 5/3 (1 + s) exp(-s)
struct KernelValue {
  double c = 1.0;
  double g = 1.0;
};

KernelValue kernel_value(GaussianProcessKernel kernel, double r2) {
  if (kernel == GaussianProcessKernel::squared_exponential) {
    const double c = std::exp(-0.5 * r2);
    return {c, c};
  }
  const double s = std::sqrt(5.0 * r2);
  const double e = std::exp(-s);
  return {(1.0 + s + s * s / 3.0) * e, (5.0 / 3.0) * (1.0 + s) * e};
}

double scaled_r2(const Eigen::MatrixXd& a, Eigen::Index i, const Eigen::MatrixXd& b, Eigen::Index j,
                 const Eigen::VectorXd& length) {
  double r2 = 0.0;
  for (Eigen::Index k = 0; k < a.cols(); ++k) {
    const double t = (a(i, k) - b(j, k)) / length(k);
    r2 += t * t;
  }
  return r2;
}

// Correlation matrix C(u, u) (unit diagonal); g_out, when given, receives the g values.
Eigen::MatrixXd correlation(const Eigen::MatrixXd& u, const Eigen::VectorXd& length, GaussianProcessKernel kernel,
                            Eigen::MatrixXd* g_out) {
  const Eigen::Index n = u.rows();
  Eigen::MatrixXd c(n, n);
  if (g_out) g_out->setZero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    c(j, j) = 1.0;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const KernelValue kv = kernel_value(kernel, scaled_r2(u, i, u, j, length));
      c(i, j) = c(j, i) = kv.c;
      if (g_out) (*g_out)(i, j) = (*g_out)(j, i) = kv.g;
    }
  }
  return c;
}

// Cross-correlation C(u, v): rows the training points, columns the points v.
Eigen::MatrixXd cross_correlation(const Eigen::MatrixXd& u, const Eigen::MatrixXd& v, const Eigen::VectorXd& length,
                                  GaussianProcessKernel kernel) {
  Eigen::MatrixXd c(u.rows(), v.rows());
  for (Eigen::Index j = 0; j < v.rows(); ++j)
    for (Eigen::Index i = 0; i < u.rows(); ++i) c(i, j) = kernel_value(kernel, scaled_r2(u, i, v, j, length)).c;
  return c;
}

// Cholesky factor of K, adding jitter to the diagonal (1e-10 of the mean diagonal, then ten
// times more, up to 1e-1) when the plain factorisation fails. Returns false if all fail.
bool cholesky_with_jitter(const Eigen::MatrixXd& k, Eigen::LLT<Eigen::MatrixXd>& llt, double& jitter) {
  const auto good = [&llt]() {
    if (llt.info() != Eigen::Success) return false;
    const auto diag = llt.matrixLLT().diagonal();
    return diag.allFinite() && (diag.array() > 0.0).all();
  };
  jitter = 0.0;
  llt.compute(k);
  if (good()) return true;
  const double base = 1e-10 * std::max(k.diagonal().mean(), std::numeric_limits<double>::min());
  Eigen::MatrixXd kj = k;
  for (int t = 0; t <= 9; ++t) {
    jitter = base * std::pow(10.0, t);
    kj.diagonal() = k.diagonal().array() + jitter;
    llt.compute(kj);
    if (good()) return true;
  }
  return false;
}

// The Gaussian-process quantities at one set of (internal) hyperparameters.
struct Factor {
  bool ok = false;
  Eigen::MatrixXd signal_part;       // sigma_f^2 C
  Eigen::MatrixXd g;                 // kernel g values (only when asked for)
  Eigen::LLT<Eigen::MatrixXd> chol;  // K = sigma_f^2 C + (sigma_n^2 + jitter) I = L L'
  double jitter = 0.0;
  Eigen::MatrixXd kinv_h;            // K^-1 H
  Eigen::LLT<Eigen::MatrixXd> chol_a;
  Eigen::VectorXd beta;              // GLS estimate
  Eigen::VectorXd alpha;             // P y = K^-1 (y - H beta)
  double log_likelihood = -std::numeric_limits<double>::infinity();
};

// Restricted log marginal likelihood, R&W eq. 2.45 (the trend beta integrated out with a
// vague prior, B^-1 -> 0):
//   log p(y | X) = -1/2 y' K^-1 y + 1/2 y' C y - 1/2 log|K| - 1/2 log|A| - (n - m)/2 log 2 pi,
//   A = H' K^-1 H,  C = K^-1 H A^-1 H' K^-1.
// With the GLS estimate beta = A^-1 H' K^-1 y (R&W eq. 2.40 without prior) and the residual
// r = y - H beta, y' K^-1 y - y' C y = r' K^-1 r = y' P y, P = K^-1 - C.
Factor factor_at(const Eigen::MatrixXd& u, const Eigen::VectorXd& y, const Eigen::MatrixXd& h,
                 GaussianProcessKernel kernel, const Eigen::VectorXd& length, double signal, double noise,
                 bool want_g) {
  Factor f;
  const Eigen::Index n = u.rows();
  const Eigen::Index m = h.cols();
  f.signal_part = signal * correlation(u, length, kernel, want_g ? &f.g : nullptr);
  Eigen::MatrixXd k = f.signal_part;
  k.diagonal().array() += noise;
  if (!cholesky_with_jitter(k, f.chol, f.jitter)) return f;
  f.kinv_h = f.chol.solve(h);
  const Eigen::MatrixXd a = h.transpose() * f.kinv_h;
  f.chol_a.compute(0.5 * (a + a.transpose()));
  if (f.chol_a.info() != Eigen::Success) return f;
  f.beta = f.chol_a.solve(f.kinv_h.transpose() * y);
  const Eigen::VectorXd r = y - h * f.beta;
  f.alpha = f.chol.solve(r);
  const double log_det_k = 2.0 * f.chol.matrixLLT().diagonal().array().log().sum();
  const double log_det_a = 2.0 * f.chol_a.matrixLLT().diagonal().array().log().sum();
  f.log_likelihood = -0.5 * r.dot(f.alpha) - 0.5 * log_det_k - 0.5 * log_det_a -
                     0.5 * static_cast<double>(n - m) * std::log(2.0 * std::numbers::pi);
  f.ok = std::isfinite(f.log_likelihood);
  return f;
}

// The likelihood as NLopt sees it: theta = (log l_1 .. log l_d, log sigma_f^2 [, log sigma_n^2])
// in internal units; NLopt minimises -log p.
struct Problem {
  const Eigen::MatrixXd* u = nullptr;
  const Eigen::VectorXd* y = nullptr;
  const Eigen::MatrixXd* h = nullptr;
  GaussianProcessKernel kernel = GaussianProcessKernel::matern52;
  bool estimate_noise = true;
  double fixed_noise = 0.0;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity();  // of -log p
  std::vector<double> best_theta;
};

// -log p and its gradient. The gradient of eq. 2.45 is R&W eq. 5.9 with K^-1 replaced by P
// (the trend integrated out):  d log p / d theta_j = 1/2 tr((P y y' P - P) dK/dtheta_j), with
//   dK/d log sigma_f^2 = sigma_f^2 C,   dK/d log sigma_n^2 = sigma_n^2 I,
//   dK_ab/d log l_k = sigma_f^2 g_ab (u_ak - u_bk)^2 / l_k^2.
double negative_log_likelihood(const std::vector<double>& theta, std::vector<double>& grad, void* data) {
  auto* p = static_cast<Problem*>(data);
  ++p->evaluations;
  const Eigen::Index d = p->u->cols();
  const Eigen::Index n = p->u->rows();
  Eigen::VectorXd length(d);
  for (Eigen::Index k = 0; k < d; ++k) length(k) = std::exp(theta[static_cast<std::size_t>(k)]);
  const double signal = std::exp(theta[static_cast<std::size_t>(d)]);
  const double noise = p->estimate_noise ? std::exp(theta[static_cast<std::size_t>(d + 1)]) : p->fixed_noise;
  const Factor f = factor_at(*p->u, *p->y, *p->h, p->kernel, length, signal, noise, !grad.empty());
  if (!f.ok) {
    std::fill(grad.begin(), grad.end(), 0.0);
    return 1e300;
  }
  const double value = -f.log_likelihood;
  if (value < p->best) {
    p->best = value;
    p->best_theta = theta;
  }
  if (!grad.empty()) {
    const Eigen::MatrixXd kinv = f.chol.solve(Eigen::MatrixXd::Identity(n, n));
    const Eigen::MatrixXd pmat = kinv - f.kinv_h * f.chol_a.solve(f.kinv_h.transpose());
    const Eigen::MatrixXd w = f.alpha * f.alpha.transpose() - pmat;  // P y y' P - P
    for (Eigen::Index k = 0; k < d; ++k) {
      double s = 0.0;
      for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index i = j + 1; i < n; ++i) {
          const double t = ((*p->u)(i, k) - (*p->u)(j, k)) / length(k);
          s += w(i, j) * f.g(i, j) * t * t;
        }
      grad[static_cast<std::size_t>(k)] = -signal * s;  // -(1/2) * 2 (both triangles) * ...
    }
    grad[static_cast<std::size_t>(d)] = -0.5 * (w.array() * f.signal_part.array()).sum();
    if (p->estimate_noise) grad[static_cast<std::size_t>(d + 1)] = -0.5 * noise * w.trace();
  }
  return value;
}

double sample_sd(const Eigen::VectorXd& y) {
  const double mean = y.mean();
  return std::sqrt((y.array() - mean).square().sum() / static_cast<double>(y.size() - 1));
}

void require_finite_positive(double value, std::string_view what) {
  if (!std::isfinite(value) || value <= 0.0)
    throw InputError(fmt::format("Gaussian process: {} must be a positive finite number (got {})", what, value));
}

void check_options(const GaussianProcessOptions& o, Eigen::Index d) {
  if (o.hyperparameters) {
    const auto& hp = *o.hyperparameters;
    if (static_cast<Eigen::Index>(hp.length_scales.size()) != d)
      throw InputError(fmt::format("Gaussian process: {} length scales given for {} inputs", hp.length_scales.size(), d));
    for (double l : hp.length_scales) require_finite_positive(l, "a length scale");
    require_finite_positive(hp.signal_variance, "the signal variance");
    if (!std::isfinite(hp.noise_variance) || hp.noise_variance < 0.0)
      throw InputError("Gaussian process: the noise variance must be finite and non-negative");
    return;
  }
  if (!o.estimate_noise && (!std::isfinite(o.noise_variance) || o.noise_variance < 0.0))
    throw InputError("Gaussian process: the fixed noise variance must be finite and non-negative");
  if (o.starts < 1 || o.starts > 1000) throw InputError("Gaussian process: starts must be 1 to 1000");
  if (o.max_evaluations < 1) throw InputError("Gaussian process: max_evaluations must be positive");
  const std::array<std::pair<double, double>, 3> bounds{{{o.min_length_scale, o.max_length_scale},
                                                         {o.min_signal_variance, o.max_signal_variance},
                                                         {o.min_noise_variance, o.max_noise_variance}}};
  for (const auto& [lo, hi] : bounds) {
    require_finite_positive(lo, "a lower bound");
    require_finite_positive(hi, "an upper bound");
    if (lo >= hi) throw InputError(fmt::format("Gaussian process: bound {} is not below {}", lo, hi));
  }
}

json::Value matrix_to_json(const Eigen::MatrixXd& x) {
  json::Value rows = json::Value::array();
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    std::vector<double> row(static_cast<std::size_t>(x.cols()));
    for (Eigen::Index k = 0; k < x.cols(); ++k) row[static_cast<std::size_t>(k)] = x(i, k);
    rows.push_back(json::Value::numbers(row));
  }
  return rows;
}

std::vector<double> numbers_of(const json::Value& v, std::string_view what) {
  std::vector<double> out;
  for (const json::Value& item : v.items(what)) out.push_back(item.as_number(what));
  return out;
}

}  // namespace

std::string_view kernel_name(GaussianProcessKernel kernel) {
  return kernel == GaussianProcessKernel::matern52 ? "matern52" : "squared_exponential";
}

std::string_view mean_name(GaussianProcessMean mean) {
  return mean == GaussianProcessMean::constant ? "constant" : "linear";
}

GaussianProcessKernel parse_kernel(std::string_view name) {
  if (name == "matern52") return GaussianProcessKernel::matern52;
  if (name == "squared_exponential") return GaussianProcessKernel::squared_exponential;
  throw InputError(fmt::format("unknown Gaussian-process kernel '{}' (expected matern52 or squared_exponential)", name));
}

GaussianProcessMean parse_mean(std::string_view name) {
  if (name == "constant") return GaussianProcessMean::constant;
  if (name == "linear") return GaussianProcessMean::linear;
  throw InputError(fmt::format("unknown Gaussian-process mean '{}' (expected constant or linear)", name));
}

double GaussianProcessPrediction::sd() const { return std::sqrt(variance); }

GaussianProcess::GaussianProcess(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& outputs,
                                 const GaussianProcessOptions& options) {
  fit(inputs, outputs, options);
}

Eigen::MatrixXd GaussianProcess::basis(const Eigen::MatrixXd& u) const {
  const bool linear = options_.mean == GaussianProcessMean::linear;
  Eigen::MatrixXd h(u.rows(), linear ? u.cols() + 1 : 1);
  h.col(0).setOnes();
  if (linear) h.rightCols(u.cols()) = u;
  return h;
}

void GaussianProcess::fit(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& outputs,
                          const GaussianProcessOptions& options) {
  const Eigen::Index n = inputs.rows();
  const Eigen::Index d = inputs.cols();
  if (outputs.size() != n)
    throw InputError(fmt::format("Gaussian process: {} input rows but {} outputs", n, outputs.size()));
  if (n < 2) throw InputError(fmt::format("Gaussian process: at least 2 runs are needed (got {})", n));
  if (d < 1) throw InputError("Gaussian process: the inputs have no columns");
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < d; ++k)
      if (!std::isfinite(inputs(i, k)))
        throw InputError(fmt::format("Gaussian process: input {} of run {} is not finite ({})", k + 1, i + 1, inputs(i, k)));
    if (!std::isfinite(outputs(i)))
      throw InputError(fmt::format("Gaussian process: the output of run {} is not finite ({})", i + 1, outputs(i)));
  }
  check_options(options, d);
  const bool linear = options.mean == GaussianProcessMean::linear;
  if (linear && n < d + 2)
    throw InputError(fmt::format("Gaussian process: a linear mean in {} inputs needs at least {} runs (got {})", d, d + 2, n));

  // Commit only once everything below has succeeded.
  GaussianProcess g;
  g.options_ = options;
  g.n_ = n;
  g.d_ = d;
  g.x_ = inputs;
  g.y_ = outputs;
  g.lower_ = inputs.colwise().minCoeff().transpose();
  g.range_ = inputs.colwise().maxCoeff().transpose() - g.lower_;
  for (Eigen::Index k = 0; k < d; ++k) {
    if (g.range_(k) > 0.0) continue;
    if (linear) throw InputError(fmt::format("Gaussian process: input {} takes one value only; a linear mean cannot be fitted", k + 1));
    g.range_(k) = 1.0;
  }
  g.u_ = (inputs.rowwise() - g.lower_.transpose()).array().rowwise() / g.range_.transpose().array();
  g.shift_ = outputs.mean();
  g.scale_ = sample_sd(outputs);
  if (!(g.scale_ > 0.0)) g.scale_ = 1.0;
  g.ys_ = (outputs.array() - g.shift_) / g.scale_;
  g.h_ = g.basis(g.u_);
  if (Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(g.h_).rank() < g.h_.cols())
    throw InputError("Gaussian process: the inputs are collinear; the linear mean is not estimable");

  const double var_scale = g.scale_ * g.scale_;
  const double noise_floor = options.min_noise_variance;  // internal units (output variance 1)
  if (options.hyperparameters) {
    const auto& hp = *options.hyperparameters;
    g.length_.resize(d);
    for (Eigen::Index k = 0; k < d; ++k) g.length_(k) = hp.length_scales[static_cast<std::size_t>(k)] / g.range_(k);
    g.signal_ = hp.signal_variance / var_scale;
    g.noise_ = std::max(hp.noise_variance / var_scale, noise_floor);
  } else {
    Problem problem;
    problem.u = &g.u_;
    problem.y = &g.ys_;
    problem.h = &g.h_;
    problem.kernel = options.kernel;
    problem.estimate_noise = options.estimate_noise;
    problem.fixed_noise = std::max(options.noise_variance / var_scale, noise_floor);
    const std::size_t dims = static_cast<std::size_t>(d) + (options.estimate_noise ? 2 : 1);
    std::vector<double> lower(dims), upper(dims);
    for (std::size_t k = 0; k < static_cast<std::size_t>(d); ++k) {
      lower[k] = std::log(options.min_length_scale);
      upper[k] = std::log(options.max_length_scale);
    }
    lower[static_cast<std::size_t>(d)] = std::log(options.min_signal_variance);
    upper[static_cast<std::size_t>(d)] = std::log(options.max_signal_variance);
    if (options.estimate_noise) {
      lower.back() = std::log(options.min_noise_variance);
      upper.back() = std::log(options.max_noise_variance);
    }
    // Starts: a default point (length scales 0.3 of each input's range, signal variance 1,
    // noise variance 1e-2 of the output variance), then points drawn uniformly in the logs
    // over length scales [0.05, 3], signal [0.1, 10], noise [1e-6, 0.3] (clipped to the box).
    SeededRandom random(options.seed);
    const auto draw = [&random](double lo, double hi) { return std::log(lo) + random.uniform() * (std::log(hi) - std::log(lo)); };
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(dims));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(negative_log_likelihood, &problem);
    opt.set_ftol_rel(1e-10);
    opt.set_xtol_rel(1e-8);
    opt.set_maxeval(options.max_evaluations);
    for (int s = 0; s < options.starts; ++s) {
      std::vector<double> theta(dims);
      for (std::size_t k = 0; k < static_cast<std::size_t>(d); ++k) theta[k] = s == 0 ? std::log(0.3) : draw(0.05, 3.0);
      theta[static_cast<std::size_t>(d)] = s == 0 ? 0.0 : draw(0.1, 10.0);
      if (options.estimate_noise) theta.back() = s == 0 ? std::log(1e-2) : draw(1e-6, 0.3);
      for (std::size_t k = 0; k < dims; ++k) theta[k] = std::clamp(theta[k], lower[k], upper[k]);
      const double best_before = problem.best;
      problem.best = std::numeric_limits<double>::infinity();
      const std::vector<double> best_theta_before = problem.best_theta;
      double value = 0.0;
      try {
        opt.optimize(theta, value);
      } catch (const std::exception&) {
        // Roundoff-limited and similar endings: the best point evaluated is kept below.
      }
      g.info_.start_log_likelihoods.push_back(-problem.best);
      if (!(problem.best < best_before)) {  // keep the earlier (strictly better or equal) start
        problem.best = best_before;
        problem.best_theta = best_theta_before;
      }
    }
    g.info_.starts = options.starts;
    g.info_.evaluations = problem.evaluations;
    if (problem.best_theta.empty())
      throw InputError("Gaussian process: the likelihood could not be evaluated (the covariance matrix is not positive definite)");
    g.length_.resize(d);
    for (Eigen::Index k = 0; k < d; ++k) g.length_(k) = std::exp(problem.best_theta[static_cast<std::size_t>(k)]);
    g.signal_ = std::exp(problem.best_theta[static_cast<std::size_t>(d)]);
    g.noise_ = options.estimate_noise ? std::exp(problem.best_theta.back()) : problem.fixed_noise;
  }
  g.factorise();
  // The starts' values in data units, like log_marginal_likelihood().
  const double offset = g.log_marginal_likelihood() - g.log_likelihood_s_;
  for (double& v : g.info_.start_log_likelihoods) v += offset;
  *this = std::move(g);
}

void GaussianProcess::factorise() {
  Factor f = factor_at(u_, ys_, h_, options_.kernel, length_, signal_, noise_, false);
  if (!f.ok)
    throw InputError("Gaussian process: the covariance matrix is not positive definite even with jitter");
  jitter_ = f.jitter;
  chol_ = std::move(f.chol);
  kinv_h_ = std::move(f.kinv_h);
  chol_a_ = std::move(f.chol_a);
  beta_s_ = std::move(f.beta);
  alpha_ = std::move(f.alpha);
  log_likelihood_s_ = f.log_likelihood;

  const double var_scale = scale_ * scale_;
  hyper_.length_scales.resize(static_cast<std::size_t>(d_));
  for (Eigen::Index k = 0; k < d_; ++k) hyper_.length_scales[static_cast<std::size_t>(k)] = length_(k) * range_(k);
  hyper_.signal_variance = signal_ * var_scale;
  hyper_.noise_variance = noise_ * var_scale;
  info_.jitter = jitter_ * var_scale;
  // Trend in data units: scale (b_0 + sum_k b_k (x_k - lower_k) / range_k) + shift.
  beta_.assign(static_cast<std::size_t>(beta_s_.size()), 0.0);
  double intercept = beta_s_(0);
  for (Eigen::Index k = 1; k < beta_s_.size(); ++k) {
    beta_[static_cast<std::size_t>(k)] = scale_ * beta_s_(k) / range_(k - 1);
    intercept -= beta_s_(k) * lower_(k - 1) / range_(k - 1);
  }
  beta_[0] = scale_ * intercept + shift_;
}

double GaussianProcess::log_marginal_likelihood() const {
  if (!fitted()) throw InputError("Gaussian process: not fitted");
  // Back to data units: K scales by sd^2 (log|K| gains 2 n log sd), A by sd^-2 (log|A| loses
  // 2 m log sd); the basis (1, x) = (1, u) M with det M = prod range_k (linear mean only).
  const double m = static_cast<double>(h_.cols());
  double value = log_likelihood_s_ - (static_cast<double>(n_) - m) * std::log(scale_);
  if (options_.mean == GaussianProcessMean::linear) value -= range_.array().log().sum();
  return value;
}

GaussianProcessPrediction GaussianProcess::predict(std::span<const double> x) const {
  if (!fitted()) throw InputError("Gaussian process: not fitted");
  if (static_cast<Eigen::Index>(x.size()) != d_)
    throw InputError(fmt::format("Gaussian process: a point with {} coordinates for {} inputs", x.size(), d_));
  Eigen::MatrixXd point(1, d_);
  for (Eigen::Index k = 0; k < d_; ++k) point(0, k) = x[static_cast<std::size_t>(k)];
  const GaussianProcessBatchPrediction b = predict(point);
  return {b.mean(0), b.variance(0), b.noise_variance};
}

GaussianProcessPrediction GaussianProcess::predict(const Eigen::VectorXd& x) const {
  return predict(std::span<const double>(x.data(), static_cast<std::size_t>(x.size())));
}

// Universal-kriging prediction, R&W eq. 2.41 and 2.42 with a vague prior on beta (B^-1 -> 0):
//   mean(x*) = h*' beta + k*' K^-1 (y - H beta)
//   var(x*)  = k(x*, x*) - k*' K^-1 k* + R' A^-1 R,   R = h* - H' K^-1 k*,  A = H' K^-1 H.
// The last term is the variance added by estimating beta: the emulator's latent variance is
// that of f(x*) + h*' (beta-hat - beta), the error of the plug-in trend included.
GaussianProcessBatchPrediction GaussianProcess::predict(const Eigen::MatrixXd& points) const {
  if (!fitted()) throw InputError("Gaussian process: not fitted");
  if (points.cols() != d_)
    throw InputError(fmt::format("Gaussian process: points with {} columns for {} inputs", points.cols(), d_));
  if (!points.allFinite()) throw InputError("Gaussian process: a prediction point is not finite");
  const Eigen::MatrixXd us = (points.rowwise() - lower_.transpose()).array().rowwise() / range_.transpose().array();
  const Eigen::MatrixXd ks = signal_ * cross_correlation(u_, us, length_, options_.kernel);  // n x q
  const Eigen::MatrixXd hs = basis(us);                                                     // q x m
  const Eigen::VectorXd mean = hs * beta_s_ + ks.transpose() * alpha_;
  const Eigen::MatrixXd v = chol_.matrixL().solve(ks);
  const Eigen::MatrixXd r = hs.transpose() - kinv_h_.transpose() * ks;  // m x q
  const Eigen::MatrixXd ar = chol_a_.solve(r);
  Eigen::VectorXd var = (signal_ - v.colwise().squaredNorm().array()).matrix().transpose() +
                        (r.array() * ar.array()).colwise().sum().matrix().transpose();
  var = var.cwiseMax(0.0);
  GaussianProcessBatchPrediction out;
  out.mean = (mean.array() * scale_ + shift_).matrix();
  out.variance = var * (scale_ * scale_);
  out.noise_variance = (noise_ + jitter_) * scale_ * scale_;
  return out;
}

// Closed-form leave-one-out, R&W Sec. 5.4.2 eq. 5.12: mu_i = y_i - [K^-1 y]_i / [K^-1]_ii,
// sigma_i^2 = 1 / [K^-1]_ii, where sigma_i^2 is the variance of the noisy y_i (K holds the
// nugget). With the trend re-estimated by GLS on the other n - 1 runs (universal kriging)
// the same formulas hold with K^-1 replaced by P = K^-1 - K^-1 H A^-1 H' K^-1 (Dubrule 1983,
// Math. Geology 15, 687), the upper-left block of the inverse of the bordered kriging matrix
// [K H; H' 0]. The latent variance is sigma_i^2 minus the nugget.
GaussianProcessLeaveOneOut GaussianProcess::leave_one_out() const {
  if (!fitted()) throw InputError("Gaussian process: not fitted");
  const Eigen::MatrixXd linv = chol_.matrixL().solve(Eigen::MatrixXd::Identity(n_, n_));
  const Eigen::VectorXd kinv_diag = linv.colwise().squaredNorm().transpose();
  const Eigen::MatrixXd ainv_ht_kinv = chol_a_.solve(kinv_h_.transpose());  // m x n
  const Eigen::VectorXd c_diag = (kinv_h_.array() * ainv_ht_kinv.transpose().array()).rowwise().sum().matrix();
  const Eigen::VectorXd p_diag = kinv_diag - c_diag;
  const double var_scale = scale_ * scale_;
  GaussianProcessLeaveOneOut out;
  out.noise_variance = (noise_ + jitter_) * var_scale;
  out.mean.resize(n_);
  out.variance.resize(n_);
  out.predictive_variance.resize(n_);
  out.standardised_residuals.resize(n_);
  for (Eigen::Index i = 0; i < n_; ++i) {
    const double pii = p_diag(i);
    out.mean(i) = y_(i) - scale_ * alpha_(i) / pii;
    out.predictive_variance(i) = var_scale / pii;
    out.variance(i) = std::max(out.predictive_variance(i) - out.noise_variance, 0.0);
    out.standardised_residuals(i) = alpha_(i) / std::sqrt(pii);
  }
  return out;
}

double GaussianProcessLeaveOneOut::excess_variance() const {
  if (mean.size() == 0) return 0.0;
  const Eigen::ArrayXd squared_residuals = standardised_residuals.array().square() * predictive_variance.array();
  return std::max(0.0, (squared_residuals - predictive_variance.array()).mean());
}

json::Value GaussianProcess::to_json() const {
  if (!fitted()) throw InputError("Gaussian process: not fitted");
  json::Value doc = json::Value::object();
  doc.set("kind", "gaussian_process");
  doc.set("kernel", kernel_name(options_.kernel));
  doc.set("mean", mean_name(options_.mean));
  doc.set("length_scales", json::Value::numbers(hyper_.length_scales));
  doc.set("signal_variance", hyper_.signal_variance);
  doc.set("noise_variance", hyper_.noise_variance);
  doc.set("trend", json::Value::numbers(beta_));
  doc.set("log_marginal_likelihood", log_marginal_likelihood());
  doc.set("inputs", matrix_to_json(x_));
  doc.set("outputs", json::Value::numbers(std::vector<double>(y_.data(), y_.data() + y_.size())));
  return doc;
}

GaussianProcess GaussianProcess::from_json(const json::Value& document) {
  if (const json::Value* kind = document.find("kind"); !kind || kind->as_string("kind") != "gaussian_process")
    throw InputError("not a Gaussian-process document (kind must be \"gaussian_process\")");
  GaussianProcessOptions options;
  options.kernel = parse_kernel(document.at("kernel").as_string("kernel"));
  options.mean = parse_mean(document.at("mean").as_string("mean"));
  GaussianProcessHyperparameters hp;
  hp.length_scales = numbers_of(document.at("length_scales"), "length_scales");
  hp.signal_variance = document.at("signal_variance").as_number("signal_variance");
  hp.noise_variance = document.at("noise_variance").as_number("noise_variance");
  options.hyperparameters = hp;
  const std::vector<double> outputs = numbers_of(document.at("outputs"), "outputs");
  const auto& rows = document.at("inputs").items("inputs");
  if (rows.size() != outputs.size()) throw InputError("Gaussian process document: inputs and outputs differ in length");
  const std::size_t d = hp.length_scales.size();
  Eigen::MatrixXd x(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(d));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::vector<double> row = numbers_of(rows[i], "inputs[]");
    if (row.size() != d) throw InputError(fmt::format("Gaussian process document: inputs[{}] has {} values, expected {}", i, row.size(), d));
    for (std::size_t k = 0; k < d; ++k) x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = row[k];
  }
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(outputs.data(), static_cast<Eigen::Index>(outputs.size()));
  return GaussianProcess(x, y, options);
}

}  // namespace tilth::calibration
