#include "dense_kkt_ma27.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstddef>
#include <limits>

// LAPACK (Fortran; the trailing hidden arguments are the lengths of the character ones).
extern "C" {
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
             const int* lwork, int* info, std::size_t uplo_len);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t uplo_len);
}

namespace {

// MA27's INFO(1) values used here.
constexpr int kIgnoredEntries = 1;  // warning: entries with an index out of range
constexpr int kRankDeficient = 3;   // warning: singular, INFO(2) = rank
constexpr int kBadN = -1;
constexpr int kBadNz = -2;
constexpr int kIwTooSmall = -3;  // INFO(2) = LIW needed
constexpr int kATooSmall = -4;   // INFO(2) = LA needed

constexpr int kInfoSize = 20;

// IW: a header, then five arrays of N (see the header file).
enum IwHeader { kDimension, kFactorStart, kReducedDimension, kLeafCount, kIwHeaderSize };
struct IwArrays {
  int* pivots;     // dsytrf's, of the reduced matrix
  int* position;   // row -> its index in the reduced matrix, -1 if eliminated as a leaf
  int* neighbour;  // a leaf's one off-diagonal neighbour
  int* kept;       // the reduced matrix's rows, ascending
  int* leaves;     // the eliminated leaves, in order
};
IwArrays iwArrays(int* iw, int n) {
  int* const base = iw + kIwHeaderSize;
  return {base, base + n, base + 2 * n, base + 3 * n, base + 4 * n};
}

// A after the entries: the dense matrix (N x N, later the reduced factor, M x M, from the
// same start), dsytrf's work, and each leaf's pivot and multiplier.
struct AArrays {
  double* factor;
  double* work;
  double* leaf_pivot;
  double* leaf_multiplier;
};
AArrays aArrays(double* a, int factor_start, int n) {
  double* const factor = a + factor_start;
  double* const work = factor + static_cast<std::ptrdiff_t>(n) * n;
  return {factor, work, work + n, work + 2 * n};
}

long long neededA(int n, int nz) {
  return static_cast<long long>(nz) + static_cast<long long>(n) * n + 3LL * n;
}
long long neededIw(int n) { return kIwHeaderSize + 5LL * n; }
bool sizesFit(int n, int nz) { return neededA(n, nz) <= INT_MAX; }

void clearInfo(int* info) { std::fill(info, info + kInfoSize, 0); }

bool inRange(int index, int n) { return index >= 1 && index <= n; }

constexpr double kLeafPivotThreshold = 0.1;  // smallest u for leaf pivots (MA27's default)

// Markers in IwArrays::position while leaves are chosen (it holds degrees then).
constexpr int kLeafEliminated = -1;
constexpr int kKept = -2;  // the neighbour of an eliminated leaf: stays in the reduced matrix

}  // namespace

extern "C" {

void ma27id_(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  icntl[0] = 6;  // error and diagnostic streams, as MA27 (never printed to here)
  icntl[1] = 6;
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = kLeafPivotThreshold;  // threshold u for leaf pivots (Ipopt: ma27_pivtol)
  cntl[1] = 1.0;
  cntl[2] = 0.0;  // pivots of magnitude <= this count as zero (exact zeros only)
}

void ma27ad_(int* n, int* nz, const int* irn, const int* icn, int* /*iw*/, int* /*liw*/, int* ikeep,
             int* /*iw1*/, int* nsteps, int* /*iflag*/, int* /*icntl*/, double* /*cntl*/, int* info,
             double* ops) {
  clearInfo(info);
  if (*n < 1 || !sizesFit(*n, std::max(*nz, 0))) {
    info[0] = kBadN;
    info[1] = *n;
    return;
  }
  if (*nz < 0) {
    info[0] = kBadNz;
    info[1] = *nz;
    return;
  }
  int ignored = 0;
  for (int k = 0; k < *nz; ++k) {
    if (!inRange(irn[k], *n) || !inRange(icn[k], *n)) ++ignored;
  }
  if (ignored > 0) {
    info[0] = kIgnoredEntries;
    info[1] = ignored;
  }
  // The order is chosen in ma27bd_ from the values; IKEEP is not used.
  for (int i = 0; i < 3 * *n; ++i) ikeep[i] = i < *n ? i + 1 : 0;
  *nsteps = 1;
  const int la = static_cast<int>(neededA(*n, *nz)), liw = static_cast<int>(neededIw(*n));
  info[2] = la;  // NRLTOT, NIRTOT: without compressions
  info[3] = liw;
  info[4] = la;  // NRLNEC, NIRNEC: what ma27bd_ needs
  info[5] = liw;
  info[6] = *n * *n;  // NRLADU, NIRADU: the factor at most
  info[7] = liw;
  *ops = static_cast<double>(*n) * *n * *n / 3.0;
}

void ma27bd_(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw,
             int* /*ikeep*/, int* /*nsteps*/, int* maxfrt, int* /*iw1*/, int* /*icntl*/,
             double* cntl, int* info) {
  clearInfo(info);
  const int dim = *n;
  if (dim < 1 || !sizesFit(dim, std::max(*nz, 0))) {
    info[0] = kBadN;
    info[1] = dim;
    return;
  }
  if (*nz < 0) {
    info[0] = kBadNz;
    info[1] = *nz;
    return;
  }
  if (*liw < neededIw(dim)) {
    info[0] = kIwTooSmall;
    info[1] = static_cast<int>(neededIw(dim));
    return;
  }
  if (*la < neededA(dim, *nz)) {
    info[0] = kATooSmall;
    info[1] = static_cast<int>(neededA(dim, *nz));
    return;
  }
  const AArrays ar = aArrays(a, *nz, dim);
  const IwArrays iwa = iwArrays(iw, dim);
  double* const full = ar.factor;
  const auto at = [full, dim](int row, int col) -> double& {  // lower triangle, row >= col
    return full[static_cast<std::ptrdiff_t>(col) * dim + row];
  };

  // Assemble the lower triangle (column-major); (i, j) and (j, i) are one entry.
  std::fill(full, ar.work, 0.0);
  int ignored = 0;
  for (int k = 0; k < *nz; ++k) {
    if (!inRange(irn[k], dim) || !inRange(icn[k], dim)) {
      ++ignored;
      continue;
    }
    at(std::max(irn[k], icn[k]) - 1, std::min(irn[k], icn[k]) - 1) += a[k];
  }

  // Leaves first: a row with a single off-diagonal entry c (to row p) and pivot d,
  // |d| >= u |c| (MA27's threshold test), is eliminated exactly by a_pp -= c^2 / d,
  // without fill. Ipopt's slack rows are such leaves (when their barrier term is not
  // tiny): the dense factorisation then works on fewer rows than n + 2 m. u is CNTL(1)
  // but at least MA27's default 0.1: Ipopt sets 1e-8 to keep MA27's fill down, and a
  // pivot that small loses digits (the growth is |c| / |d|), with nothing to gain here.
  int* const degree = iwa.position;
  std::fill(degree, degree + dim, 0);
  for (int col = 0; col < dim; ++col) {
    for (int row = col + 1; row < dim; ++row) {
      if (at(row, col) == 0.0) continue;
      ++degree[row];
      ++degree[col];
      iwa.neighbour[row] = col;
      iwa.neighbour[col] = row;
    }
  }
  const double u = std::max(cntl[0], kLeafPivotThreshold), zero_pivot = cntl[2];
  int leaves = 0, negative = 0;
  for (int k = 0; k < dim; ++k) {
    if (degree[k] != 1) continue;
    const int p = iwa.neighbour[k];
    const double d = at(k, k), c = at(std::max(k, p), std::min(k, p));
    if (!(std::abs(d) > zero_pivot) || !(std::abs(d) >= u * std::abs(c))) continue;  // NaN too
    at(p, p) -= c * c / d;
    ar.leaf_pivot[leaves] = d;
    ar.leaf_multiplier[leaves] = c / d;
    iwa.leaves[leaves++] = k;
    negative += d < 0.0 ? 1 : 0;
    degree[k] = kLeafEliminated;
    degree[p] = kKept;
  }

  // The rest, compressed in place to M x M (every element moves to a lower address,
  // visited in increasing order: nothing is overwritten before it is read).
  int reduced = 0;
  for (int k = 0; k < dim; ++k) {
    if (degree[k] == kLeafEliminated) {
      iwa.position[k] = -1;
    } else {
      iwa.kept[reduced] = k;
      iwa.position[k] = reduced++;
    }
  }
  if (reduced < dim) {
    for (int cj = 0; cj < reduced; ++cj) {
      for (int ci = cj; ci < reduced; ++ci) {
        full[static_cast<std::ptrdiff_t>(cj) * reduced + ci] = at(iwa.kept[ci], iwa.kept[cj]);
      }
    }
  }

  int zero = 0, two_by_two = 0;
  if (reduced > 0) {
    int lapack_info = 0;
    dsytrf_("L", &reduced, full, &reduced, iwa.pivots, ar.work, &reduced, &lapack_info, 1);
    // lapack_info > 0 (an exactly zero D(i,i)) is found again below, with CNTL(3).

    // Inertia of D: a 1x1 block d has the sign of d; a 2x2 block [p q; q r] has one
    // negative eigenvalue if p r - q^2 < 0, else two or none by the sign of p + r.
    for (int k = 0; k < reduced; ++k) {
      double* const d = full + static_cast<std::ptrdiff_t>(k) * reduced + k;
      if (iwa.pivots[k] > 0) {
        if (!(std::abs(*d) > zero_pivot)) {  // also NaN
          ++zero;
          // 1 / inf = 0 in dsytrs: the solution's component is zero, as MA27 sets it.
          *d = std::numeric_limits<double>::infinity();
        } else if (*d < 0.0) {
          ++negative;
        }
        continue;
      }
      // 2x2 block in rows k, k+1 (dsytrf marks both with the same negative pivot).
      const double p = d[0], q = d[1], r = d[reduced + 1];
      const double det = p * r - q * q, trace = p + r;
      if (!std::isfinite(det) || !std::isfinite(trace)) {
        zero += 2;
      } else if (det < 0.0) {
        negative += 1;
      } else if (det > 0.0) {
        negative += trace < 0.0 ? 2 : 0;
      } else {  // one zero eigenvalue; the other is the trace
        ++zero;
        negative += trace < 0.0 ? 1 : 0;
      }
      ++two_by_two;
      ++k;
    }
  }

  iw[kDimension] = dim;
  iw[kFactorStart] = *nz;
  iw[kReducedDimension] = reduced;
  iw[kLeafCount] = leaves;
  *maxfrt = dim;
  if (zero > 0) {
    info[0] = kRankDeficient;
    info[1] = dim - zero;
  } else if (ignored > 0) {
    info[0] = kIgnoredEntries;
    info[1] = ignored;
  }
  info[8] = reduced * reduced + 2 * leaves;  // NRLBDU, NIRBDU: storage of the factor
  info[9] = static_cast<int>(neededIw(dim));
  info[13] = two_by_two;  // NTWO
  info[14] = negative;    // NEIG
}

void ma27cd_(int* n, double* a, int* /*la*/, int* iw, int* /*liw*/, double* w, int* /*maxfrt*/,
             double* rhs, int* /*iw1*/, int* /*nsteps*/, int* /*icntl*/, double* /*cntl*/) {
  const int dim = *n, reduced = iw[kReducedDimension], leaves = iw[kLeafCount], one = 1;
  const IwArrays iwa = iwArrays(iw, dim);
  const AArrays ar = aArrays(a, iw[kFactorStart], dim);
  // L y = b for the leaves (column k of L: multiplier c / d in row p).
  for (int t = 0; t < leaves; ++t) {
    const int k = iwa.leaves[t];
    rhs[iwa.neighbour[k]] -= ar.leaf_multiplier[t] * rhs[k];
  }
  // The reduced system, gathered into W (MAXFRT = N long).
  if (reduced > 0) {
    for (int i = 0; i < reduced; ++i) w[i] = rhs[iwa.kept[i]];
    int lapack_info = 0;
    dsytrs_("L", &reduced, &one, ar.factor, &reduced, iwa.pivots, w, &reduced, &lapack_info, 1);
    for (int i = 0; i < reduced; ++i) rhs[iwa.kept[i]] = w[i];
  }
  // D z = y and L^T x = z for the leaves: x_k = y_k / d - (c / d) x_p.
  for (int t = 0; t < leaves; ++t) {
    const int k = iwa.leaves[t];
    rhs[k] = rhs[k] / ar.leaf_pivot[t] - ar.leaf_multiplier[t] * rhs[iwa.neighbour[k]];
  }
}

}  // extern "C"
