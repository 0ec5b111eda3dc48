// The inner loops of the integrator's SUNDIALS objects (sim/ode_integrator.h), compiled with
// this project: vector operations of a serial N_Vector, and a band matrix with its LU solver.
//
// Why: CVODE spends its time in a few kernels, the vector sums and norms of every step and
// the factorisation and solves of the Newton matrix, and the library as packaged (Debian 12's
// libsundials 6.4) is built without optimisation: an N_VLinearSum costs ~20 instructions per
// element and a band solve of the 127 states of the 20-segment dynamic tether ~145 000. The
// kernels here are the same algorithms on the same storage (the serial N_Vector's array,
// SUNDIALS' band layout, LINPACK's partial pivoting within the band), operation for
// operation, so the results are those of the library's own kernels; they only run at the
// compiler's full optimisation. They are installed through SUNDIALS' operation tables
// (N_Vector_Ops, SUNMatrix_Ops, a SUNLinearSolver of our own), which SUNDIALS provides for
// exactly this, and travel with clones.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <vector>

namespace kytoon::sim::sundials {

// Replaces the vector operations CVODE uses on its hot path (linear sums and combinations,
// scaling, constants, the weighted RMS norm, the error-weight operations) of the serial vector
// v and of every vector later cloned from it. Throws std::invalid_argument for a vector that
// is not serial.
void install_vector_kernels(N_Vector v);

// A SUNDIALS band matrix (SUNMATRIX_BAND, n x n, `upper` and `lower` bandwidths, the LU's
// fill-in stored) whose zero, copy, scale-add-identity and clone operations are ours. Null if
// SUNDIALS cannot allocate it.
SUNMatrix band_matrix(sunindextype n, sunindextype upper, sunindextype lower, SUNContext ctx);

// A direct linear solver for a band matrix from band_matrix(): LU with partial pivoting in
// the band (band_factor), then band_solve. Setup returns SUNLS_LUFACT_FAIL (recoverable: CVODE
// retries with a smaller step) for a zero pivot. Null if SUNDIALS cannot allocate it.
SUNLinearSolver band_solver(SUNMatrix A, SUNContext ctx);

// Where the factors of a band matrix are nonzero: below[k] multipliers under the diagonal of
// column k of L (up to its last nonzero one), and column k of U from row above[k] (its first
// nonzero) to the diagonal. Inside the band storage a chain's factors are narrower than the
// band, which is as wide as its widest coupling (sim/tethered_system.h: the balloon's);
// skipping the zeros outside these extents saves work and changes no result.
struct BandExtents {
  std::vector<sunindextype> below, above;
};

// LU factorisation in place of a band matrix in SUNDIALS' storage: column j in cols[j], its
// element i at cols[j][i - j + smu], smu >= min(n - 1, mu + ml) rows above the diagonal for
// the fill-in (SUNDlsMat_bandGBTRF's algorithm, partial pivoting within the band). Returns 0,
// or k + 1 if the k-th pivot is zero. With `extents`, also the factors' extents.
sunindextype band_factor(double** cols, sunindextype n, sunindextype mu, sunindextype ml,
                         sunindextype smu, sunindextype* pivots, BandExtents* extents = nullptr);
// Solves A x = b with the factors of band_factor (and its extents, when given); b is
// overwritten by x.
void band_solve(double* const* cols, sunindextype n, sunindextype smu, sunindextype ml,
                const sunindextype* pivots, double* b, const BandExtents* extents = nullptr);

}  // namespace kytoon::sim::sundials
