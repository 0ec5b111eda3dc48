#include "sim/response_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <string>

#include "models/errors.h"

namespace kytoon::sim {
namespace {

constexpr int kMaxAutoOrder = 16;       // see FitOptions::model_order
constexpr double kNoiseFloorFactor = 5.0;
constexpr int kCoarsePencil = 40;       // the coarse fit that bounds the decimation
constexpr int kCoarseRows = 400;
constexpr int kSubWindows = 5;   // half-length sub-windows, evenly spaced from first to last

// How one window is fitted.
struct PencilPlan {
  int order;       // M; 0: chosen from the singular values
  int cap;         // upper bound of a chosen M
  int decimation;  // q: the pencil works on every q-th sample, all q phases as channels
  int max_pencil;  // cap on L
  int max_rows;    // cap on the stacked Hankel rows
};

// The samples [begin, begin + q n_d) of every channel as q n_d-sample polyphase channels:
// column c q + p holds y_c(begin + p + q j), j = 0 .. n_d - 1.
Eigen::MatrixXd polyphase_data(const std::vector<std::vector<double>>& channels, int begin,
                               int n_d, int q) {
  const auto C = static_cast<int>(channels.size());
  Eigen::MatrixXd D(n_d, static_cast<Eigen::Index>(C) * q);
  for (int c = 0; c < C; ++c)
    for (int p = 0; p < q; ++p)
      for (int j = 0; j < n_d; ++j) D(j, c * q + p) = channels[c][begin + p + q * j];
  return D;
}

// Singular values and right singular vectors of the stacked Hankel matrix of the columns
// of `data` (rows [y(i) .. y(i+L)], at most max_rows of them, evenly spaced in i).
struct PencilSvd {
  Eigen::VectorXd s;
  Eigen::MatrixXd V;
};

PencilSvd pencil_svd(const Eigen::MatrixXd& data, int L, int max_rows) {
  const auto n = static_cast<int>(data.rows());
  const auto C = static_cast<int>(data.cols());
  const int available = n - L;  // Hankel rows per channel
  int per_channel = std::max(1, max_rows / C);
  per_channel = std::max(per_channel, (L + 1 + C - 1) / C);  // keep the matrix tall if possible
  per_channel = std::min(per_channel, available);
  Eigen::MatrixXd H(static_cast<Eigen::Index>(per_channel) * C, L + 1);
  for (int c = 0; c < C; ++c)
    for (int r = 0; r < per_channel; ++r) {
      const long i = per_channel == 1
                         ? 0
                         : static_cast<long>(r) * (available - 1) / (per_channel - 1);
      H.row(static_cast<Eigen::Index>(c) * per_channel + r) =
          data.col(c).segment(i, L + 1).transpose();
    }
  Eigen::BDCSVD<Eigen::MatrixXd> svd;
  if (H.rows() >= 2 * H.cols()) {
    // R-SVD: the triangular factor has the same singular values and right vectors.
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(H);
    const Eigen::MatrixXd R = qr.matrixQR().topRows(H.cols()).triangularView<Eigen::Upper>();
    svd.compute(R, Eigen::ComputeThinV);
  } else {
    svd.compute(H, Eigen::ComputeThinV);
  }
  if (svd.info() != Eigen::Success || !svd.singularValues().allFinite() ||
      !svd.matrixV().allFinite())
    throw NumericalError(fmt::format(
        "response fit: the SVD of the {} x {} stacked Hankel matrix failed", H.rows(), H.cols()));
  return {svd.singularValues(), svd.matrixV()};
}

// Model order from the singular values (FitOptions::model_order = 0).
int automatic_order(const Eigen::VectorXd& s, double threshold, int cap) {
  const auto count = static_cast<int>(s.size());
  const double noise_floor = kNoiseFloorFactor * s((3 * (count - 1)) / 4);
  const double cut = std::max(threshold * s(0), noise_floor);
  int M = 0;
  while (M < count && s(M) > cut) ++M;
  return std::clamp(M, 1, cap);
}

struct WindowFit {
  std::vector<FittedPole> poles;  // Im >= 0, by descending energy; t_ref as a sample index
  Eigen::MatrixXd fitted;         // the fitted sum of all terms, sample x channel
  double residual_rms = 0.0;
  int order = 0;
  int pencil = 0;
  int decimation = 1;
};

// One matrix-pencil fit of the samples [begin, begin + n).
WindowFit fit_window(const std::vector<std::vector<double>>& channels, int begin, int n,
                     double dt, PencilPlan plan, const FitOptions& o) {
  const int M_bound = plan.order > 0 ? plan.order : plan.cap;
  // Each polyphase channel needs 2 M + 2 samples (callers guarantee n >= 2 M + 2).
  const int q = std::clamp(plan.decimation, 1, std::max(1, n / (2 * M_bound + 2)));
  const int n_d = n / q;
  const int M_min = std::max(plan.order, 1);
  const int L = std::clamp(std::min(static_cast<int>(std::lround(o.pencil_fraction * n_d)),
                                    plan.max_pencil),
                           M_min + 1, n_d - M_min - 1);
  const PencilSvd p = pencil_svd(polyphase_data(channels, begin, n_d, q), L, plan.max_rows);
  const auto rank = static_cast<int>(p.s.size());
  const int M = plan.order > 0 ? plan.order
                               : automatic_order(p.s, o.singular_value_threshold,
                                                 std::min({plan.cap, L - 1, rank}));
  if (M > rank)
    throw NumericalError(fmt::format(
        "response fit: model order {} exceeds the rank {} of the Hankel matrix", M, rank));

  // Poles zeta = z^q: eigenvalues of pinv(V1') V2'.
  const Eigen::MatrixXd Vs = p.V.leftCols(M);
  const Eigen::MatrixXd A =
      Vs.topRows(L).completeOrthogonalDecomposition().solve(Vs.bottomRows(L));
  if (!A.allFinite())
    throw NumericalError("response fit: the least-squares solution of the pencil is not finite");
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  if (es.info() != Eigen::Success)
    throw NumericalError(fmt::format(
        "response fit: the eigenvalues of the {} x {} reduced pencil did not converge", M, M));

  // Real basis at the full rate over the window, one group (one or two columns) per pole
  // with Im >= 0. Growing terms are scaled by their last value, decaying ones by their
  // first, so that no column overflows; each column is then normalised.
  struct Group {
    std::complex<double> root;
    int column;
    int width;
    bool alternating;  // z < 0: a real pole at the Nyquist frequency
  };
  std::vector<Group> groups;
  int width_sum = 0;
  for (Eigen::Index m = 0; m < es.eigenvalues().size(); ++m) {
    const std::complex<double> zeta = es.eigenvalues()(m);
    if (zeta.imag() < 0.0) continue;  // the conjugate of a pair member already taken
    const double qdt = q * dt;
    std::complex<double> lambda = std::log(zeta) / qdt;
    // zeta real: Im lambda = 0, or pi / (q dt) for zeta < 0; never the -0 or -pi / (q dt)
    // that a negative zero imaginary part would give.
    if (zeta.imag() == 0.0) lambda.imag(zeta.real() < 0.0 ? std::numbers::pi / qdt : 0.0);
    if (!std::isfinite(lambda.real()) || !std::isfinite(lambda.imag()))
      throw NumericalError(fmt::format(
          "response fit: pole zeta = {}{:+}i gives a non-finite root (model order {} too high?)",
          zeta.real(), zeta.imag(), M));
    // At the full rate a negative real zeta is a real pole only without decimation.
    const bool alternating = zeta.imag() == 0.0 && zeta.real() < 0.0 && q == 1;
    const int width = lambda.imag() == 0.0 || alternating ? 1 : 2;
    groups.push_back({lambda, width_sum, width, alternating});
    width_sum += width;
  }
  Eigen::MatrixXd Phi(n, width_sum);
  for (const Group& g : groups) {
    const double log_rho = g.root.real() * dt;
    const double theta = g.root.imag() * dt;
    const double k_ref = log_rho > 0.0 ? n - 1 : 0;
    for (int k = 0; k < n; ++k) {
      const double mag = std::exp((k - k_ref) * log_rho);
      if (g.width == 2) {
        Phi(k, g.column) = mag * std::cos(k * theta);
        Phi(k, g.column + 1) = mag * std::sin(k * theta);
      } else {
        Phi(k, g.column) = g.alternating && k % 2 == 1 ? -mag : mag;
      }
    }
  }
  Eigen::VectorXd column_norm(Phi.cols());
  for (Eigen::Index j = 0; j < Phi.cols(); ++j) {
    column_norm(j) = Phi.col(j).norm();
    if (!(column_norm(j) > 0.0) || !std::isfinite(column_norm(j)))
      throw NumericalError("response fit: a term of the exponential basis vanishes or overflows");
  }
  Phi.array().rowwise() /= column_norm.transpose().array();
  const Eigen::MatrixXd data = polyphase_data(channels, begin, n, 1);
  const Eigen::MatrixXd X = Phi.completeOrthogonalDecomposition().solve(data);
  if (!X.allFinite())
    throw NumericalError("response fit: the least-squares amplitudes are not finite");
  WindowFit w;
  w.fitted = Phi * X;
  const Eigen::MatrixXd residual = data - w.fitted;
  w.order = M;
  w.pencil = L;
  w.decimation = q;
  w.residual_rms = residual.norm() / data.norm();

  double total = 0.0;
  for (const Group& g : groups) {
    const double e =
        (Phi.middleCols(g.column, g.width) * X.middleRows(g.column, g.width)).squaredNorm();
    // The amplitudes on the unnormalised basis exp((k - k_ref) log rho) (cos, sin)(k theta).
    FittedPole f;
    f.root = g.root;
    f.energy_fraction = e;
    f.t_ref = g.root.real() > 0.0 ? n - 1 : 0;  // k_ref of the basis above
    for (Eigen::Index c = 0; c < X.cols(); ++c) {
      f.cos_amplitude.push_back(X(g.column, c) / column_norm(g.column));
      f.sin_amplitude.push_back(g.width == 2 ? X(g.column + 1, c) / column_norm(g.column + 1)
                                             : 0.0);
    }
    w.poles.push_back(std::move(f));
    total += e;
  }
  for (FittedPole& f : w.poles)
    f.energy_fraction = total > 0.0 ? f.energy_fraction / total : 0.0;
  std::stable_sort(w.poles.begin(), w.poles.end(), [](const FittedPole& a, const FittedPole& b) {
    return a.energy_fraction > b.energy_fraction;
  });
  return w;
}

const FittedPole& nearest(const std::vector<FittedPole>& poles, std::complex<double> target) {
  return *std::min_element(poles.begin(), poles.end(),
                           [&](const FittedPole& a, const FittedPole& b) {
                             return std::abs(a.root - target) <
                                    std::abs(b.root - target);
                           });
}

void check_options(const FitOptions& o) {
  auto require = [](bool ok, const char* key, const std::string& got, const char* expected) {
    if (!ok) throw InputError("", 0, key, fmt::format("got {}, expected {}", got, expected));
  };
  require(o.model_order >= 0, "model_order", std::to_string(o.model_order),
          "0 (automatic) or a positive count");
  require(o.singular_value_threshold > 0.0 && o.singular_value_threshold < 1.0,
          "singular_value_threshold", fmt::format("{}", o.singular_value_threshold),
          "a value in (0, 1)");
  require(o.pencil_fraction > 0.0 && o.pencil_fraction < 1.0, "pencil_fraction",
          fmt::format("{}", o.pencil_fraction), "a value in (0, 1)");
  require(o.max_pencil >= 2, "max_pencil", std::to_string(o.max_pencil), "at least 2");
  require(o.max_rows >= 1, "max_rows", std::to_string(o.max_rows), "at least 1");
}

}  // namespace

double pole_term(const FittedPole& pole, std::size_t c, double t, double t0) {
  const double phase = pole.root.imag() * (t - t0);
  return std::exp(pole.root.real() * (t - pole.t_ref)) *
         (pole.cos_amplitude.at(c) * std::cos(phase) + pole.sin_amplitude.at(c) * std::sin(phase));
}

double pole_envelope(const FittedPole& pole, std::size_t c, double t) {
  return std::exp(pole.root.real() * (t - pole.t_ref)) *
         std::hypot(pole.cos_amplitude.at(c), pole.sin_amplitude.at(c));
}

ResponseFit fit_response(const std::vector<std::vector<double>>& channels, double t0, double dt,
                         std::optional<std::complex<double>> expected, const FitOptions& options) {
  check_options(options);
  if (channels.empty()) throw InputError("", 0, "channels", "expected at least one channel");
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError("", 0, "dt", fmt::format("got {}, expected a positive finite s", dt));
  if (!std::isfinite(t0)) throw InputError("", 0, "t0", "expected a finite time in s");
  if (expected && !(std::isfinite(expected->real()) && std::isfinite(expected->imag())))
    throw InputError("", 0, "expected", "expected a finite root in 1/s");
  const std::size_t length = channels.front().size();
  for (std::size_t c = 1; c < channels.size(); ++c)
    if (channels[c].size() != length)
      throw InputError("", 0, fmt::format("channels[{}]", c),
                       fmt::format("got {} samples, expected {} (the length of channels[0])",
                                   channels[c].size(), length));
  const int M_min = std::max(options.model_order, 1);
  const std::size_t needed = 4 * static_cast<std::size_t>(M_min) + 4;
  if (length < needed || length > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError("", 0, "channels",
                     fmt::format("got {} samples, expected at least {} for model order {} (each "
                                 "half-window sub-fit needs 2 M + 2)",
                                 length, needed, M_min));
  bool any_nonzero = false;
  for (std::size_t c = 0; c < channels.size(); ++c)
    for (std::size_t k = 0; k < length; ++k) {
      if (!std::isfinite(channels[c][k]))
        throw NumericalError(fmt::format("response fit: channels[{}] sample {} (t = {} s) is {}",
                                         c, k, t0 + static_cast<double>(k) * dt,
                                         channels[c][k]));
      any_nonzero = any_nonzero || channels[c][k] != 0.0;
    }
  if (!any_nonzero)
    throw InputError("", 0, "channels", "the data are identically zero: nothing to fit");

  const int n = static_cast<int>(length);
  const int half = (n + 1) / 2;
  // Order cap so that the sub-windows can be fitted with the same M.
  const int cap = std::min(kMaxAutoOrder, (half - 2) / 2);
  // Decimation for a lag aperture of about pencil_fraction * samples with L <= max_pencil,
  // limited so that the highest frequency of a coarse undecimated fit stays below half
  // the decimated Nyquist frequency pi / (2 q dt).
  auto aperture_decimation = [&](int samples) {
    return std::max(1, static_cast<int>(std::ceil(options.pencil_fraction * samples /
                                                  options.max_pencil)));
  };
  int nyquist_decimation = std::numeric_limits<int>::max();
  if (aperture_decimation(n) > 1) {
    const WindowFit coarse =
        fit_window(channels, 0, n, dt,
                   {options.model_order, cap, 1, std::min(options.max_pencil, kCoarsePencil),
                    std::min(options.max_rows, kCoarseRows)},
                   options);
    double omega_max = 0.0;
    for (const FittedPole& f : coarse.poles)
      omega_max = std::max(omega_max, f.root.imag());
    if (omega_max > 0.0)
      nyquist_decimation = static_cast<int>(std::clamp(
          std::floor(std::numbers::pi / (2.0 * omega_max * dt)), 1.0, 1e9));
  }
  const WindowFit full = fit_window(
      channels, 0, n, dt,
      {options.model_order, cap, std::min(aperture_decimation(n), nyquist_decimation),
       options.max_pencil, options.max_rows},
      options);

  ResponseFit fit;
  fit.poles = full.poles;
  for (FittedPole& f : fit.poles) f.t_ref = t0 + f.t_ref * dt;
  const FittedPole& selected =
      expected ? nearest(full.poles, {expected->real(), std::abs(expected->imag())})
               : full.poles.front();
  fit.root = selected.root;
  fit.selected = static_cast<std::size_t>(&selected - full.poles.data());
  fit.fitted.resize(channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const Eigen::VectorXd column = full.fitted.col(static_cast<Eigen::Index>(c));
    fit.fitted[c].assign(column.data(), column.data() + column.size());
  }
  fit.uncertainty_re = 0.0;
  fit.uncertainty_im = 0.0;
  for (int w = 0; w < kSubWindows; ++w) {
    const int begin = static_cast<int>(static_cast<long>(w) * (n - half) / (kSubWindows - 1));
    const WindowFit sub = fit_window(
        channels, begin, half, dt,
        {full.order, cap, std::min(aperture_decimation(half), nyquist_decimation),
         options.max_pencil, options.max_rows},
        options);
    const std::complex<double> d = nearest(sub.poles, fit.root).root - fit.root;
    fit.uncertainty_re = std::max(fit.uncertainty_re, std::abs(d.real()));
    fit.uncertainty_im = std::max(fit.uncertainty_im, std::abs(d.imag()));
  }
  fit.residual_rms = full.residual_rms;
  fit.model_order = full.order;
  fit.pencil = full.pencil;
  fit.decimation = full.decimation;
  fit.samples = n;
  fit.t_begin = t0;
  fit.t_end = t0 + (n - 1) * dt;
  return fit;
}

}  // namespace kytoon::sim
