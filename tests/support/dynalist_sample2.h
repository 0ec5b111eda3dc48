// DYNALIST II sample problem 2 (the manual's Appendix A) as data: the truck component 1.00
// (2 constraint coordinates, the car attachment's lateral displacement and yaw, then 6 free
// ones: front wheelset y, psi; truck frame y, psi; rear wheelset y, psi), the rigid car
// 2.00 (2 rigid-body coordinates) and the assembly truck - car - truck, in ft, lb, s.
#pragma once

#include <Eigen/Dense>

#include "linear/component_synthesis.h"

namespace kytoon::testing {

inline linear::Component sample2_truck() {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(8, 8), c = m, k = m;
  const double mass[8] = {0, 0, 60, 290, 250, 2800, 60, 290};
  for (int i = 0; i < 8; ++i) m(i, i) = mass[i];
  c(0, 0) = 1.55e3;
  c(0, 4) = c(4, 0) = -1.55e3;
  c(2, 2) = c(6, 6) = 1.333333333333e4;
  c(3, 3) = c(7, 7) = 8.333333333333e4;
  c(4, 4) = 1.55e3;
  // STIFF as the deck gives it, column by column (not symmetric).
  const double cols[8][8] = {
      {1.75e4, 0, 0, 0, -1.75e4, 0, 0, 0},
      {0, 5e6, 0, 0, 0, -5e6, 0, 0},
      {0, 0, 5e5, 2.8125e5, -5e5, -2e6, 0, 0},
      {0, 0, -6e6, 3e7, 0, -3e7, 0, 0},
      {-1.75e4, 0, -5e5, 0, 1.0175e6, 0, -5e5, 0},
      {0, -5e6, -2e6, -3e7, 0, 8.1e7, 2e6, -3e7},
      {0, 0, 0, 0, -5e5, 2e6, 5e5, 2.8125e5},
      {0, 0, 0, 0, 0, -3e7, -6e6, 3e7}};
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) k(i, j) = cols[j][i];
  return linear::make_component(1.0, 2, 0, 6, m, c, k, Eigen::MatrixXd::Identity(8, 8));
}

inline linear::Component sample2_car() {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2, 2);
  m(0, 0) = 1700;
  m(1, 1) = 1.85e6;
  return linear::make_component(2.0, 0, 2, 0, m, Eigen::MatrixXd::Zero(2, 2),
                                Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Identity(2, 2));
}

// G u = 0: truck 1's attachment = car at +41.5 ft, truck 2's at -41.5 ft; KDEP 1, 2, 11, 12.
inline linear::Assembly sample2_assembly(const linear::Component& truck,
                                         const linear::Component& car) {
  linear::Assembly a;
  a.parts = {&truck, &car, &truck};
  a.g = Eigen::MatrixXd::Zero(4, 18);
  a.g(0, 0) = 1, a.g(0, 8) = -1, a.g(0, 9) = -41.5;
  a.g(1, 1) = 1, a.g(1, 9) = -1;
  a.g(2, 10) = 1, a.g(2, 8) = -1, a.g(2, 9) = 41.5;
  a.g(3, 11) = 1, a.g(3, 9) = -1;
  a.kdep = {0, 1, 10, 11};
  return a;
}

}  // namespace kytoon::testing
