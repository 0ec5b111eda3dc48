#include "sim/turbulence_ensemble.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <memory>
#include <mutex>
#include <new>

#include "linear/spectral.h"
#include "models/errors.h"
#include "models/parallel.h"
#include "sim/linearization.h"

namespace kytoon::sim {

namespace {

// What one realisation leaves for the reduction.
struct Realization {
  std::vector<std::vector<double>> psd;  // per output, Welch
  std::vector<double> hz;
  double dof = 0.0;
  int segment = 0;
  GustOutputs mean = GustOutputs::Zero(), variance = GustOutputs::Zero(),
              peak = GustOutputs::Zero();
  long rhs = 0;
  std::vector<double> t;
  std::vector<GustOutputs> record;
  std::vector<Eigen::Vector3d> wind;
};

int welch_segment(const EnsembleConfig& c, long samples) {
  if (c.welch_segment > 0) return c.welch_segment;
  const double target = c.duration / 8.0 / c.output_interval;
  int seg = 8;
  while (seg * 2 <= samples && std::abs(std::log2(seg * 2.0) - std::log2(target)) <
                                   std::abs(std::log2(static_cast<double>(seg)) -
                                            std::log2(target)))
    seg *= 2;
  return seg;
}

Realization run_one(const models::BalloonParameters& p, const models::AeroModel& aero,
                    const EnsembleConfig& c, int index, bool keep_record) {
  TetheredSystem system(p, aero, c.system);
  const double V = c.system.wind_speed;
  const double total = c.warmup + c.duration;
  auto series = std::make_shared<const models::TurbulenceSeries>(
      c.turbulence, V, system.wind_stations(), total, c.seed + static_cast<std::uint64_t>(index),
      c.synthesis);
  auto field = std::make_shared<models::WindField>(V, c.system.profile);
  field->set_turbulence(series);
  system.set_wind_field(field);
  SimulationConfig sc;
  sc.wind_speed = V;
  sc.duration = total;
  sc.output_interval = c.output_interval;
  sc.relative_tolerance = c.relative_tolerance;
  sc.absolute_tolerance = c.absolute_tolerance;
  const SimulationResult res = simulate(system, system.equilibrium_state(), sc);

  Realization r;
  r.rhs = res.stats.rhs_evaluations;
  std::vector<std::vector<double>> y(linear::kGustOutputs);
  const double begin = c.warmup - 1e-9 * std::max(1.0, total);
  for (const Sample& s : res.samples) {
    if (s.t < begin) continue;
    const GustOutputs g = gust_outputs(system, s);
    for (int k = 0; k < linear::kGustOutputs; ++k) y[static_cast<std::size_t>(k)].push_back(g(k));
    if (keep_record) {
      r.t.push_back(s.t - c.warmup);
      r.record.push_back(g);
      const Vec3 ref = s.cm_E + s.attitude * system.body().reference_point;
      const models::WindSample w = field->at(0, ref, s.t);
      r.wind.push_back(models::uvw_from_earth(w.velocity - field->mean(ref).velocity));
    }
  }
  const long n = static_cast<long>(y[0].size());
  const int seg = welch_segment(c, n);
  r.segment = seg;
  r.psd.resize(linear::kGustOutputs);
  for (int k = 0; k < linear::kGustOutputs; ++k) {
    const std::vector<double>& x = y[static_cast<std::size_t>(k)];
    double mean = 0.0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(n);
    double var = 0.0, peak = 0.0;
    for (double v : x) {
      var += (v - mean) * (v - mean);
      peak = std::max(peak, v - mean);  // the largest maximum, as Davenport's peak
    }
    r.mean(k) = mean;
    r.variance(k) = var / static_cast<double>(n);
    r.peak(k) = peak;
    linear::WelchPsd w = linear::welch_psd(x, c.output_interval, seg);
    r.psd[static_cast<std::size_t>(k)] = std::move(w.psd);
    r.hz = std::move(w.hz);
    r.dof = w.dof;
  }
  return r;
}

// Mean and 95 % Student-t half-width of n values.
std::pair<double, double> mean_interval(const std::vector<double>& v) {
  const double n = static_cast<double>(v.size());
  double m = 0.0;
  for (double x : v) m += x;
  m /= n;
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  const double s = std::sqrt(ss / (n - 1.0));
  const boost::math::students_t t(n - 1.0);
  return {m, boost::math::quantile(boost::math::complement(t, 0.025)) * s / std::sqrt(n)};
}

}  // namespace

GustOutputs gust_outputs(const TetheredSystem& system, const Sample& sample) {
  const StaticEquilibrium& eq = system.equilibrium();
  GustOutputs g;
  const Eigen::Matrix<double, 6, 1> q = report_coordinates(eq, sample.cm_E, sample.attitude);
  g(linear::kOutX) = q(kX);
  g(linear::kOutZ) = q(kZ);
  g(linear::kOutTheta) = q(kTheta);
  g(linear::kOutY) = q(kY);
  g(linear::kOutPhi) = q(kPhi);
  g(linear::kOutPsi) = q(kPsi);
  const Vec3 rc = sample.cm_E + sample.attitude * system.body().confluence;
  const Vec3 d = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal() * (rc - eq.confluence_E);
  g(linear::kOutXConfluence) = d.x();
  g(linear::kOutYConfluence) = d.y();
  g(linear::kOutZConfluence) = d.z();
  g(linear::kOutTensionTop) = sample.tension_top;
  g(linear::kOutTensionWinch) = sample.tension_winch;
  return g;
}

void EnsembleConfig::validate() const {
  const auto bad = [](const char* key, const std::string& what) {
    throw InputError("command line", 0, key, what);
  };
  if (realizations < 2 || realizations > kMaxRealizations)
    bad("--monte-carlo", fmt::format("expected 2 .. {} realisations (the confidence intervals "
                                     "need two), got {}", kMaxRealizations, realizations));
  if (!(duration > 0.0) || !(duration <= kMaxDuration))
    bad("--duration", fmt::format("expected a duration in (0, {:g}] s, got {}", kMaxDuration,
                                  duration));
  if (!(warmup >= 0.0) || !(warmup <= kMaxDuration))
    bad("--warmup", fmt::format("expected a warm-up in [0, {:g}] s, got {}", kMaxDuration, warmup));
  if (!(output_interval > 0.0) || !std::isfinite(output_interval))
    bad("--output-interval", fmt::format("expected a positive interval in s, got {}",
                                         output_interval));
  const double samples = (duration + warmup) / output_interval;
  if (samples > static_cast<double>(kMaxSamples))
    bad("--duration", fmt::format("{} s every {} s is {:.3g} samples, more than {:g}",
                                  duration + warmup, output_interval, samples,
                                  static_cast<double>(kMaxSamples)));
  if (duration / output_interval < 64.0)
    bad("--duration", fmt::format("a record of {} s every {} s has fewer than 64 samples: too "
                                  "short for a spectrum", duration, output_interval));
  if (welch_segment != 0 && (welch_segment < 8 || welch_segment > duration / output_interval))
    bad("--welch-segment", fmt::format("expected 8 .. {:.0f} samples (the record), got {}",
                                       duration / output_interval, welch_segment));
  if (threads < 0 || threads > 4096)
    bad("--threads", fmt::format("expected 0 (all cores) .. 4096 threads, got {}", threads));
  if (!(synthesis.max_frequency > 0.0) || !std::isfinite(synthesis.max_frequency))
    bad("--max-frequency", fmt::format("expected a positive frequency in Hz, got {}",
                                       synthesis.max_frequency));
  if (synthesis.max_frequency < 1.0 / (2.0 * output_interval) - 1e-12)
    bad("--max-frequency",
        fmt::format("the turbulence is synthesised up to {} Hz, below the record's Nyquist "
                    "frequency {} Hz: the spectrum above would be missing",
                    synthesis.max_frequency, 1.0 / (2.0 * output_interval)));
  turbulence.validate();
}

EnsembleResult run_turbulence_ensemble(const models::BalloonParameters& p,
                                       const models::AeroModel& aero, const EnsembleConfig& c,
                                       const EnsembleProgress& progress) {
  c.validate();
  const int n = c.realizations;
  std::vector<Realization> runs(static_cast<std::size_t>(n));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  std::mutex progress_lock;
  int done = 0;  // guarded by progress_lock
  models::parallel_for(static_cast<std::size_t>(n), static_cast<unsigned>(c.threads),
                       [&](std::size_t i) {
                         try {
                           runs[i] = run_one(p, aero, c, static_cast<int>(i), i == 0);
                         } catch (...) {
                           errors[i] = std::current_exception();
                         }
                         const std::lock_guard<std::mutex> lock(progress_lock);
                         ++done;
                         if (progress) progress(done, n);
                       });

  EnsembleResult out;
  out.realizations = n;
  out.record_length = c.duration;
  for (int i = 0; i < n; ++i) {
    if (!errors[static_cast<std::size_t>(i)]) continue;
    const std::uint64_t seed = c.seed + static_cast<std::uint64_t>(i);
    try {
      std::rethrow_exception(errors[static_cast<std::size_t>(i)]);
    } catch (const InputError&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const NumericalError& e) {
      out.failures.push_back({i, seed, e.what()});
    } catch (const std::exception& e) {
      // Anything else is not a property of the run: report it as the command's failure.
      throw NumericalError(fmt::format("the turbulence run {} (seed {}) at V = {} m/s: {}", i + 1,
                                       seed, c.system.wind_speed, e.what()));
    }
  }
  if (!out.complete()) return out;
  out.dof_psd = runs[0].dof * n;
  out.welch_segment = runs[0].segment;
  out.output_interval = c.output_interval;
  const boost::math::chi_squared chi(out.dof_psd);
  const double lo_factor = out.dof_psd / boost::math::quantile(boost::math::complement(chi, 0.025));
  const double hi_factor = out.dof_psd / boost::math::quantile(chi, 0.025);
  out.outputs.resize(linear::kGustOutputs);
  for (const Realization& r : runs) out.rhs_evaluations += r.rhs;
  for (int k = 0; k < linear::kGustOutputs; ++k) {
    OutputEnsemble& o = out.outputs[static_cast<std::size_t>(k)];
    o.hz = runs[0].hz;
    o.psd.assign(o.hz.size(), 0.0);
    std::vector<double> variances, means;
    for (const Realization& r : runs) {
      const std::vector<double>& s = r.psd[static_cast<std::size_t>(k)];
      for (std::size_t j = 0; j < s.size(); ++j) o.psd[j] += s[j] / n;
      variances.push_back(r.variance(k));
      means.push_back(r.mean(k));
      o.realization_rms.push_back(std::sqrt(r.variance(k)));
      o.realization_peak.push_back(r.peak(k));
    }
    for (double s : o.psd) {
      o.psd_lo.push_back(s * lo_factor);
      o.psd_hi.push_back(s * hi_factor);
    }
    const auto [vm, vh] = mean_interval(variances);
    o.rms = std::sqrt(vm);
    o.rms_lo = std::sqrt(std::max(0.0, vm - vh));
    o.rms_hi = std::sqrt(vm + vh);
    o.mean = mean_interval(means).first;
    const auto [pm, ph] = mean_interval(o.realization_peak);
    o.peak = pm;
    o.peak_lo = std::max(0.0, pm - ph);
    o.peak_hi = pm + ph;
  }
  out.t = std::move(runs[0].t);
  out.first = std::move(runs[0].record);
  out.first_wind = std::move(runs[0].wind);
  return out;
}

double record_variance(const std::vector<double>& hz, const std::vector<double>& psd, double T) {
  if (hz.size() != psd.size() || hz.empty())
    throw std::invalid_argument("record_variance: the frequencies and the PSD differ in length");
  const auto window = [T](double f) {
    const double x = M_PI * f * T;
    if (x < 1e-4) return x * x / 3.0;  // 1 - sinc^2 x = x^2/3 - ...
    const double s = std::sin(x) / x;
    return 1.0 - s * s;
  };
  // Below the grid: the PSD flat at its first value, the window integrated by Simpson's rule
  // on 400 intervals (the window is smooth there; its error is below 1e-9 of the result).
  double below = 0.0;
  {
    const int m = 400;
    const double h = hz.front() / m;
    for (int j = 0; j <= m; ++j) {
      const double w = (j == 0 || j == m) ? 1.0 : (j % 2 ? 4.0 : 2.0);
      below += w * window(j * h);
    }
    below *= h / 3.0 * psd.front();
  }
  // On the grid: each interval refined 16 times, the PSD taken as the power law through its
  // ends (as linear::power_law_integral does), times the window at each point.
  std::vector<double> f, y;
  const int refine = 16;
  for (std::size_t k = 0; k + 1 < hz.size(); ++k) {
    const double f0 = hz[k], f1 = hz[k + 1];
    const bool positive = psd[k] > 0.0 && psd[k + 1] > 0.0;
    const double slope = positive ? std::log(psd[k + 1] / psd[k]) / std::log(f1 / f0) : 0.0;
    for (int j = 0; j < refine; ++j) {
      const double fj = f0 * std::pow(f1 / f0, static_cast<double>(j) / refine);
      const double sj = positive ? psd[k] * std::pow(fj / f0, slope)
                                 : psd[k] + (psd[k + 1] - psd[k]) * (fj - f0) / (f1 - f0);
      f.push_back(fj);
      y.push_back(sj * window(fj));
    }
  }
  f.push_back(hz.back());
  y.push_back(psd.back() * window(hz.back()));
  return below + (f.size() > 1 ? linear::power_law_integral(f, y) : 0.0);
}

}  // namespace kytoon::sim
