#include "linear/component_synthesis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "models/errors.h"

namespace kytoon::linear {

using Complex = std::complex<double>;

std::string component_label(double name) { return fmt::format("component {:.2f}", name); }

Component make_component(double name, int ncon, int nrigs, int nfree, Eigen::MatrixXd m,
                         Eigen::MatrixXd c, Eigen::MatrixXd k, Eigen::MatrixXd phi) {
  Component out;
  out.name = name;
  out.ncon = ncon;
  out.nrigs = nrigs;
  out.nfree = nfree;
  const int n = ncon + nrigs + nfree;
  if (ncon < 0 || nrigs < 0 || nfree < 0 || n == 0 || m.rows() != n || m.cols() != n ||
      c.rows() != n || c.cols() != n || k.rows() != n || k.cols() != n || phi.cols() != n)
    throw std::invalid_argument(fmt::format(
        "{}: the matrices do not have the order NCON + NRIGS + NFREE = {}",
        component_label(name), n));
  out.m = std::move(m);
  out.c = std::move(c);
  out.k = std::move(k);
  out.phi = std::move(phi);
  const int b = ncon + nrigs;
  out.modes = complex_modes(out.m.bottomRightCorner(nfree, nfree),
                            out.c.bottomRightCorner(nfree, nfree),
                            out.k.bottomRightCorner(nfree, nfree),
                            component_label(name) + " (free coordinates, " +
                                std::to_string(b) + " constraint and rigid-body held)");
  for (int r = 1; r <= 2 * nfree; ++r) out.numbers.push_back(r);
  return out;
}

std::vector<int> keep_modes(Component& component, const std::vector<int>& keep) {
  const int total = static_cast<int>(component.modes.lambda.size());
  std::vector<bool> seen(static_cast<std::size_t>(total), false);
  for (int r : keep) {
    if (r < 1 || r > total)
      throw std::out_of_range(fmt::format("mode {} is not on file ({} has {} modes)", r,
                                          component_label(component.name), total));
    if (seen[static_cast<std::size_t>(r - 1)])
      throw std::out_of_range(fmt::format("mode {} is listed twice", r));
    seen[static_cast<std::size_t>(r - 1)] = true;
  }
  // A kept complex mode whose conjugate is not kept.
  std::vector<int> split;
  const Eigen::VectorXcd& l = component.modes.lambda;
  for (int r : keep) {
    const Complex lr = l[r - 1];
    if (lr.imag() == 0) continue;
    bool partner = false;
    for (int s : keep)
      if (s != r && std::abs(l[s - 1] - std::conj(lr)) <= 1e-10 * std::abs(lr)) partner = true;
    if (!partner) split.push_back(r);
  }
  ComplexModes kept;
  const Eigen::Index rows = component.modes.right.rows();
  const auto nk = static_cast<Eigen::Index>(keep.size());
  kept.lambda.resize(nk);
  kept.right.resize(rows, nk);
  kept.left.resize(rows, nk);
  kept.conditioning = component.modes.conditioning;
  std::vector<int> numbers;
  for (Eigen::Index i = 0; i < nk; ++i) {
    const int r = keep[static_cast<std::size_t>(i)] - 1;
    kept.lambda[i] = component.modes.lambda[r];
    kept.right.col(i) = component.modes.right.col(r);
    kept.left.col(i) = component.modes.left.col(r);
    numbers.push_back(component.numbers[static_cast<std::size_t>(r)]);
  }
  component.modes = std::move(kept);
  component.numbers = std::move(numbers);
  return split;
}

namespace {

// Offsets of each part in the uncoupled p- and u-coordinates, its boundary coordinates in
// the list of all boundary coordinates, its modes in the list of all modes.
struct Layout {
  std::vector<int> p0, u0, b0, e0;
  int np = 0, nu = 0, nb = 0, ne = 0;
};

Layout layout_of(const Assembly& a) {
  Layout l;
  for (const Component* c : a.parts) {
    l.p0.push_back(l.np);
    l.u0.push_back(l.nu);
    l.b0.push_back(l.nb);
    l.e0.push_back(l.ne);
    l.np += c->order();
    l.nu += c->nu();
    l.nb += c->boundary();
    l.ne += static_cast<int>(c->modes.lambda.size());
  }
  return l;
}

// The block-diagonal matrix of the parts' matrices selected by `pick`.
template <class Pick>
Eigen::MatrixXd block_diagonal(const Assembly& a, int rows, int cols, Pick pick) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(rows, cols);
  int r = 0, c = 0;
  for (const Component* part : a.parts) {
    const Eigen::MatrixXd& x = pick(*part);
    out.block(r, c, x.rows(), x.cols()) = x;
    r += static_cast<int>(x.rows());
    c += static_cast<int>(x.cols());
  }
  return out;
}

struct Constraints {
  Eigen::MatrixXd gp;               // G phi: rows x uncoupled p
  std::vector<int> dep;             // KDEP (uncoupled p)
  std::vector<int> independent;     // the other p-coordinates, ascending
  Eigen::MatrixXd dm;                      // gp's KDEP columns, D
  Eigen::PartialPivLU<Eigen::MatrixXd> d;  // of D
};

Constraints constraints_of(const Assembly& a, const Layout& l, const Eigen::MatrixXd& phi) {
  Constraints out;
  const auto rows = a.g.rows();
  if (a.g.cols() > l.nu)
    throw std::invalid_argument(fmt::format(
        "G has {} columns but the system has {} uncoupled u-coordinates", a.g.cols(), l.nu));
  if (static_cast<Eigen::Index>(a.kdep.size()) != rows)
    throw std::invalid_argument(fmt::format(
        "KDEP lists {} dependent coordinates but G has {} rows (NROWG): one dependent "
        "coordinate per constraint",
        a.kdep.size(), rows));
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(rows, l.nu);
  g.leftCols(a.g.cols()) = a.g;
  out.gp = g * phi;
  std::vector<bool> is_dep(static_cast<std::size_t>(l.np), false);
  for (std::size_t i = 0; i < a.kdep.size(); ++i) {
    const int p = a.kdep[i];
    if (p < 0 || p >= l.np)
      throw std::invalid_argument(fmt::format(
          "KDEP({}) = {} is not a p-coordinate of the system (1 to {})", i + 1, p + 1, l.np));
    if (is_dep[static_cast<std::size_t>(p)])
      throw std::invalid_argument(
          fmt::format("KDEP({}) = {} is listed twice", i + 1, p + 1));
    std::size_t part = 0;
    while (part + 1 < a.parts.size() && l.p0[part + 1] <= p) ++part;
    const int local = p - l.p0[part];
    if (local >= a.parts[part]->boundary())
      throw std::invalid_argument(fmt::format(
          "KDEP({}) = {} is free coordinate {} of {} (part {} of the system): only "
          "constraint and rigid-body coordinates can be dependent",
          i + 1, p + 1, local + 1, component_label(a.parts[part]->name), part + 1));
    is_dep[static_cast<std::size_t>(p)] = true;
    out.dep.push_back(p);
  }
  for (int p = 0; p < l.np; ++p)
    if (!is_dep[static_cast<std::size_t>(p)]) out.independent.push_back(p);
  Eigen::MatrixXd dm(rows, rows);
  for (Eigen::Index i = 0; i < rows; ++i) dm.col(i) = out.gp.col(out.dep[static_cast<std::size_t>(i)]);
  out.d.compute(dm);
  out.dm = dm;
  Eigen::FullPivLU<Eigen::MatrixXd> rank(dm);
  rank.setThreshold(1e-12);
  if (rows > 0 && (rank.rank() < rows || !(out.d.rcond() > 1e-12)))
    throw std::invalid_argument(fmt::format(
        "the constraints G u = 0 do not determine the dependent coordinates KDEP (their "
        "columns of G phi are singular, reciprocal condition {:.3g}): each dependent "
        "coordinate must appear in the constraints, independently of the others",
        out.d.rcond()));
  return out;
}

}  // namespace

AssembledSystem assemble_directly(const Assembly& a) {
  const Layout l = layout_of(a);
  AssembledSystem out;
  out.phi = block_diagonal(a, l.nu, l.np, [](const Component& c) -> const Eigen::MatrixXd& { return c.phi; });
  const Constraints con = constraints_of(a, l, out.phi);
  const int nq = static_cast<int>(con.independent.size());
  out.t = Eigen::MatrixXd::Zero(l.np, nq);
  Eigen::MatrixXd gi(con.gp.rows(), nq);
  for (int j = 0; j < nq; ++j) {
    out.t(con.independent[static_cast<std::size_t>(j)], j) = 1.0;
    gi.col(j) = con.gp.col(con.independent[static_cast<std::size_t>(j)]);
  }
  if (!con.dep.empty()) {
    const Eigen::MatrixXd dep = -con.d.solve(gi);
    for (std::size_t i = 0; i < con.dep.size(); ++i)
      out.t.row(con.dep[i]) = dep.row(static_cast<Eigen::Index>(i));
  }
  const auto pick_m = [](const Component& c) -> const Eigen::MatrixXd& { return c.m; };
  const auto pick_c = [](const Component& c) -> const Eigen::MatrixXd& { return c.c; };
  const auto pick_k = [](const Component& c) -> const Eigen::MatrixXd& { return c.k; };
  out.m = out.t.transpose() * block_diagonal(a, l.np, l.np, pick_m) * out.t;
  out.c = out.t.transpose() * block_diagonal(a, l.np, l.np, pick_c) * out.t;
  out.k = out.t.transpose() * block_diagonal(a, l.np, l.np, pick_k) * out.t;
  out.input = out.t.transpose() * out.phi.transpose();
  out.output = out.phi * out.t;
  return out;
}

namespace {

// The modes of S = E^-1 A in DYNALIST's order, with V^-1 and the u-shapes.
void solve_modes(ModalSystem& sys, const std::string& what) {
  const Eigen::Index n = sys.state.s.rows();
  if (n == 0) return;
  if (!sys.state.s.allFinite() || !sys.state.b.allFinite() || !sys.state.c.allFinite())
    throw NumericalError(what + ": the first-order system matrix is not finite");
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(sys.state.s, true);
  if (solver.info() != Eigen::Success)
    throw NumericalError(what + ": the QR iteration for the eigenvalues did not converge");
  const std::vector<int> order = dynalist_order(solver.eigenvalues());
  sys.lambda.resize(n);
  sys.right.resize(n, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    sys.lambda[r] = solver.eigenvalues()[order[static_cast<std::size_t>(r)]];
    sys.right.col(r) = solver.eigenvectors().col(order[static_cast<std::size_t>(r)]);
  }
  sys.modes_u = sys.state.c * sys.right;
  // Scale the state vectors with their u-shapes, so that V and C V stay consistent.
  const Eigen::VectorXcd factor = normalise_largest(sys.modes_u);
  for (Eigen::Index r = 0; r < n; ++r) sys.right.col(r) *= factor[r];
  if (!sys.lambda.allFinite() || !sys.modes_u.allFinite())
    throw NumericalError(what + ": an eigenvalue or eigenvector is not finite");
  // V^-1 only when V is regular: a defective system (a double root with one eigenvector)
  // still has roots, shapes and a full response, but no modal sum (left_t stays empty).
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(sys.right);
  sys.conditioning = lu.rcond();
  if (sys.conditioning > 1e-13) sys.left_t = lu.inverse();
  if (!sys.left_t.allFinite()) sys.left_t.resize(0, 0);
}

}  // namespace

ModalSystem synthesize(const Assembly& a) {
  const Layout l = layout_of(a);
  const auto pick_phi = [](const Component& c) -> const Eigen::MatrixXd& { return c.phi; };
  const Eigen::MatrixXd phi = block_diagonal(a, l.nu, l.np, pick_phi);
  const Constraints con = constraints_of(a, l, phi);

  // z = [p; p'] (uncoupled) = R xi, xi = [b; b'; eta]; L = the rows taken: [b-kinematics;
  // b-dynamics; left eigenvectors on each free partition's first-order rows].
  const int nx = 2 * l.nb + l.ne;
  Eigen::MatrixXcd r = Eigen::MatrixXcd::Zero(2 * l.np, nx);
  Eigen::MatrixXcd lt = Eigen::MatrixXcd::Zero(2 * l.np, nx);
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    const Component& c = *a.parts[i];
    const int p0 = l.p0[i], nb = c.boundary(), nf = c.nfree;
    for (int j = 0; j < nb; ++j) {
      r(p0 + j, l.b0[i] + j) = 1.0;
      r(l.np + p0 + j, l.nb + l.b0[i] + j) = 1.0;
      lt(p0 + j, l.b0[i] + j) = 1.0;
      lt(l.np + p0 + j, l.nb + l.b0[i] + j) = 1.0;
    }
    const auto nk = c.modes.lambda.size();
    if (nk == 0) continue;
    const int col = 2 * l.nb + l.e0[i];
    r.block(p0 + nb, col, nf, nk) = c.modes.right.topRows(nf);
    r.block(l.np + p0 + nb, col, nf, nk) = c.modes.right.bottomRows(nf);
    lt.block(p0 + nb, col, nf, nk) = c.modes.left.topRows(nf);
    lt.block(l.np + p0 + nb, col, nf, nk) = c.modes.left.bottomRows(nf);
  }

  // The independent state xi_ind = [b_ind; b'_ind; eta] and xi = T xi_ind: the dependent
  // coordinates from the displacement constraints, their rates from the velocity ones.
  std::vector<int> b_of_p(static_cast<std::size_t>(l.np), -1);
  for (std::size_t i = 0; i < a.parts.size(); ++i)
    for (int j = 0; j < a.parts[i]->boundary(); ++j)
      b_of_p[static_cast<std::size_t>(l.p0[i] + j)] = l.b0[i] + j;
  std::vector<bool> dep_b(static_cast<std::size_t>(l.nb), false);
  for (int p : con.dep) dep_b[static_cast<std::size_t>(b_of_p[static_cast<std::size_t>(p)])] = true;
  std::vector<int> bind;
  for (int j = 0; j < l.nb; ++j)
    if (!dep_b[static_cast<std::size_t>(j)]) bind.push_back(j);
  const int nbi = static_cast<int>(bind.size());
  const int ni = 2 * nbi + l.ne;
  const Eigen::MatrixXcd gp = con.gp.cast<Complex>();
  // Rows of the constraints on xi: positions act on [b; eta] through R's p-rows, rates on
  // [b'; eta] through its p'-rows; the constraint forces' work on the b'- and eta-rows
  // through L's p'-rows.
  const Eigen::MatrixXcd cpos = gp * r.topRows(l.np);
  const Eigen::MatrixXcd cvel = gp * r.bottomRows(l.np);
  const Eigen::MatrixXcd cwork = gp * lt.bottomRows(l.np);
  const Eigen::PartialPivLU<Eigen::MatrixXcd> d(con.dm.cast<Complex>());

  // Builds the map from the independent entries to xi for constraint rows `rows` (the
  // dependent entries of block `block` solved from them).
  auto elimination = [&](const Eigen::MatrixXcd& rows, int block) {
    Eigen::MatrixXcd t = Eigen::MatrixXcd::Zero(nx, ni);
    int k = 0;
    for (int j : bind) t(j, k++) = 1.0;
    for (int j : bind) t(l.nb + j, k++) = 1.0;
    for (int m = 0; m < l.ne; ++m) t(2 * l.nb + m, k++) = 1.0;
    if (!con.dep.empty()) {
      // Columns of `rows` at the dependent entries are the columns of D (identity in R, L).
      Eigen::MatrixXcd rest = rows * t;
      const Eigen::MatrixXcd solved = -d.solve(rest);
      for (std::size_t i = 0; i < con.dep.size(); ++i) {
        const int j = b_of_p[static_cast<std::size_t>(con.dep[i])];
        t.row(block * l.nb + j) = solved.row(static_cast<Eigen::Index>(i));
      }
    }
    return t;
  };
  // T: positions (block 0) and rates (block 1) of the dependent coordinates.
  Eigen::MatrixXcd t = elimination(cpos, 0);
  {
    const Eigen::MatrixXcd tv = elimination(cvel, 1);
    for (int p : con.dep) {
      const int j = b_of_p[static_cast<std::size_t>(p)];
      t.row(l.nb + j) = tv.row(l.nb + j);
    }
  }
  // Y: the kinematic rows of the independent coordinates, and the combinations of the b'-
  // and eta-rows on which the constraint forces do no work.
  Eigen::MatrixXcd y = elimination(cwork, 1);
  for (int p : con.dep) y.row(b_of_p[static_cast<std::size_t>(p)]).setZero();
  {
    // Columns of y for b_ind keep only the kinematic row of that coordinate.
    for (int k = 0; k < nbi; ++k) {
      y.col(k).setZero();
      y(bind[static_cast<std::size_t>(k)], k) = 1.0;
    }
    // The b'_ind and eta columns carry no kinematic rows.
    y.topRows(l.nb).rightCols(ni - nbi).setZero();
  }

  const Eigen::MatrixXcd lty = lt * y;  // 2np x ni
  const Eigen::MatrixXcd rt = r * t;    // 2np x ni
  // E R T and A R T part by part (E = [I 0; 0 M], A = [0 I; -K -C], M, C, K block diagonal).
  Eigen::MatrixXcd ert(2 * l.np, ni), art(2 * l.np, ni);
  ert.topRows(l.np) = rt.topRows(l.np);
  art.topRows(l.np) = rt.bottomRows(l.np);
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    const Component& c = *a.parts[i];
    const int p0 = l.p0[i], n = c.order();
    const auto q = rt.middleRows(p0, n);
    const auto qd = rt.middleRows(l.np + p0, n);
    ert.middleRows(l.np + p0, n).noalias() = c.m.cast<Complex>() * qd;
    art.middleRows(l.np + p0, n).noalias() = -(c.k.cast<Complex>() * q);
    art.middleRows(l.np + p0, n).noalias() -= c.c.cast<Complex>() * qd;
  }
  const Eigen::MatrixXcd es = lty.transpose() * ert;
  const Eigen::MatrixXcd as = lty.transpose() * art;
  // Forces f_u enter the p'-rows as phi^T f_u.
  const Eigen::MatrixXcd bs = lty.bottomRows(l.np).transpose() * phi.transpose().cast<Complex>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> elu(es);
  if (ni > 0 && !(elu.rcond() > 1e-13))
    throw NumericalError(fmt::format(
        "synthesis: the system's mass is singular (reciprocal condition {:.3g}): every "
        "independent constraint or rigid-body coordinate needs a mass or an inertia, or must "
        "be listed in KDEP",
        elu.rcond()));
  ModalSystem out;
  out.state.s = elu.solve(as);
  out.state.b = elu.solve(bs);
  out.state.c = phi.cast<Complex>() * rt.topRows(l.np);
  solve_modes(out, "synthesis");
  return out;
}

ModalSystem component_system(const Component& c) {
  const int nf = c.nfree;
  ModalSystem out;
  out.state.s = c.modes.lambda.asDiagonal();
  const Eigen::MatrixXcd phi_f = c.phi.rightCols(nf).cast<Complex>();
  out.state.b = c.modes.left.bottomRows(nf).transpose() * phi_f.transpose();
  out.state.c = phi_f * c.modes.right.topRows(nf);
  // The state is already modal: its modes are the kept ones, V a scaled permutation (into
  // DYNALIST's order), V^-1 its transpose with the inverse scales; nothing to solve.
  const Eigen::Index n = c.modes.lambda.size();
  const std::vector<int> order = dynalist_order(c.modes.lambda);
  out.lambda.resize(n);
  out.modes_u.resize(out.state.c.rows(), n);
  for (Eigen::Index r = 0; r < n; ++r) {
    out.lambda[r] = c.modes.lambda[order[static_cast<std::size_t>(r)]];
    out.modes_u.col(r) = out.state.c.col(order[static_cast<std::size_t>(r)]);
  }
  const Eigen::VectorXcd factor = normalise_largest(out.modes_u);
  out.right = Eigen::MatrixXcd::Zero(n, n);
  out.left_t = Eigen::MatrixXcd::Zero(n, n);
  double lo = 1, hi = 1;
  for (Eigen::Index r = 0; r < n; ++r) {
    const int k = order[static_cast<std::size_t>(r)];
    out.right(k, r) = factor[r];
    out.left_t(r, k) = 1.0 / factor[r];
    lo = r == 0 ? std::abs(factor[r]) : std::min(lo, std::abs(factor[r]));
    hi = r == 0 ? std::abs(factor[r]) : std::max(hi, std::abs(factor[r]));
  }
  out.conditioning = n > 0 ? lo / hi : 1.0;
  if (!out.modes_u.allFinite() || !out.left_t.allFinite())
    throw NumericalError(component_label(c.name) + ": a mode shape is not finite");
  return out;
}

}  // namespace kytoon::linear
