// Tests the matrix-pencil response fitter: exact sums of exponentials give their roots back
// to near roundoff, noisy data give them within the reported uncertainty, bad input is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <vector>

#include "models/errors.h"
#include "sim/response_fit.h"

namespace kytoon::sim {
namespace {

using cd = std::complex<double>;
using Channels = std::vector<std::vector<double>>;

// One term of a real signal, amplitude e^(sigma t) cos(omega t + phase): a conjugate pair,
// or a real pole when omega = 0 (the phase then only scales it by cos(phase)).
struct Term {
  cd root;
  double amplitude;
  double phase;
};

Channels sample(const std::vector<std::vector<Term>>& channels, double t0, double dt, int n) {
  Channels y(channels.size(), std::vector<double>(n, 0.0));
  for (std::size_t c = 0; c < channels.size(); ++c)
    for (int k = 0; k < n; ++k) {
      const double t = t0 + k * dt;
      for (const Term& term : channels[c])
        y[c][k] += term.amplitude * std::exp(term.root.real() * t) *
                   std::cos(term.root.imag() * t + term.phase);
    }
  return y;
}

double relative_error(cd got, cd want) { return std::abs(got - want) / std::abs(want); }

// sigma = -0.1, omega = 1.2 rad/s: a lightly damped pitch-like mode over 20 s.
const cd kDamped(-0.1, 1.2);

TEST(ResponseFit, ExactDampedSinusoidOnThreeChannels) {
  const Channels y = sample({{{kDamped, 1.0, 0.0}}, {{kDamped, 0.4, 1.1}}, {{kDamped, 2.5, -2.0}}},
                            3.0, 0.01, 2000);
  const ResponseFit f = fit_response(y, 3.0, 0.01, std::nullopt);
  // Exact data: the pencil's roundoff is ~1e-13 here (eps over |lambda| dt ~ 1e-2, times the
  // conditioning of a 1-s lag aperture); 1e-8 is the required accuracy with ample margin.
  EXPECT_LT(relative_error(f.root, kDamped), 1e-8) << "root " << f.root;
  ASSERT_EQ(f.poles.size(), 1u);  // the pair only: M = 2 from the singular values
  EXPECT_EQ(f.model_order, 2);
  EXPECT_GT(f.decimation, 1);  // 2000 samples: the pencil works on polyphase channels
  EXPECT_NEAR(f.poles[0].energy_fraction, 1.0, 1e-15);  // a single term carries it all
  // Roundoff-level residual and sub-window spread (same reason as the root tolerance).
  EXPECT_LT(f.residual_rms, 1e-9);
  EXPECT_LT(f.uncertainty_re, 1e-8);
  EXPECT_LT(f.uncertainty_im, 1e-8);
  EXPECT_EQ(f.samples, 2000);
  EXPECT_DOUBLE_EQ(f.t_begin, 3.0);
  EXPECT_NEAR(f.t_end, 3.0 + 1999 * 0.01, 1e-12);  // 10 eps of 23 s
}

TEST(ResponseFit, GrowingOscillationAndDecayingRealPole) {
  const cd growing(0.05, 0.8), decaying(-0.5, 0.0);
  const Channels y = sample({{{growing, 1.0, 0.3}, {decaying, 0.8, 0.0}},
                             {{growing, 0.5, -1.0}, {decaying, -1.5, 0.0}}},
                            0.0, 0.05, 600);
  // Exact data (1e-8 as above); the root must not be the other pole, which is far away.
  const ResponseFit by_growing = fit_response(y, 0.0, 0.05, cd(0.0, 0.75));
  EXPECT_LT(relative_error(by_growing.root, growing), 1e-8) << by_growing.root;
  const ResponseFit by_decaying = fit_response(y, 0.0, 0.05, cd(-0.4, 0.1));
  EXPECT_LT(relative_error(by_decaying.root, decaying), 1e-8) << by_decaying.root;
  EXPECT_EQ(by_decaying.root.imag(), 0.0);  // a real pole stays exactly real
  // The conjugate of the expected root selects the same pole.
  EXPECT_EQ(fit_response(y, 0.0, 0.05, cd(0.0, -0.75)).root, by_growing.root);

  ASSERT_EQ(by_growing.poles.size(), 2u);
  EXPECT_EQ(by_growing.model_order, 3);  // a pair and a real pole
  // Over 30 s the growing oscillation dominates the energy: listed first, and selected
  // without an expected root.
  EXPECT_LT(relative_error(by_growing.poles[0].root, growing), 1e-8);
  EXPECT_LT(relative_error(by_growing.poles[1].root, decaying), 1e-8);
  EXPECT_GT(by_growing.poles[0].energy_fraction, 0.9);
  EXPECT_NEAR(by_growing.poles[0].energy_fraction + by_growing.poles[1].energy_fraction, 1.0,
              1e-12);  // fractions of a sum: roundoff of two terms
  EXPECT_EQ(fit_response(y, 0.0, 0.05, std::nullopt).root, by_growing.root);
  EXPECT_LT(by_growing.residual_rms, 1e-9);  // exact data
}

TEST(ResponseFit, PureRealPoles) {
  for (const double sigma : {-0.3, 0.12}) {
    const Channels y = sample({{{cd(sigma, 0.0), 2.0, 0.0}}, {{cd(sigma, 0.0), -0.7, 0.0}}},
                              1.0, 0.02, 500);
    const ResponseFit f = fit_response(y, 1.0, 0.02, std::nullopt);
    ASSERT_EQ(f.poles.size(), 1u) << "sigma " << sigma;
    EXPECT_EQ(f.model_order, 1);
    EXPECT_EQ(f.root.imag(), 0.0);
    // Exact data: 1e-8 as above.
    EXPECT_LT(relative_error(f.root, cd(sigma, 0.0)), 1e-8) << "sigma " << sigma << ": " << f.root;
    EXPECT_LT(f.residual_rms, 1e-9);
  }
}

TEST(ResponseFit, OverstatedModelOrderKeepsTheMode) {
  // Six poles asked of data with two: the four extra ones fit roundoff and carry no energy.
  const Channels y = sample({{{kDamped, 1.0, 0.5}}, {{kDamped, 0.3, 2.0}}}, 0.0, 0.02, 1000);
  FitOptions o;
  o.model_order = 6;
  const ResponseFit f = fit_response(y, 0.0, 0.02, cd(-0.12, 1.25), o);
  EXPECT_EQ(f.model_order, 6);
  // Exact data; the extra singular vectors are orthogonal to the signal subspace, whose
  // shift invariance is untouched: 1e-8 as above.
  EXPECT_LT(relative_error(f.root, kDamped), 1e-8) << f.root;
  EXPECT_LT(relative_error(f.poles[0].root, kDamped), 1e-8);
  EXPECT_GT(f.poles[0].energy_fraction, 1.0 - 1e-10);  // the others fit roundoff only
}

TEST(ResponseFit, FastComponentLimitsTheDecimation) {
  // A weak fast (40 rad/s, like a tether mode) term sampled at 100 Hz: the decimation must
  // keep it below half the decimated Nyquist frequency, q <= pi / (2 * 40 * 0.01) = 3, so
  // that neither pole is aliased.
  const cd fast(-2.0, 40.0);
  const Channels y = sample({{{kDamped, 1.0, 0.0}, {fast, 0.01, 0.0}},
                             {{kDamped, 0.5, 1.0}, {fast, 0.02, 1.0}}},
                            0.0, 0.01, 2000);
  const ResponseFit slow_fit = fit_response(y, 0.0, 0.01, kDamped);
  EXPECT_LE(slow_fit.decimation, 3);
  EXPECT_EQ(slow_fit.poles.size(), 2u);
  // Exact data: 1e-8 as above.
  EXPECT_LT(relative_error(slow_fit.root, kDamped), 1e-8) << slow_fit.root;
  const ResponseFit fast_fit = fit_response(y, 0.0, 0.01, cd(0.0, 38.0));
  EXPECT_LT(relative_error(fast_fit.root, fast), 1e-8) << fast_fit.root;
  EXPECT_LT(fast_fit.poles[1].energy_fraction, 1e-3);  // (0.01..0.02)^2 over a decay 20x faster
}

TEST(ResponseFit, AmplitudeDependentFrequencyGivesTheSmallAmplitudeRoot) {
  // A nonlinear (Duffing-like) response whose frequency grows with the squared amplitude,
  // omega(t) = omega0 (1 + eps e^(2 sigma t)): with the phase
  // omega0 (t + eps (e^(2 sigma t) - 1) / (2 sigma)) the signal is the series
  // sum_j c_j e^((sigma (1 + 2 j) + i omega0) t), c_j ~ (eps omega0 / (2 sigma))^j / j!, so
  // the fundamental pole is the small-amplitude (linearized) root sigma + i omega0, and the
  // drift goes into the poles at 3 sigma, 5 sigma, ...
  const double sigma = kDamped.real(), omega0 = kDamped.imag(), eps = 0.02, dt = 0.01;
  Channels y(2, std::vector<double>(2000));
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    const double phase = omega0 * (t + eps * std::expm1(2.0 * sigma * t) / (2.0 * sigma));
    y[0][k] = std::exp(sigma * t) * std::cos(phase);
    y[1][k] = 0.5 * std::exp(sigma * t) * std::sin(phase + 0.3);
  }
  const ResponseFit f = fit_response(y, 0.0, dt, kDamped);
  // Exact data but an infinite series cut after M/2 terms; the first term left out has
  // |c_j| ~ 0.12^3 / 3! ~ 3e-4, and the fundamental is found to ~2e-6: 1e-5 as the bound.
  EXPECT_LT(relative_error(f.root, kDamped), 1e-5) << f.root;
  // The spread holds what truncation leaves: it covers the error.
  EXPECT_LE(std::abs(f.root.real() - sigma), 3.0 * f.uncertainty_re);
  EXPECT_LE(std::abs(f.root.imag() - omega0), 3.0 * f.uncertainty_im);
  // The first correction term: eps omega0 / (2 sigma) = 0.12 of the amplitude, near
  // 3 sigma + i omega0 (1e-2: it absorbs the next, 0.12^2 / 2 smaller, term's effect).
  ASSERT_GE(f.poles.size(), 2u);
  EXPECT_LT(std::abs(f.poles[1].root - cd(3.0 * sigma, omega0)), 1e-2) << f.poles[1].root;
}

// White Gaussian noise of standard deviation 1% of the initial amplitude on each channel.
Channels noisy_damped(unsigned seed) {
  Channels y = sample({{{kDamped, 1.0, 0.0}}, {{kDamped, 0.6, 1.1}}, {{kDamped, 0.8, -2.0}}},
                      0.0, 0.01, 2000);
  std::mt19937 rng(seed);
  const double amplitude[] = {1.0, 0.6, 0.8};
  for (std::size_t c = 0; c < y.size(); ++c) {
    std::normal_distribution<double> noise(0.0, 0.01 * amplitude[c]);
    for (double& v : y[c]) v += noise(rng);
  }
  return y;
}

TEST(ResponseFit, OnePercentNoise) {
  const ResponseFit f = fit_response(noisy_damped(20240611u), 0.0, 0.01, std::nullopt);
  // The noise floor of the singular values leaves the pair only.
  EXPECT_EQ(f.model_order, 2);
  // Within a few percent: the rms error over noise realisations is 3e-4 relative (1% noise
  // averaged over 6000 samples); 2% is the requirement.
  EXPECT_LT(relative_error(f.root, kDamped), 0.02) << f.root;
  // The uncertainty covers the actual error (3 x as the cover factor) and is informative
  // (below 10% of the root).
  const cd error = f.root - kDamped;
  EXPECT_LE(std::abs(error.real()), 3.0 * f.uncertainty_re) << f.uncertainty_re;
  EXPECT_LE(std::abs(error.imag()), 3.0 * f.uncertainty_im) << f.uncertainty_im;
  EXPECT_LT(std::hypot(f.uncertainty_re, f.uncertainty_im), 0.1 * std::abs(kDamped));
  // The residual is the noise: 1% of amplitude against a signal rms of ~0.35 amplitude
  // (e^(-0.1 t) cos over 20 s); between 1% and 10% of the data rms.
  EXPECT_GT(f.residual_rms, 0.01);
  EXPECT_LT(f.residual_rms, 0.1);
}

TEST(ResponseFit, UncertaintyCoversTheErrorOverSeeds) {
  // Coverage is a statistical statement: over 20 noise realisations every error stays
  // within 3 x the reported spread (the spread is typically 6 x the error; over 500
  // realisations the largest error was 1.23 x the spread).
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const ResponseFit f = fit_response(noisy_damped(seed), 0.0, 0.01, kDamped);
    const cd error = f.root - kDamped;
    EXPECT_LE(std::abs(error.real()), 3.0 * f.uncertainty_re) << "seed " << seed;
    EXPECT_LE(std::abs(error.imag()), 3.0 * f.uncertainty_im) << "seed " << seed;
  }
}

template <typename Error>
std::string message_of(const Channels& y, double dt, const FitOptions& o = {}) {
  try {
    fit_response(y, 0.0, dt, std::nullopt, o);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return {};
}

TEST(ResponseFit, RefusesBadInput) {
  const Channels good = sample({{{kDamped, 1.0, 0.0}}, {{kDamped, 0.5, 1.0}}}, 0.0, 0.05, 100);
  EXPECT_NE(message_of<InputError>({}, 0.05).find("channels"), std::string::npos);
  EXPECT_NE(message_of<InputError>({{}}, 0.05).find("got 0 samples"), std::string::npos);
  Channels unequal = good;
  unequal[1].pop_back();
  EXPECT_NE(message_of<InputError>(unequal, 0.05).find("channels[1]: got 99 samples, expected 100"),
            std::string::npos);
  // Too few samples: 8 for an automatic order, 4 M + 4 for M.
  EXPECT_NE(message_of<InputError>({{1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01}}, 0.05)
                .find("expected at least 8"),
            std::string::npos);
  FitOptions o;
  o.model_order = 30;
  EXPECT_NE(message_of<InputError>(good, 0.05, o).find("expected at least 124"), std::string::npos);
  EXPECT_NE(message_of<InputError>(good, 0.0).find("dt"), std::string::npos);
  EXPECT_NE(message_of<InputError>(good, -0.1).find("dt"), std::string::npos);
  EXPECT_NE(message_of<InputError>(good, std::nan("")).find("dt"), std::string::npos);
  EXPECT_NE(message_of<InputError>({std::vector<double>(50, 0.0)}, 0.05).find("identically zero"),
            std::string::npos);
  FitOptions bad_fraction;
  bad_fraction.pencil_fraction = 1.0;
  EXPECT_NE(message_of<InputError>(good, 0.05, bad_fraction).find("pencil_fraction"),
            std::string::npos);
  FitOptions bad_order;
  bad_order.model_order = -1;
  EXPECT_NE(message_of<InputError>(good, 0.05, bad_order).find("model_order"), std::string::npos);
  EXPECT_THROW(fit_response(good, 0.0, 0.05, cd(std::nan(""), 1.0)), InputError);

  Channels with_nan = good;
  with_nan[1][17] = std::nan("");
  EXPECT_NE(message_of<NumericalError>(with_nan, 0.05).find("channels[1] sample 17"),
            std::string::npos);
  Channels with_inf = good;
  with_inf[0][99] = HUGE_VAL;
  EXPECT_NE(message_of<NumericalError>(with_inf, 0.05).find("channels[0] sample 99"),
            std::string::npos);
}

// The fit's own history: `fitted` is the sum of every pole's term (pole_term, with the
// amplitudes the least-squares fit found) at each sample, the residual is measured against
// it, `selected` points at the chosen root, and each term lies within its envelope. A growing
// pair, a decaying real pole and a slow pair on two channels.
TEST(ResponseFit, FittedHistoryIsTheSumOfTheFittedTerms) {
  const cd growing(0.1, 1.4), slow(-0.3, 0.4), real(-0.8, 0.0);
  const double t0 = 1.5, dt = 0.02;
  const int n = 800;
  const Channels y = sample({{{growing, 1.0, 0.3}, {real, 0.5, 0.0}},
                             {{growing, 0.2, -1.0}, {slow, 0.3, 0.7}, {real, -0.2, 0.0}}},
                            t0, dt, n);
  const ResponseFit f = fit_response(y, t0, dt, growing);
  ASSERT_EQ(f.fitted.size(), 2u);
  ASSERT_LT(f.selected, f.poles.size());
  EXPECT_EQ(f.poles[f.selected].root, f.root);
  double scale = 0.0;  // the largest |sample|, for relative tolerances
  for (const auto& c : y)
    for (double v : c) scale = std::max(scale, std::abs(v));
  for (std::size_t c = 0; c < 2; ++c) {
    ASSERT_EQ(f.fitted[c].size(), static_cast<std::size_t>(n));
    for (const auto& pole : f.poles) {
      ASSERT_EQ(pole.cos_amplitude.size(), 2u);
      ASSERT_EQ(pole.sin_amplitude.size(), 2u);
    }
    for (int k : {0, 1, 137, 400, n - 2, n - 1}) {
      const double t = t0 + k * dt;
      double sum = 0.0;
      for (const auto& pole : f.poles) {
        const double term = pole_term(pole, c, t, t0);
        sum += term;
        // Within +-envelope, to rounding of the two formulas (1e-12 of the data's scale).
        EXPECT_LE(std::abs(term), pole_envelope(pole, c, t) + 1e-12 * scale) << c << " " << k;
      }
      // The basis of the fit is evaluated as exp((k - k_ref) sigma dt) cos(k omega dt), the
      // terms here as exp(sigma (t - t_ref)) cos(omega (t - t0)): the same numbers but for
      // rounding of the products (a few ulp, times the up to three terms that partly cancel,
      // times their growth of e^1.6 over the record): 1e-10 of the data's scale.
      EXPECT_NEAR(f.fitted[c][static_cast<std::size_t>(k)], sum, 1e-10 * scale) << c << " " << k;
      // Exact data: the fitted sum is the data itself to the fit's roundoff (as the root's
      // tolerance in ExactDampedSinusoidOnThreeChannels).
      EXPECT_NEAR(f.fitted[c][static_cast<std::size_t>(k)], y[c][static_cast<std::size_t>(k)],
                  1e-8 * scale) << c << " " << k;
    }
  }
  // The growing pair's amplitudes are referred to the last sample, the decaying ones to t0.
  for (const auto& pole : f.poles)
    EXPECT_DOUBLE_EQ(pole.t_ref, pole.root.real() > 0 ? t0 + (n - 1) * dt : t0) << pole.root;
}

}  // namespace
}  // namespace kytoon::sim
