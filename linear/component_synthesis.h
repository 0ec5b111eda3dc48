// Component mode synthesis with complex modes (DYNALIST II Segments 1-3; the derivation is
// in docs/dynalist.md, "Synthesis").
//
// A component is a second-order system m p'' + c p' + k p = f in its p-coordinates, ordered
// constraint coordinates, rigid-body coordinates, free coordinates; its physical
// u-coordinates are u = phi p. Its modes are those of the free partition with the constraint
// and rigid-body coordinates held (m_ff, c_ff, k_ff), numbered as DYNALIST numbers them.
//
// A system is several components (one may appear several times) tied by displacement
// constraints G u = 0 on the uncoupled u-coordinates, each eliminating one dependent
// constraint or rigid-body p-coordinate (KDEP). The synthesis keeps the constraint and
// rigid-body coordinates physical (with their rates: the first-order state), represents each
// component's free coordinates by its kept complex modes, [p_f; p_f'] = V_k eta, projects
// each component's free equations with its left eigenvectors, eliminates the dependent
// coordinates and their rates through the constraints, and removes the constraint forces
// with the left null space of their work on the remaining equations. With every mode kept
// the transformation is invertible and the system is exactly the directly assembled one.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "linear/complex_modes.h"
#include "linear/frequency_response.h"

namespace kytoon::linear {

struct Component {
  double name = 0;                 // COMNAM
  int ncon = 0, nrigs = 0, nfree = 0;
  Eigen::MatrixXd m, c, k;         // n x n, n = ncon + nrigs + nfree
  Eigen::MatrixXd phi;             // nu x n: u = phi p
  // The kept modes of the free partition: lambda (k), right and left (2 nfree x k), in the
  // numbering of the component's current list.
  ComplexModes modes;
  std::vector<int> numbers;        // for each kept mode, its number in Segment 1's list
  int boundary() const { return ncon + nrigs; }
  int order() const { return ncon + nrigs + nfree; }
  int nu() const { return static_cast<int>(phi.rows()); }
};

// Segment 1: checks the sizes and solves the free partition's eigenproblem (all 2 nfree
// modes kept). Throws NumericalError naming the component.
Component make_component(double name, int ncon, int nrigs, int nfree, Eigen::MatrixXd m,
                         Eigen::MatrixXd c, Eigen::MatrixXd k, Eigen::MatrixXd phi);

// "component 1.00": the name as DYNALIST prints it (F6.2).
std::string component_label(double name);

// Segment 2: keeps the modes `keep` (1-based numbers of the current list, in the order
// given) and renumbers them 1..k. Returns the numbers of the modes kept whose complex
// conjugate was dropped (an odd mode of a conjugate pair), for a warning. Throws
// std::out_of_range on a number outside the list or a repeated one.
std::vector<int> keep_modes(Component& component, const std::vector<int>& keep);

// A system's parts and constraints (G: rows x uncoupled u-coordinates; KDEP: 0-based
// uncoupled p-coordinates).
struct Assembly {
  std::vector<const Component*> parts;
  Eigen::MatrixXd g;
  std::vector<int> kdep;
};

// The synthesized first-order system z' = S z + B f_u, u = C z (f_u and u on the uncoupled
// u-coordinates), with its modes.
struct ModalSystem {
  StateSpace state;
  Eigen::VectorXcd lambda;         // DYNALIST's order
  Eigen::MatrixXcd right;          // n x n state eigenvectors (columns, lambda's order)
  Eigen::MatrixXcd left_t;         // V^-1: row r is the left eigenvector of mode r (empty
                                   // when V is singular to working precision)
  Eigen::MatrixXcd modes_u;        // u x n: C V, each column scaled to largest entry 1
  double conditioning = 0;         // reciprocal condition estimate of V
};

// Segment 3. Throws std::invalid_argument with a message for the user on inconsistent
// sizes, a free coordinate in KDEP, a repeated one, or constraints that do not determine
// the dependent coordinates; NumericalError on a singular synthesized mass or a failed
// eigenvalue iteration.
ModalSystem synthesize(const Assembly& assembly);

// Segment 1 with IRESP != 0: the component alone, its constraint and rigid-body coordinates
// held, in its kept modes (u on its own u-coordinates).
ModalSystem component_system(const Component& component);

// The directly assembled system in the independent p-coordinates q (the uncoupled
// p-coordinates not in KDEP): p = T q, M = T^T m T, ..., forces f_u on the u-coordinates
// enter as T^T phi^T f_u, and u = phi T q.
struct AssembledSystem {
  Eigen::MatrixXd m, c, k;
  Eigen::MatrixXd t;               // uncoupled p x q
  Eigen::MatrixXd phi;             // uncoupled u x uncoupled p (block diagonal)
  Eigen::MatrixXd input;           // q x u: T^T phi^T
  Eigen::MatrixXd output;          // u x q: phi T
};
AssembledSystem assemble_directly(const Assembly& assembly);

}  // namespace kytoon::linear
