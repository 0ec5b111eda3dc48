#include "models/rail_vehicle.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <string>
#include <vector>

#include "models/errors.h"

namespace kytoon::models {
namespace {

constexpr int kHeld = -1;  // a coordinate index standing for the held car body (zero motion)

// The matrices of a component being assembled, one body or connection at a time.
class Assembly {
 public:
  explicit Assembly(int n)
      : m_(Eigen::MatrixXd::Zero(n, n)), c_(Eigen::MatrixXd::Zero(n, n)),
        k_(Eigen::MatrixXd::Zero(n, n)) {}

  // A rigid body's mass and yaw inertia on its own diagonal.
  void body(int y, int psi, double mass, double inertia) {
    m_(y, y) += mass;
    m_(psi, psi) += inertia;
  }

  // A lateral spring and damper between the point at x_i of body i (coordinates y_i, psi_i)
  // and the point at x_j of body j; j = kHeld for a fixed anchor. With the stretch
  // d = (y_i + x_i psi_i) - (y_j + x_j psi_j) = g^T q the element adds k g g^T and c g g^T.
  void lateral(int y_i, int psi_i, double x_i, int y_j, int psi_j, double x_j, double k,
               double c) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(m_.rows());
    g(y_i) += 1.0;
    g(psi_i) += x_i;
    if (y_j != kHeld) {
      g(y_j) -= 1.0;
      g(psi_j) -= x_j;
    }
    add(g, k, c);
  }

  // A yaw spring and damper between bodies i and j (j = kHeld for a fixed anchor): the
  // stretch is psi_i - psi_j.
  void yaw(int psi_i, int psi_j, double k, double c) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(m_.rows());
    g(psi_i) = 1.0;
    if (psi_j != kHeld) g(psi_j) = -1.0;
    add(g, k, c);
  }

  // The rails' creep forces on a wheelset, moved to the left-hand side:
  //   m yddot   + (2f/V) ydot               - 2f psi            = ... ,
  //   I psiddot + (2f a^2/V) psidot + (2f a lambda/r0) y        = (2f a lambda/r0) y_r.
  void creep(int y, int psi, const RailVehicleParameters& p) {
    const double f = p.creep, a = 0.5 * p.gage;
    c_(y, y) += 2.0 * f / p.velo;
    c_(psi, psi) += 2.0 * f * a * a / p.velo;
    k_(y, psi) += -2.0 * f;
    k_(psi, y) += yaw_input(p);
  }

  static double yaw_input(const RailVehicleParameters& p) {
    return 2.0 * p.creep * (0.5 * p.gage) * p.cone / p.rad;
  }

  RailComponent finish(std::vector<std::string> names, std::vector<WheelsetInput> inputs) && {
    RailComponent out;
    out.m = std::move(m_);
    out.c = std::move(c_);
    out.k = std::move(k_);
    out.coordinates = std::move(names);
    out.wheelsets = std::move(inputs);
    return out;
  }

 private:
  void add(const Eigen::VectorXd& g, double k, double c) {
    k_ += k * g * g.transpose();
    c_ += c * g * g.transpose();
  }
  Eigen::MatrixXd m_, c_, k_;
};

WheelsetInput wheelset_input(int y, int psi, const RailVehicleParameters& p) {
  WheelsetInput in;
  in.lateral = y;
  in.yaw = psi;
  in.yaw_forc0 = Assembly::yaw_input(p);
  return in;
}

// The checks of both generators. Every value must be finite. VELO, RAD and the masses and
// inertias must be positive (they divide, or a body without mass has no dynamics); GAGE and
// TWB (and CWB for a car) positive, since they are distances between distinct rails or
// bodies; CREEP and every spring and damper non-negative, since they are passive elements
// (a negative one would feed energy in and is a different model, not a rail vehicle's
// data). CONE may have either sign (an effective conicity below zero is unusual but the
// equations hold for it). ASYMM must leave every perturbed mass positive.
class Checker {
 public:
  Checker(const std::string& file, int line) : file_(file), line_(line) {}

  void finite(const char* key, double v) const {
    if (!std::isfinite(v)) fail(key, fmt::format("expected a finite number, got {}", v));
  }
  void positive(const char* key, double v) const {
    finite(key, v);
    if (!(v > 0.0)) fail(key, fmt::format("expected a positive number, got {}", v));
  }
  void non_negative(const char* key, double v) const {
    finite(key, v);
    if (v < 0.0) {
      fail(key, fmt::format("expected a number >= 0 (a passive element), got {}", v));
    }
  }
  // ASYMM for a component of `count` wheelsets: the factors 1 + (k - 1) ASYMM, k = 1..count,
  // must all be positive.
  void asymm(double v, int count) const {
    finite("ASYMM", v);
    const double smallest = std::min(1.0, 1.0 + (count - 1) * v);
    if (!(smallest > 0.0)) {
      fail("ASYMM", fmt::format("expected 1 + {} ASYMM > 0 so that every perturbed mass stays "
                                "positive, got ASYMM = {}",
                                count - 1, v));
    }
  }

 private:
  [[noreturn]] void fail(const char* key, const std::string& what) const {
    throw InputError(file_, line_, key, what);
  }
  std::string file_;
  int line_;
};

void check_truck_data(const RailVehicleParameters& p, const Checker& ck) {
  ck.positive("VELO", p.velo);
  ck.non_negative("CREEP", p.creep);
  ck.positive("RAD", p.rad);
  ck.finite("CONE", p.cone);
  ck.positive("GAGE", p.gage);
  ck.positive("TWB", p.twb);
  ck.positive("AMW", p.amw);
  ck.positive("AIW", p.aiw);
  ck.positive("AMT", p.amt);
  ck.positive("AIT", p.ait);
  ck.non_negative("DLW", p.dlw);
  ck.non_negative("DYW", p.dyw);
  ck.non_negative("DLT", p.dlt);
  ck.non_negative("DYT", p.dyt);
  ck.non_negative("SLW", p.slw);
  ck.non_negative("SYW", p.syw);
  ck.non_negative("SLT", p.slt);
  ck.non_negative("SYT", p.syt);
}

// A truck (frame coordinates y_t, psi_t) and its two wheelsets, the k-th counted over the
// whole component from 1 (so a car's rear truck carries wheelsets 3 and 4); truck_factor is
// the truck's own ASYMM factor.
void add_truck(Assembly& s, const RailVehicleParameters& p, int w_front, int truck, int w_rear,
               int first_wheelset, double truck_factor) {
  const double b = 0.5 * p.twb;
  const int wheelsets[2] = {w_front, w_rear};
  const double x[2] = {+b, -b};
  for (int i = 0; i < 2; ++i) {
    const int w = wheelsets[i];
    const double factor = 1.0 + (first_wheelset + i - 1) * p.asymm;
    s.body(w, w + 1, factor * p.amw, factor * p.aiw);
    s.creep(w, w + 1, p);
    s.lateral(w, w + 1, 0.0, truck, truck + 1, x[i], p.slw, p.dlw);
    s.yaw(w + 1, truck + 1, p.syw, p.dyw);
  }
  s.body(truck, truck + 1, truck_factor * p.amt, truck_factor * p.ait);
}

void add_names(std::vector<std::string>& names, const std::string& body) {
  names.push_back(body + " lateral");
  names.push_back(body + " yaw");
}

}  // namespace

RailComponent generate_truck(const RailVehicleParameters& p, const std::string& file,
                             int line) {
  const Checker ck(file, line);
  check_truck_data(p, ck);
  ck.asymm(p.asymm, 2);

  Assembly s(6);
  add_truck(s, p, 0, 2, 4, 1, 1.0);
  // The truck-car suspension to the held car body, at the truck centre.
  s.lateral(2, 3, 0.0, kHeld, kHeld, 0.0, p.slt, p.dlt);
  s.yaw(3, kHeld, p.syt, p.dyt);

  std::vector<std::string> names;
  add_names(names, "wheelset 1");
  add_names(names, "truck frame");
  add_names(names, "wheelset 2");
  return std::move(s).finish(std::move(names),
                             {wheelset_input(0, 1, p), wheelset_input(4, 5, p)});
}

RailComponent generate_car(const RailVehicleParameters& p, const std::string& file, int line) {
  const Checker ck(file, line);
  check_truck_data(p, ck);
  ck.positive("CWB", p.cwb);
  ck.positive("AMC", p.amc);
  ck.positive("AIC", p.aic);
  ck.asymm(p.asymm, 4);

  constexpr int kCar = 6;
  const double l = 0.5 * p.cwb;
  Assembly s(14);
  add_truck(s, p, 0, 2, 4, 1, 1.0);
  add_truck(s, p, 8, 10, 12, 3, 1.0 + p.asymm);
  s.body(kCar, kCar + 1, p.amc, p.aic);
  // Truck j's centre is tied to the car body's point at x = +l (front) or -l (rear).
  s.lateral(2, 3, 0.0, kCar, kCar + 1, +l, p.slt, p.dlt);
  s.yaw(3, kCar + 1, p.syt, p.dyt);
  s.lateral(10, 11, 0.0, kCar, kCar + 1, -l, p.slt, p.dlt);
  s.yaw(11, kCar + 1, p.syt, p.dyt);

  std::vector<std::string> names;
  add_names(names, "wheelset 1");
  add_names(names, "truck 1");
  add_names(names, "wheelset 2");
  add_names(names, "car body");
  add_names(names, "wheelset 3");
  add_names(names, "truck 2");
  add_names(names, "wheelset 4");
  return std::move(s).finish(std::move(names),
                             {wheelset_input(0, 1, p), wheelset_input(4, 5, p),
                              wheelset_input(8, 9, p), wheelset_input(12, 13, p)});
}

}  // namespace kytoon::models
