// SPDX-License-Identifier: MIT
// The Gaussian-process emulator: interpolation, noise estimation and predictive coverage,
// ARD, the linear (universal-kriging) mean, closed-form leave-one-out against deletion, the
// likelihood against a direct evaluation of R&W eq. 2.45, and the errors.

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/gaussian_process.hpp"
#include "tilth_calibrate/json.hpp"
#include "tilth_calibrate/random.hpp"

using namespace tilth::calibration;

namespace {

constexpr double pi = std::numbers::pi;

// Standard normal deviates by Box-Muller from the platform-independent uniforms.
double normal(SeededRandom& random) {
  const double u1 = 1.0 - random.uniform();  // (0, 1]
  const double u2 = random.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * pi * u2);
}

// A maximin Latin hypercube in [0, 1]^d.
Eigen::MatrixXd unit_lhs(int d, int n, std::uint64_t seed) {
  return (latin_hypercube(d, n, seed).coded.array() + 1.0) * 0.5;
}

Eigen::MatrixXd uniform_points(int d, int n, std::uint64_t seed, double lo = 0.0, double hi = 1.0) {
  SeededRandom random(seed);
  Eigen::MatrixXd x(n, d);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) x(i, k) = lo + (hi - lo) * random.uniform();
  return x;
}

template <class F>
Eigen::VectorXd apply(const Eigen::MatrixXd& x, F f) {
  Eigen::VectorXd y(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) y(i) = f(x.row(i));
  return y;
}

// 100 runs of a smooth response on [-1, 1]^2 with noise of sd 0.1, drawn from `random` (which
// the caller may go on drawing from).
constexpr double smooth_noise_sd = 0.1;
double smooth_response(const Eigen::RowVectorXd& p) { return std::sin(3.0 * p(0)) + p(1) * p(1); }
struct Runs {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
};
Runs noisy_smooth_runs(SeededRandom& random) {
  Runs runs{(unit_lhs(2, 100, 21).array() * 2.0 - 1.0).matrix(), {}};
  runs.y = apply(runs.x, smooth_response);
  for (Eigen::Index i = 0; i < runs.y.size(); ++i) runs.y(i) += smooth_noise_sd * normal(random);
  return runs;
}

double rmse(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::sqrt((a - b).squaredNorm() / static_cast<double>(a.size()));
}

Eigen::MatrixXd without_row(const Eigen::MatrixXd& x, Eigen::Index row) {
  Eigen::MatrixXd out(x.rows() - 1, x.cols());
  out.topRows(row) = x.topRows(row);
  out.bottomRows(x.rows() - row - 1) = x.bottomRows(x.rows() - row - 1);
  return out;
}

Eigen::VectorXd without_entry(const Eigen::VectorXd& y, Eigen::Index i) {
  Eigen::VectorXd out(y.size() - 1);
  out.head(i) = y.head(i);
  out.tail(y.size() - i - 1) = y.tail(y.size() - i - 1);
  return out;
}

// R&W eq. 2.45 evaluated directly in data units, basis (1) or (1, x).
double direct_restricted_log_likelihood(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, bool linear,
                                        bool matern, const GaussianProcessHyperparameters& hp) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd k(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      double r2 = 0.0;
      for (Eigen::Index c = 0; c < x.cols(); ++c) {
        const double t = (x(i, c) - x(j, c)) / hp.length_scales[static_cast<std::size_t>(c)];
        r2 += t * t;
      }
      const double s = std::sqrt(5.0 * r2);
      k(i, j) = hp.signal_variance * (matern ? (1.0 + s + s * s / 3.0) * std::exp(-s) : std::exp(-0.5 * r2));
    }
  k.diagonal().array() += hp.noise_variance;
  Eigen::MatrixXd h(n, linear ? x.cols() + 1 : 1);
  h.col(0).setOnes();
  if (linear) h.rightCols(x.cols()) = x;
  const Eigen::MatrixXd kinv = k.inverse();
  const Eigen::MatrixXd a = h.transpose() * kinv * h;
  const Eigen::MatrixXd c = kinv * h * a.inverse() * h.transpose() * kinv;
  const double m = static_cast<double>(h.cols());
  return -0.5 * y.dot(kinv * y) + 0.5 * y.dot(c * y) - 0.5 * std::log(k.determinant()) -
         0.5 * std::log(a.determinant()) - 0.5 * (static_cast<double>(n) - m) * std::log(2.0 * pi);
}

}  // namespace

TEST_SUITE("gaussian_process") {
  TEST_CASE("a noise-free sine in 1-D is interpolated, with small sd near the data and large far away") {
    Eigen::MatrixXd x(12, 1);
    for (int i = 0; i < 12; ++i) x(i, 0) = i / 11.0;
    const auto f = [](const auto& p) { return std::sin(2.0 * pi * p(0)); };
    const Eigen::VectorXd y = apply(x, f);
    Eigen::MatrixXd test(50, 1);
    for (int i = 0; i < 50; ++i) test(i, 0) = 0.01 + 0.98 * i / 49.0;
    for (const auto kernel : {GaussianProcessKernel::matern52, GaussianProcessKernel::squared_exponential}) {
      GaussianProcessOptions o;
      o.kernel = kernel;
      const GaussianProcess gp(x, y, o);
      const GaussianProcessBatchPrediction p = gp.predict(test);
      const double max_error = (p.mean - apply(test, f)).cwiseAbs().maxCoeff();
      const double sd_at_data = std::sqrt(gp.predict(std::vector<double>{x(5, 0)}).variance);
      const double sd_between = std::sqrt(gp.predict(std::vector<double>{0.5 * (x(5, 0) + x(6, 0))}).variance);
      const double sd_far = std::sqrt(gp.predict(std::vector<double>{2.5}).variance);
      const double length = gp.hyperparameters().length_scales[0];
      const double sd_very_far = std::sqrt(gp.predict(std::vector<double>{1.0 + 10.0 * length}).variance);
      MESSAGE(kernel_name(kernel) << ": max |error| " << max_error << ", sd at a run " << sd_at_data << ", between runs "
                                  << sd_between << ", at x = 2.5 " << sd_far << ", 10 length scales away "
                                  << sd_very_far << "; length scale " << length << ", prior sd "
                                  << std::sqrt(gp.hyperparameters().signal_variance) << ", noise sd "
                                  << std::sqrt(gp.hyperparameters().noise_variance));
      CHECK(max_error < (kernel == GaussianProcessKernel::matern52 ? 1e-2 : 1e-4));
      CHECK(sd_at_data < 1e-4);
      CHECK(sd_between < 1e-2);
      // Matern 5/2 is rougher: its sd visibly rises between the runs. (The squared exponential's
      // stays at the level of the nugget floor, about 7e-6 here.)
      if (kernel == GaussianProcessKernel::matern52) CHECK(sd_between > 10.0 * sd_at_data);
      // Far from the data (in length scales) the sd returns to the prior sd, or a little above
      // it: the uncertainty of the estimated constant.
      CHECK(sd_very_far >= 0.999 * std::sqrt(gp.hyperparameters().signal_variance));
      CHECK(sd_far > 100.0 * sd_between);
      CHECK(std::sqrt(gp.hyperparameters().noise_variance) < 1e-3);
    }
  }

  TEST_CASE("a noise-free product of cosines in 3-D is interpolated") {
    const auto f = [](const auto& p) { return std::cos(pi * p(0)) * std::cos(0.5 * pi * p(1)) * std::cos(1.5 * p(2)); };
    const Eigen::MatrixXd x = unit_lhs(3, 60, 11);
    const GaussianProcess gp(x, apply(x, f));
    const Eigen::MatrixXd test = uniform_points(3, 200, 12, 0.05, 0.95);
    const GaussianProcessBatchPrediction p = gp.predict(test);
    const Eigen::VectorXd truth = apply(test, f);
    const double error = rmse(p.mean, truth);
    const double max_error = (p.mean - truth).cwiseAbs().maxCoeff();
    const double mean_sd = p.variance.cwiseSqrt().mean();
    const double sd_far = std::sqrt(gp.predict(std::vector<double>{3.0, 3.0, 3.0}).variance);
    const double sd_at_run = std::sqrt(gp.predict(std::vector<double>{x(7, 0), x(7, 1), x(7, 2)}).variance);
    MESSAGE("3-D: rmse " << error << ", max |error| " << max_error << " (outputs sd " << std::sqrt((truth.array() - truth.mean()).square().mean())
                         << "), mean sd " << mean_sd << ", sd at a run " << sd_at_run << ", far " << sd_far);
    CHECK(error < 0.01);
    CHECK(max_error < 0.05);
    CHECK(sd_at_run < 1e-3);
    CHECK(sd_far > 10.0 * mean_sd);
    // The posterior sd is honest on average: errors / sd of order one.
    const double z_rms = std::sqrt(((p.mean - truth).array().square() / p.variance.array()).mean());
    MESSAGE("3-D: rms of error / sd " << z_rms);
    CHECK(z_rms > 0.2);
    CHECK(z_rms < 3.0);
  }

  TEST_CASE("noisy runs: the noise sd is estimated and 95% intervals cover fresh runs") {
    const double noise_sd = smooth_noise_sd;
    const auto f = smooth_response;
    SeededRandom random(22);
    const auto [x, y] = noisy_smooth_runs(random);
    const GaussianProcess gp(x, y);
    const double estimated = std::sqrt(gp.hyperparameters().noise_variance);

    const Eigen::MatrixXd fresh = uniform_points(2, 400, 23, -1.0, 1.0);
    const GaussianProcessBatchPrediction p = gp.predict(fresh);
    int covered = 0;
    double latent_error2 = 0.0;
    for (Eigen::Index i = 0; i < fresh.rows(); ++i) {
      const double truth = f(fresh.row(i));
      const double run = truth + noise_sd * normal(random);
      covered += std::abs(run - p.mean(i)) <= 1.959964 * std::sqrt(p.variance(i) + p.noise_variance) ? 1 : 0;
      latent_error2 += (p.mean(i) - truth) * (p.mean(i) - truth);
    }
    const double coverage = covered / 400.0;
    const GaussianProcessLeaveOneOut loo = gp.leave_one_out();
    const double loo_z_sd = std::sqrt(loo.standardised_residuals.squaredNorm() / 100.0);
    MESSAGE("noisy: noise sd " << estimated << " (truth " << noise_sd << "), coverage " << coverage
                               << ", latent rmse " << std::sqrt(latent_error2 / 400.0) << ", LOO z rms " << loo_z_sd
                               << ", starts " << gp.fit_info().starts << ", evaluations " << gp.fit_info().evaluations);
    CHECK(estimated > noise_sd / 1.5);
    CHECK(estimated < noise_sd * 1.5);
    CHECK(coverage >= 0.88);
    CHECK(coverage <= 0.99);
    CHECK(std::sqrt(latent_error2 / 400.0) < noise_sd);  // the emulator averages the noise out
    CHECK(loo_z_sd > 0.8);
    CHECK(loo_z_sd < 1.25);

    // With the nugget fixed at the truth the fit keeps it.
    GaussianProcessOptions fixed;
    fixed.estimate_noise = false;
    fixed.noise_variance = noise_sd * noise_sd;
    const GaussianProcess gf(x, y, fixed);
    CHECK(gf.hyperparameters().noise_variance == doctest::Approx(noise_sd * noise_sd).epsilon(1e-12));
    CHECK(gf.log_marginal_likelihood() <= gp.log_marginal_likelihood() + 1e-9);
  }

  TEST_CASE("leave-one-out's excess variance: near zero for a fit that matches, the missing error for one too smooth") {
    // Well specified: a smooth response with noise, hyperparameters by maximum likelihood.
    SeededRandom random(22);
    const auto [x, y] = noisy_smooth_runs(random);
    const double matched = GaussianProcess(x, y).leave_one_out().excess_variance();
    MESSAGE("excess variance, matched fit: " << matched << " (noise variance " << smooth_noise_sd * smooth_noise_sd << ")");
    CHECK(matched >= 0.0);
    CHECK(matched < 0.3 * smooth_noise_sd * smooth_noise_sd);

    // Too smooth: length scales fixed at twice the box on a response that turns within a
    // tenth of it, no nugget. Its error bars miss most of its error; the excess is that error.
    const auto rough = [](const auto& p) { return std::sin(9.0 * p(0)) * std::cos(7.0 * p(1)); };
    const Eigen::MatrixXd xr = unit_lhs(2, 40, 41);
    const Eigen::VectorXd yr = apply(xr, rough);
    GaussianProcessOptions stiff;
    stiff.hyperparameters = GaussianProcessHyperparameters{{2.0, 2.0}, 0.05, 1e-6};
    const GaussianProcess gp(xr, yr, stiff);
    const double excess = gp.leave_one_out().excess_variance();
    const Eigen::MatrixXd fresh = uniform_points(2, 400, 43);
    const GaussianProcessBatchPrediction p = gp.predict(fresh);
    double error2 = 0.0, variance = 0.0;
    for (Eigen::Index i = 0; i < fresh.rows(); ++i) {
      const double e = p.mean(i) - rough(fresh.row(i));
      error2 += e * e / 400.0;
      variance += (p.variance(i) + p.noise_variance) / 400.0;
    }
    MESSAGE("too smooth: fresh mean squared error " << error2 << ", mean predictive variance " << variance << ", LOO excess " << excess);
    CHECK(error2 > 3.0 * variance);  // the case is one where the error bars fail
    CHECK(excess > 0.5 * (error2 - variance));
    CHECK(excess < 2.0 * (error2 - variance));
  }

  TEST_CASE("ARD: an input that does not matter gets a much longer length scale") {
    const auto f = [](const auto& p) { return std::sin(3.0 * p(0)) + std::cos(2.0 * p(2)); };  // input 2 is inert
    const Eigen::MatrixXd x = (unit_lhs(3, 40, 31).array() * 2.0 - 1.0).matrix();
    SeededRandom random(32);
    Eigen::VectorXd y = apply(x, f);
    for (Eigen::Index i = 0; i < y.size(); ++i) y(i) += 0.01 * normal(random);
    const GaussianProcess gp(x, y);
    const auto& l = gp.hyperparameters().length_scales;
    MESSAGE("ARD length scales " << l[0] << ", " << l[1] << " (inert), " << l[2]);
    const double range1 = x.col(1).maxCoeff() - x.col(1).minCoeff();
    CHECK(l[1] > 10.0 * l[0]);
    CHECK(l[1] > 10.0 * l[2]);
    CHECK(l[1] > 0.5 * 100.0 * range1);          // at or near the upper bound, 100 x the input's range
    CHECK(l[1] <= 100.0 * range1 * (1.0 + 1e-9));
  }

  TEST_CASE("a linear mean extrapolates a linear trend better than a constant mean") {
    const auto f = [](const auto& p) { return 2.0 * p(0) - p(1) + 0.05 * std::sin(6.0 * p(0)) * std::cos(5.0 * p(1)); };
    const Eigen::MatrixXd x = unit_lhs(2, 30, 41);
    const Eigen::VectorXd y = apply(x, f);
    const Eigen::MatrixXd outside = uniform_points(2, 100, 42, 1.5, 2.5);  // beyond the data
    const Eigen::VectorXd truth = apply(outside, f);
    GaussianProcessOptions lin;
    lin.mean = GaussianProcessMean::linear;
    const GaussianProcess gl(x, y, lin);
    const GaussianProcess gc(x, y);
    const double error_linear = rmse(gl.predict(outside).mean, truth);
    const double error_constant = rmse(gc.predict(outside).mean, truth);
    const auto& beta = gl.trend_coefficients();
    MESSAGE("extrapolation rmse: linear mean " << error_linear << ", constant mean " << error_constant << "; trend "
                                               << beta[0] << " + " << beta[1] << " x1 + " << beta[2] << " x2");
    REQUIRE(beta.size() == 3);
    CHECK(gc.trend_coefficients().size() == 1);
    CHECK(error_linear < 0.25 * error_constant);
    CHECK(error_linear < 0.1);
    CHECK(beta[1] == doctest::Approx(2.0).epsilon(0.05));
    CHECK(beta[2] == doctest::Approx(-1.0).epsilon(0.05));
    // Far away the linear-mean variance grows (trend uncertainty), it does not level off.
    const double v2 = gl.predict(std::vector<double>{3.0, 0.5}).variance;
    const double v3 = gl.predict(std::vector<double>{6.0, 0.5}).variance;
    CHECK(v3 > 2.0 * v2);
  }

  TEST_CASE("closed-form leave-one-out equals deleting the run, with the hyperparameters fixed") {
    const auto f = [](const auto& p) { return std::sin(2.5 * p(0)) * p(1) + p(1); };
    const Eigen::MatrixXd x = unit_lhs(2, 20, 51) * 3.0;  // data units other than the unit square
    SeededRandom random(52);
    Eigen::VectorXd y = apply(x, f).array() * 10.0 + 5.0;
    for (Eigen::Index i = 0; i < y.size(); ++i) y(i) += 0.2 * normal(random);
    for (const auto mean : {GaussianProcessMean::constant, GaussianProcessMean::linear})
      for (const auto kernel : {GaussianProcessKernel::matern52, GaussianProcessKernel::squared_exponential}) {
        CAPTURE(mean_name(mean));
        CAPTURE(kernel_name(kernel));
        GaussianProcessOptions o;
        o.mean = mean;
        o.kernel = kernel;
        o.estimate_noise = false;  // 20 runs do not pin the nugget down; fix it at the truth
        o.noise_variance = 0.04;
        const GaussianProcess gp(x, y, o);
        const GaussianProcessLeaveOneOut loo = gp.leave_one_out();
        GaussianProcessOptions fixed = o;
        fixed.hyperparameters = gp.hyperparameters();
        double worst_mean = 0.0, worst_var = 0.0;
        for (Eigen::Index i = 0; i < x.rows(); ++i) {
          const GaussianProcess deleted(without_row(x, i), without_entry(y, i), fixed);
          const GaussianProcessPrediction p = deleted.predict(std::vector<double>{x(i, 0), x(i, 1)});
          worst_mean = std::max(worst_mean, std::abs(p.mean - loo.mean(i)));
          worst_var = std::max(worst_var, std::abs(p.variance - loo.variance(i)));
          CHECK(p.mean == doctest::Approx(loo.mean(i)).epsilon(1e-8));
          CHECK(std::abs(p.variance - loo.variance(i)) < 1e-8 * std::max(1.0, p.variance));
          CHECK(loo.predictive_variance(i) == doctest::Approx(p.predictive_variance()).epsilon(1e-8));
          CHECK(loo.standardised_residuals(i) ==
                doctest::Approx((y(i) - p.mean) / std::sqrt(p.predictive_variance())).epsilon(1e-7));
        }
        MESSAGE(mean_name(mean) << "/" << kernel_name(kernel) << ": LOO vs deletion, worst |d mean| " << worst_mean
                                << ", worst |d variance| " << worst_var << " (noise variance "
                                << gp.hyperparameters().noise_variance << ")");
        // The likelihood in data units is R&W eq. 2.45 evaluated directly.
        const double direct = direct_restricted_log_likelihood(x, y, mean == GaussianProcessMean::linear,
                                                               kernel == GaussianProcessKernel::matern52, gp.hyperparameters());
        CHECK(gp.log_marginal_likelihood() == doctest::Approx(direct).epsilon(1e-8));
        CHECK(gp.fit_info().jitter == 0.0);
      }
  }

  TEST_CASE("fits are deterministic and survive a JSON round trip") {
    const auto f = [](const auto& p) { return std::exp(-p(0)) + std::sin(4.0 * p(1)); };
    const Eigen::MatrixXd x = unit_lhs(2, 25, 61);
    SeededRandom random(62);
    Eigen::VectorXd y = apply(x, f);
    for (Eigen::Index i = 0; i < y.size(); ++i) y(i) += 0.05 * normal(random);
    GaussianProcessOptions o;
    o.mean = GaussianProcessMean::linear;
    const GaussianProcess a(x, y, o), b(x, y, o);
    CHECK(a.hyperparameters().length_scales == b.hyperparameters().length_scales);
    CHECK(a.hyperparameters().noise_variance == b.hyperparameters().noise_variance);
    CHECK(a.log_marginal_likelihood() == b.log_marginal_likelihood());
    CHECK(a.fit_info().start_log_likelihoods.size() == 8);
    const auto& starts = a.fit_info().start_log_likelihoods;
    for (double v : starts) CHECK(v <= a.log_marginal_likelihood() + 1e-9);
    CHECK(*std::max_element(starts.begin(), starts.end()) == doctest::Approx(a.log_marginal_likelihood()).epsilon(1e-12));

    const GaussianProcess c = GaussianProcess::from_json(json::parse(json::dump(a.to_json())));
    const Eigen::MatrixXd test = uniform_points(2, 20, 63);
    const GaussianProcessBatchPrediction pa = a.predict(test), pc = c.predict(test);
    CHECK((pa.mean - pc.mean).cwiseAbs().maxCoeff() < 1e-10);
    CHECK((pa.variance - pc.variance).cwiseAbs().maxCoeff() < 1e-10);
    CHECK(c.log_marginal_likelihood() == doctest::Approx(a.log_marginal_likelihood()).epsilon(1e-10));
    CHECK(c.options().mean == GaussianProcessMean::linear);
    CHECK_THROWS_AS(GaussianProcess::from_json(json::parse("{\"kind\": \"polynomial\"}")), InputError);
  }

  TEST_CASE("errors: sizes, too few runs, non-finite values, bad options") {
    const Eigen::MatrixXd x = unit_lhs(2, 10, 71);
    const Eigen::VectorXd y = apply(x, [](const auto& p) { return p(0) + p(1); });
    CHECK_THROWS_AS(GaussianProcess(x, y.head(9)), InputError);
    CHECK_THROWS_AS(GaussianProcess(x.topRows(1), y.head(1)), InputError);
    CHECK_THROWS_AS(GaussianProcess(Eigen::MatrixXd(10, 0), y), InputError);
    Eigen::MatrixXd xn = x;
    xn(3, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(GaussianProcess(xn, y), InputError);
    Eigen::VectorXd yn = y;
    yn(4) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(GaussianProcess(x, yn), InputError);

    GaussianProcessOptions lin;
    lin.mean = GaussianProcessMean::linear;
    CHECK_THROWS_AS(GaussianProcess(x.topRows(3), y.head(3), lin), InputError);  // needs d + 2 = 4 runs
    Eigen::MatrixXd flat = x;
    flat.col(1).setConstant(0.5);
    CHECK_THROWS_AS(GaussianProcess(flat, y, lin), InputError);
    CHECK_NOTHROW(GaussianProcess(flat, y));  // a constant input is harmless with a constant mean

    GaussianProcessOptions bad;
    bad.hyperparameters = GaussianProcessHyperparameters{{0.5}, 1.0, 0.0};  // one length scale for two inputs
    CHECK_THROWS_AS(GaussianProcess(x, y, bad), InputError);
    bad.hyperparameters = GaussianProcessHyperparameters{{0.5, -1.0}, 1.0, 0.0};
    CHECK_THROWS_AS(GaussianProcess(x, y, bad), InputError);
    GaussianProcessOptions starts;
    starts.starts = 0;
    CHECK_THROWS_AS(GaussianProcess(x, y, starts), InputError);
    GaussianProcessOptions noise;
    noise.estimate_noise = false;
    noise.noise_variance = -1.0;
    CHECK_THROWS_AS(GaussianProcess(x, y, noise), InputError);

    const GaussianProcess unfitted;
    CHECK_FALSE(unfitted.fitted());
    CHECK_THROWS_AS(unfitted.predict(std::vector<double>{0.5, 0.5}), InputError);
    CHECK_THROWS_AS(unfitted.leave_one_out(), InputError);
    const GaussianProcess gp(x, y);
    CHECK_THROWS_AS(gp.predict(std::vector<double>{0.5}), InputError);
    CHECK_THROWS_AS(gp.predict(std::vector<double>{0.5, std::numeric_limits<double>::quiet_NaN()}), InputError);
    const Eigen::MatrixXd three_columns = Eigen::MatrixXd::Zero(4, 3);
    CHECK_THROWS_AS(gp.predict(three_columns), InputError);
    CHECK_THROWS_AS(gp.predict(Eigen::VectorXd(Eigen::VectorXd::Constant(3, 0.5))), InputError);
    const Eigen::VectorXd point = Eigen::VectorXd::Constant(2, 0.5);
    CHECK(gp.predict(point).mean == doctest::Approx(gp.predict(std::vector<double>{0.5, 0.5}).mean));
    CHECK_THROWS_AS(parse_kernel("matern32"), InputError);
    CHECK(parse_mean("linear") == GaussianProcessMean::linear);
  }
}
