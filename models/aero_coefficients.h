// Aerodynamic coefficients of the balloon as functions of the angle of attack, with their
// exact derivatives, about the aerodynamic reference point.
//
// These replace the report's user-written FUNCTIONs: FCD, FCL, FCMR (longitudinal, each
// returning the value and its alpha-derivative) and the twelve lateral functions FCLB ...
// FCYR. The report's curve fits for the LRC balloon are the default (lrc_reference()); a
// scenario may give any coefficient as a polynomial in (alpha - alpha0), a sine term, or a
// table with a makima or pchip interpolant whose derivative is that of the interpolant.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace kytoon::models {

struct CoefficientValue {
  double value = 0.0;    // the coefficient, -
  double d_alpha = 0.0;  // its derivative with respect to alpha, per rad
};

enum class Interpolant { makima, pchip };

// Limits of a user's coefficient (docs/scenario.md, "Limits"): every number finite; a table
// of 4 .. kMaxTablePoints points at angles within +-pi rad; a polynomial of at most
// kMaxPolynomialTerms coefficients. The constructors throw std::invalid_argument beyond them.
inline constexpr std::size_t kMaxTablePoints = 10000;
inline constexpr std::size_t kMaxPolynomialTerms = 32;

class Coefficient {
 public:
  // sum_k c[k] * (alpha - alpha0)^k, alpha and alpha0 in rad; at most kMaxPolynomialTerms
  // finite coefficients, |alpha0| <= pi.
  static Coefficient polynomial(double alpha0, std::vector<double> c);
  // offset + amplitude * sin(multiple * alpha), alpha in rad; all three finite.
  static Coefficient sine(double offset, double amplitude, double multiple);
  // Interpolated table, alpha strictly increasing within -pi .. pi (rad), 4 ..
  // kMaxTablePoints points, finite values. Outside the
  // table the interpolant is continued along its end tangent (value and slope continuous);
  // `in_range` tells a caller whether an angle needed that.
  static Coefficient table(std::vector<double> alpha, std::vector<double> values,
                           Interpolant interpolant);

  CoefficientValue operator()(double alpha) const;
  bool in_range(double alpha) const;
  // One line a user can read back, e.g. "polynomial in (alpha - 0.023) ...".
  std::string describe() const;

 private:
  struct Polynomial {
    double alpha0;
    std::vector<double> c;
  };
  struct Sine {
    double offset, amplitude, multiple;
  };
  struct Table;
  std::variant<Polynomial, Sine, std::shared_ptr<const Table>> impl_;
};

// The fifteen coefficient functions of one configuration, about the reference point.
struct AeroModel {
  Coefficient CD;    // FCD: drag coefficient
  Coefficient CL;    // FCL: lift coefficient
  Coefficient CMR;   // FCMR: pitching-moment coefficient about the reference point
  Coefficient CLB;   // FCLB: rolling moment due to sideslip, per rad
  Coefficient CLBD;  // FCLBD: rolling moment due to sideslip rate
  Coefficient CLP;   // FCLP: rolling moment due to roll rate
  Coefficient CLR;   // FCLR: rolling moment due to yaw rate
  Coefficient CNB;   // FCNB: yawing moment due to sideslip, per rad
  Coefficient CNBD;  // FCNBD: yawing moment due to sideslip rate
  Coefficient CNP;   // FCNP: yawing moment due to roll rate
  Coefficient CNR;   // FCNR: yawing moment due to yaw rate
  Coefficient CYB;   // FCYB: side force due to sideslip, per rad
  Coefficient CYBD;  // FCYBD: side force due to sideslip rate
  Coefficient CYP;   // FCYP: side force due to roll rate
  Coefficient CYR;   // FCYR: side force due to yaw rate

  // The report's curve fits for the LRC balloon, reference configuration.
  static AeroModel lrc_reference();

  // Access by the report's short name ("CD", "CL", "CMR", "CLB", ... "CYR"); nullptr if none.
  Coefficient* find(std::string_view name);
  const Coefficient* find(std::string_view name) const;
  static const std::vector<std::string_view>& names();
};

}  // namespace kytoon::models
