// The response fitter of the linear-vs-nonlinear cross-check: the growth rate and frequency
// of the mode in a nonlinear simulation's response, by the matrix pencil method.
//
// Model. Each channel c (e.g. the x, z and theta deviations from equilibrium after a
// perturbation along an eigenvector) is sampled at t_k = t0 + k dt, k = 0 .. n-1, and
// modelled as a sum of exponentials with poles shared by all channels:
//   y_c(t_k) = sum_m h_cm z_m^k,   z_m = exp(lambda_m dt),   lambda_m = sigma_m + i omega_m.
// Real data have real poles (growth or decay without oscillation) or conjugate pairs.
//
// Method: the total-least-squares matrix pencil (Hua & Sarkar 1990, IEEE Trans. ASSP 38(5);
// Sarkar & Pereira 1995, "Using the matrix pencil method to estimate the parameters of a
// sum of complex exponentials", IEEE Antennas Propag. Mag. 37(1)), multi-channel:
//  1. Each channel gives a Hankel matrix whose rows are [y(i), y(i+1), ..., y(i+L)]; the
//     channels' matrices are stacked vertically into Y. Its row space is spanned by the
//     vectors [1, z_m, z_m^2, ..., z_m^L], which is what makes the channels share poles.
//  2. SVD Y = U S V^T (of the triangular factor of a Householder QR when Y is tall). The
//     first M right singular vectors V' span the signal subspace (M: the model order,
//     FitOptions::model_order).
//  3. V1' = V' without its last row, V2' = V' without its first row; the shift invariance
//     V2' = V1' T^-1 Z T makes the poles z_m the eigenvalues of the M x M matrix
//     pinv(V1') V2' (Eigen::EigenSolver of a real matrix, so pairs are exactly conjugate),
//     and lambda_m = log(z_m) / dt on the principal branch, |omega| <= pi / dt: the record
//     must be sampled faster than twice its highest frequency, or that frequency aliases.
//  4. The amplitudes of each channel by linear least squares over all n samples on the real
//     basis r^k (real pole), rho^k cos(k theta), rho^k sin(k theta) (pair rho e^(+-i theta)),
//     equivalent to the complex Vandermonde system; the energies and the residual follow.
// The channels are used as given, not normalised: a channel with larger numbers weighs
// more in the SVD, the energies and the residual. Scale channels of different units to
// comparable size first if that matters.
//
// Size, decimation and cost. The accuracy in noise grows with the lag aperture L dt, the
// cost as L^2 times the rows, so the pencil keeps L <= max_pencil and reaches an aperture
// of about pencil_fraction * n samples by decimation: it works on every q-th sample, with
// all q phases y(p + q j), p = 0 .. q-1, as further channels sharing the poles z^q (so no
// sample is dropped), lambda = log(z^q) / (q dt). q is the smallest giving
// pencil_fraction * n / q <= max_pencil, but at most what keeps the highest frequency of a
// coarse undecimated fit (L <= 40) below half the decimated Nyquist frequency, pi / (2 q dt),
// so that the branch of the logarithm is not in doubt (content too weak for the coarse fit
// to see may alias, at its own small amplitude). Then L = pencil_fraction * n / q
// (Hua & Sarkar: n/3 .. n/2 is best in noise), kept within [M+1, n/q - M - 1]. Of each
// channel's Hankel rows at most max_rows / (channels q), evenly spaced and including the
// first and the last, enter Y; the amplitude fit uses every sample. 3 channels x 2000
// samples take about 25 ms on the 2-core development machine (the coarse fit, the full
// window and five sub-windows); the cost grows slowly with n (3 x 20000: about 60 ms).
//
// Uncertainty. The same fit, with the same M and at most the same decimation, is repeated
// on five sub-windows of ceil(n/2) samples, evenly spaced from the first half to the last
// half of the record. In each the pole nearest to the selected full-window root is taken, and
//   uncertainty_re = max |Re(root_w) - Re(root)|,  uncertainty_im = max |Im(root_w) - Im(root)|
// over the five windows. It is a spread, not a standard deviation. For white noise a
// half-window estimate has about sqrt(8) times the standard error of the full-window one (the
// Cramer-Rao bounds of a frequency or damping rate fall as n^-3), so the spread is typically
// about 6 times the actual error (500 noise realisations of the 1%-noise unit test: median
// error / spread 0.17, largest 1.23). For a nonlinear response it also holds the drift of
// the root with amplitude along the record, which is what a linear-vs-nonlinear comparison
// should be judged against; an amplitude-dependent frequency, though, mostly goes into extra
// poles at sigma multiples (see the unit test), leaving the fundamental near the
// small-amplitude root. For exact data the spread is at roundoff level.
#pragma once

#include <complex>
#include <cstddef>
#include <optional>
#include <vector>

namespace kytoon::sim {

struct FitOptions {
  // Number of poles M kept after the SVD (a conjugate pair counts two). 0: chosen from the
  // singular values s_1 >= s_2 >= ...: those above both singular_value_threshold * s_1 and
  // the noise floor 5 * s_q (s_q the singular value three quarters down the list; white
  // noise gives a flat floor of singular values, an exponential signal only a few
  // singular values above it), at least 1 and at most 16 (room for the dominant mode, its
  // nonlinear harmonics and a few weakly excited modes; beyond that extra poles only fit
  // noise), L-1 and what the half-window sub-fits allow.
  int model_order = 0;
  double singular_value_threshold = 1e-6;  // relative to the largest singular value; in (0, 1)
  // L over the (decimated) samples per channel, in (0, 1); Hua-Sarkar: 1/3 .. 1/2 in noise.
  double pencil_fraction = 1.0 / 3.0;
  int max_pencil = 80;  // cap on L, >= 2 (see "Size, decimation and cost" above)
  int max_rows = 800;   // cap on the rows of the stacked Hankel matrix, >= 1 (same place)
};

struct FittedPole {
  std::complex<double> root;  // lambda = sigma + i omega, 1/s, Im >= 0
  // Share of the signal energy carried by this pole's terms (both of a conjugate pair):
  // sum over channels and samples of the squared term, over the sum of those of all poles
  // (the terms are not orthogonal, so this is not a share of the data's energy). 0 .. 1.
  double energy_fraction = 0.0;
  // The pole's term in channel c, as the amplitude fit found it (both members of a pair):
  //   y_c(t) = exp(sigma (t - t_ref)) (cos_amplitude[c] cos(omega (t - t0))
  //                                    + sin_amplitude[c] sin(omega (t - t0))),
  // t0 the time of the first sample; t_ref is the last sample's time for a growing term and
  // t0 otherwise (so that no amplitude overflows). A real pole has sin_amplitude 0; a real
  // negative z (omega = pi / dt) alternates in sign through the cosine. Units of the data.
  double t_ref = 0.0;  // s
  std::vector<double> cos_amplitude, sin_amplitude;  // one per channel
};

// The value of `pole`'s term in channel c at time t (s) of a fit whose first sample is at t0.
double pole_term(const FittedPole& pole, std::size_t c, double t, double t0);
// The envelope of that term, exp(sigma (t - t_ref)) sqrt(cos_amplitude^2 + sin_amplitude^2),
// >= 0: the term lies within +-envelope.
double pole_envelope(const FittedPole& pole, std::size_t c, double t);

struct ResponseFit {
  std::vector<FittedPole> poles;  // all with Im >= 0 (conjugates merged), by descending energy
  std::complex<double> root;      // the selected pole's lambda, 1/s
  std::size_t selected = 0;       // its index in `poles`
  double uncertainty_re;          // spread of Re(root) over the sub-window fits, 1/s (see above)
  double uncertainty_im;          // spread of Im(root) over the sub-window fits, 1/s
  // rms over all channels and samples of the data minus the fitted sum of exponentials (all
  // poles), relative to the rms of the data; near 1 means nothing was fitted.
  double residual_rms;
  // The fitted sum of exponentials (all poles) of each channel at each sample, as the
  // residual above measures it: fitted[c][k] = sum over poles of pole_term(pole, c, t_k, t0)
  // up to rounding.
  std::vector<std::vector<double>> fitted;
  int model_order;                // M used (poles counted with their conjugates)
  int pencil;                     // L used for the full window
  int decimation;                 // q used for the full window's pencil (see above)
  int samples;                    // n
  double t_begin, t_end;          // s, times of the first and last sample
};

// channels: one or more series of the same length n >= 4 M + 4 (M = model_order, or 1 when
// it is chosen; each half-window sub-fit needs 2 M + 2 samples), finite; sample k of each at
// t0 + k dt, dt > 0 in s. expected: select the pole nearest to this (e.g. the linearized
// eigenvalue; if its Im < 0 its conjugate is used); if nullopt, the most energetic one.
// Throws InputError for bad arguments (empty, unequal lengths, too few samples, dt <= 0,
// data identically zero, options out of range), NumericalError for a non-finite sample
// (naming channel and sample) or a failed SVD, least-squares or eigenvalue computation.
ResponseFit fit_response(const std::vector<std::vector<double>>& channels, double t0, double dt,
                         std::optional<std::complex<double>> expected,
                         const FitOptions& options = {});

}  // namespace kytoon::sim
