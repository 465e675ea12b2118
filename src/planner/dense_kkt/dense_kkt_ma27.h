// A dense, exact symmetric-indefinite solver behind HSL MA27's calling interface, for
// Ipopt's HSL loader (Debian's Ipopt 3.11 has MUMPS only, but dlopens an "HSL" library on
// request: see RobotSolver in planner.cpp). The planner's KKT systems have 30-300 rows;
// MUMPS spends most of its time there on set-up, not arithmetic. This library assembles
// the triplets into a dense matrix, eliminates its leaves (rows with one off-diagonal
// entry, such as Ipopt's slack rows; MA27's threshold test |d| >= u |c| on each pivot,
// u = max(CNTL(1), 0.1)) exactly, and factors the rest with LAPACK's Bunch-Kaufman dsytrf.
//
// Fortran convention: every argument by pointer, indices 1-based, (i, j) and (j, i) the
// same entry, duplicates summed, out-of-range entries ignored (INFO(1) = 1, as MA27).
//
// Workspaces (sizes reported by ma27ad_ in INFO(5) and INFO(6), allocated by the caller):
//   A:  [0, NZ) the entries (input to ma27bd_) | N*N: the assembled matrix, then from the
//       same start dsytrf's factor of the M x M rest (column-major, lower) | N: dsytrf's
//       work | N: the leaves' pivots | N: the leaves' multipliers
//   IW: N, start of the factor in A, M, number of leaves | N: dsytrf's pivots | N: row ->
//       index in the rest | N: a leaf's neighbour | N: rows of the rest | N: the leaves
// Results as MA27 reports them: INFO(15) the number of negative eigenvalues (the leaves'
// pivots and the 1x1 and 2x2 blocks of D: Sylvester's law of inertia), INFO(14) the
// number of 2x2 blocks; a pivot of magnitude <= CNTL(3) (0 by default, i.e. exactly zero)
// makes the matrix singular: INFO(1) = 3 and INFO(2) = its rank; ma27cd_ then sets the
// solution's components for those pivots to zero, as MA27 does. Too small workspaces:
// INFO(1) = -3 (IW) or -4 (A) with the length needed in INFO(2).
#pragma once

// The library is built with hidden visibility: only these four entry points are exported.
#define MVPC_DENSE_KKT_API __attribute__((visibility("default")))

extern "C" {

// Defaults: ICNTL(30), CNTL(5) (used: CNTL(1) the leaves' pivot threshold, CNTL(3) the
// zero-pivot threshold).
MVPC_DENSE_KKT_API void ma27id_(int* icntl, double* cntl);

// Analysis: checks the indices, returns the workspace sizes (INFO(5): A, INFO(6): IW),
// IKEEP (3N, unused) and NSTEPS (1).
MVPC_DENSE_KKT_API void ma27ad_(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw,
                                int* ikeep, int* iw1, int* nsteps, int* iflag, int* icntl,
                                double* cntl, int* info, double* ops);

// Factorisation of the entries A[0, NZ); MAXFRT = N (W of ma27cd_ holds the rest).
MVPC_DENSE_KKT_API void ma27bd_(int* n, int* nz, const int* irn, const int* icn, double* a, int* la,
                                int* iw, int* liw, int* ikeep, int* nsteps, int* maxfrt, int* iw1,
                                int* icntl, double* cntl, int* info);

// Solve with the factor from ma27bd_: RHS in, solution out.
MVPC_DENSE_KKT_API void ma27cd_(int* n, double* a, int* la, int* iw, int* liw, double* w,
                                int* maxfrt, double* rhs, int* iw1, int* nsteps, int* icntl,
                                double* cntl);

}  // extern "C"
