#include "models/aero_coefficients.h"

#include <cmath>
// Boost 1.74's pchip.hpp calls isnan unqualified on a double; make std::isnan visible there.
namespace boost::math::interpolators {
using std::isnan;
}
#include <boost/math/interpolators/makima.hpp>
#include <boost/math/interpolators/pchip.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <numbers>
#include <stdexcept>

namespace kytoon::models {

struct Coefficient::Table {
  using Makima = boost::math::interpolators::makima<std::vector<double>>;
  using Pchip = boost::math::interpolators::pchip<std::vector<double>>;
  std::vector<double> alpha, values;  // copies kept for describe() and the end tangents
  Interpolant kind;
  std::variant<Makima, Pchip> f;
  CoefficientValue lo, hi;  // value and slope at the two ends

  Table(std::vector<double> a, std::vector<double> v, Interpolant k)
      : alpha(a), values(v), kind(k), f(make(std::move(a), std::move(v), k)) {
    lo = eval_inside(alpha.front());
    hi = eval_inside(alpha.back());
  }
  static std::variant<Makima, Pchip> make(std::vector<double> a, std::vector<double> v,
                                          Interpolant k) {
    if (k == Interpolant::pchip) return Pchip(std::move(a), std::move(v));
    return Makima(std::move(a), std::move(v));
  }
  CoefficientValue eval_inside(double x) const {
    return std::visit([x](const auto& g) { return CoefficientValue{g(x), g.prime(x)}; }, f);
  }
  CoefficientValue eval(double x) const {
    if (x < alpha.front()) return {lo.value + lo.d_alpha * (x - alpha.front()), lo.d_alpha};
    if (x > alpha.back()) return {hi.value + hi.d_alpha * (x - alpha.back()), hi.d_alpha};
    return eval_inside(x);
  }
};

Coefficient Coefficient::polynomial(double alpha0, std::vector<double> c) {
  if (c.size() > kMaxPolynomialTerms)
    throw std::invalid_argument(fmt::format("polynomial has {} coefficients; at most {} are allowed",
                                            c.size(), kMaxPolynomialTerms));
  if (!std::isfinite(alpha0) || std::abs(alpha0) > std::numbers::pi)
    throw std::invalid_argument(
        fmt::format("alpha0 must be a finite angle within -pi .. pi rad, got {}", alpha0));
  for (std::size_t k = 0; k < c.size(); ++k)
    if (!std::isfinite(c[k]))
      throw std::invalid_argument(fmt::format("coefficient {} is {}; expected a finite number", k, c[k]));
  if (c.empty()) c.push_back(0.0);
  Coefficient k;
  k.impl_ = Polynomial{alpha0, std::move(c)};
  return k;
}

Coefficient Coefficient::sine(double offset, double amplitude, double multiple) {
  if (!std::isfinite(offset) || !std::isfinite(amplitude) || !std::isfinite(multiple))
    throw std::invalid_argument(fmt::format(
        "offset, amplitude and multiple must be finite, got {}, {}, {}", offset, amplitude, multiple));
  Coefficient k;
  k.impl_ = Sine{offset, amplitude, multiple};
  return k;
}

Coefficient Coefficient::table(std::vector<double> alpha, std::vector<double> values,
                               Interpolant interpolant) {
  if (alpha.size() != values.size())
    throw std::invalid_argument(fmt::format("table has {} angles but {} values", alpha.size(),
                                            values.size()));
  if (alpha.size() < 4)
    throw std::invalid_argument(
        fmt::format("table needs at least 4 points for its interpolant, got {}", alpha.size()));
  if (alpha.size() > kMaxTablePoints)
    throw std::invalid_argument(fmt::format("table has {} points; at most {} are allowed",
                                            alpha.size(), kMaxTablePoints));
  for (std::size_t i = 0; i < alpha.size(); ++i) {
    if (!std::isfinite(alpha[i]) || std::abs(alpha[i]) > std::numbers::pi)
      throw std::invalid_argument(fmt::format(
          "angle of point {} is {} rad; expected a finite angle within -pi .. pi rad", i + 1,
          alpha[i]));
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(
          fmt::format("value of point {} is {}; expected a finite number", i + 1, values[i]));
  }
  for (std::size_t i = 1; i < alpha.size(); ++i)
    if (!(alpha[i] > alpha[i - 1]))
      throw std::invalid_argument(fmt::format(
          "table angles must increase strictly (point {} is not above point {})", i + 1, i));
  Coefficient k;
  k.impl_ = std::make_shared<const Table>(std::move(alpha), std::move(values), interpolant);
  return k;
}

CoefficientValue Coefficient::operator()(double alpha) const {
  struct Visitor {
    double a;
    CoefficientValue operator()(const Polynomial& p) const {
      // Horner for the value and the derivative together.
      const double x = a - p.alpha0;
      double v = 0.0, d = 0.0;
      for (std::size_t k = p.c.size(); k-- > 0;) {
        d = d * x + v;
        v = v * x + p.c[k];
      }
      return {v, d};
    }
    CoefficientValue operator()(const Sine& s) const {
      return {s.offset + s.amplitude * std::sin(s.multiple * a),
              s.amplitude * s.multiple * std::cos(s.multiple * a)};
    }
    CoefficientValue operator()(const std::shared_ptr<const Table>& t) const {
      return t->eval(a);
    }
  };
  return std::visit(Visitor{alpha}, impl_);
}

bool Coefficient::in_range(double alpha) const {
  if (const auto* t = std::get_if<std::shared_ptr<const Table>>(&impl_))
    return alpha >= (*t)->alpha.front() && alpha <= (*t)->alpha.back();
  return true;
}

std::string Coefficient::describe() const {
  struct Visitor {
    std::string operator()(const Polynomial& p) const {
      return fmt::format("polynomial in (alpha - {}) rad, coefficients [{}]", p.alpha0,
                         fmt::join(p.c, ", "));
    }
    std::string operator()(const Sine& s) const {
      return fmt::format("{} + {} * sin({} * alpha)", s.offset, s.amplitude, s.multiple);
    }
    std::string operator()(const std::shared_ptr<const Table>& t) const {
      return fmt::format("{} table of {} points, alpha {} .. {} rad",
                         t->kind == Interpolant::pchip ? "pchip" : "makima", t->alpha.size(),
                         t->alpha.front(), t->alpha.back());
    }
  };
  return std::visit(Visitor{}, impl_);
}

AeroModel AeroModel::lrc_reference() {
  // Curve fits of the report's FCD, FCL, FCMR (alpha in rad, x = alpha - 0.023):
  //   C_D = 0.0487 + 186.2 x^6,  C_L = x (0.82 - x^2 (5.023 - 111.4 x^2)),
  //   C_m,R = -0.0106 + 0.1435 alpha,
  // and the twelve lateral functions FCLB ... FCYR.
  AeroModel m{
      .CD = Coefficient::polynomial(0.023, {0.0487, 0, 0, 0, 0, 0, 186.2}),
      .CL = Coefficient::polynomial(0.023, {0.0, 0.82, 0.0, -5.023, 0.0, 111.4}),
      .CMR = Coefficient::polynomial(0.0, {-0.0106, 0.1435}),
      .CLB = Coefficient::sine(0.0, -0.1435, 1.0),
      .CLBD = Coefficient::polynomial(0.0, {0.0}),
      .CLP = Coefficient::polynomial(0.0, {-0.0237}),
      .CLR = Coefficient::sine(0.0, -0.178, 1.0),
      .CNB = Coefficient::polynomial(0.0, {-0.1435}),
      .CNBD = Coefficient::polynomial(0.0, {0.026}),
      .CNP = Coefficient::sine(0.0, -0.0641, 2.0),
      .CNR = Coefficient::polynomial(0.0, {-0.189}),
      .CYB = Coefficient::polynomial(0.0, {-0.82}),
      .CYBD = Coefficient::polynomial(0.0, {-0.089}),
      .CYP = Coefficient::sine(0.0, 0.494, 1.0),
      .CYR = Coefficient::polynomial(0.0, {0.685}),
  };
  return m;
}

const std::vector<std::string_view>& AeroModel::names() {
  static const std::vector<std::string_view> n = {"CD",  "CL",  "CMR", "CLB", "CLBD",
                                                  "CLP", "CLR", "CNB", "CNBD", "CNP",
                                                  "CNR", "CYB", "CYBD", "CYP", "CYR"};
  return n;
}

const Coefficient* AeroModel::find(std::string_view name) const {
  return const_cast<AeroModel*>(this)->find(name);
}

Coefficient* AeroModel::find(std::string_view name) {
  Coefficient* all[] = {&CD,  &CL,  &CMR, &CLB, &CLBD, &CLP, &CLR, &CNB,
                        &CNBD, &CNP, &CNR, &CYB, &CYBD, &CYP, &CYR};
  const auto& n = names();
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n[i] == name) return all[i];
  return nullptr;
}

}  // namespace kytoon::models
