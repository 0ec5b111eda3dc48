#include "linear/spectral.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace kytoon::linear {

namespace {

// Integral of the power law through (f0, y0) and (f1, y1) over [f0, f1].
double power_law_piece(double f0, double y0, double f1, double y1) {
  if (!(f1 > f0)) return 0.0;
  if (!(y0 > 0) || !(y1 > 0)) return 0.5 * (y0 + y1) * (f1 - f0);
  const double log_ratio = std::log(f1 / f0);
  const double s1 = std::log(y1 / y0) / log_ratio + 1;  // s + 1
  // y0 f0 ((f1/f0)^(s+1) - 1) / (s+1), with expm1 so that it stays exact near s = -1.
  const double x = s1 * log_ratio;
  if (std::abs(x) < 1e-12) return y0 * f0 * log_ratio;
  return y0 * f0 * std::expm1(x) / s1;
}

}  // namespace

BrokenLineSpectrum::BrokenLineSpectrum(std::vector<double> hz, std::vector<double> psd)
    : hz_(std::move(hz)), psd_(std::move(psd)) {
  if (hz_.size() != psd_.size() || hz_.size() < 2)
    throw std::invalid_argument("a spectrum needs at least two points, as many PSD values as "
                                "frequencies");
  for (std::size_t i = 0; i < hz_.size(); ++i) {
    if (!(hz_[i] > 0) || !std::isfinite(hz_[i]))
      throw std::invalid_argument(fmt::format("frequency {} is {}: expected a positive number",
                                              i + 1, hz_[i]));
    if (!(psd_[i] > 0) || !std::isfinite(psd_[i]))
      throw std::invalid_argument(fmt::format(
          "PSD value {} is {}: expected a positive number (the spectrum is interpolated on "
          "log-log axes)",
          i + 1, psd_[i]));
    if (i > 0 && !(hz_[i] > hz_[i - 1]))
      throw std::invalid_argument(fmt::format(
          "frequency {} ({}) is not above frequency {} ({}): expected ascending frequencies",
          i + 1, hz_[i], i, hz_[i - 1]));
  }
}

double BrokenLineSpectrum::at(double f) const {
  if (f <= hz_.front()) return psd_.front();
  if (f >= hz_.back()) return psd_.back();
  const auto it = std::upper_bound(hz_.begin(), hz_.end(), f);
  const std::size_t i = static_cast<std::size_t>(it - hz_.begin()) - 1;
  const double s = std::log(psd_[i + 1] / psd_[i]) / std::log(hz_[i + 1] / hz_[i]);
  return psd_[i] * std::pow(f / hz_[i], s);
}

double BrokenLineSpectrum::integral(double a, double b) const {
  double sum = 0;
  for (std::size_t i = 0; i + 1 < hz_.size(); ++i) {
    const double lo = std::max(a, hz_[i]), hi = std::min(b, hz_[i + 1]);
    if (hi > lo) sum += power_law_piece(lo, at(lo), hi, at(hi));
  }
  return sum;
}

double power_law_integral(const std::vector<double>& f, const std::vector<double>& y) {
  double sum = 0;
  for (std::size_t i = 0; i + 1 < f.size() && i + 1 < y.size(); ++i)
    sum += power_law_piece(f[i], y[i], f[i + 1], y[i + 1]);
  return sum;
}

}  // namespace kytoon::linear
