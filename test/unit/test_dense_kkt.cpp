// The dense KKT solver through its MA27 calling interface, called the way Ipopt's
// Ma27TSolverInterface calls it: ma27id_ for defaults, ma27ad_ for the workspace sizes
// (INFO(5), INFO(6)), ma27bd_ to factor the triplets in A[0, NZ), ma27cd_ per right-hand
// side. Inertia and solutions worked out by hand (in the comments), or built into the
// matrix (KKT matrices with known inertia and a chosen solution), with and without leaf
// rows (one off-diagonal entry) that are eliminated before the dense factorisation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../../src/planner/dense_kkt/dense_kkt_ma27.h"

namespace {

struct Entry {
  int row, col;  // 1-based, either triangle
  double value;
};

// One matrix through the interface, with Ipopt's workspaces.
class DenseKkt {
 public:
  DenseKkt(int n, const std::vector<Entry>& entries) : n_(n) {
    for (const Entry& e : entries) {
      irn_.push_back(e.row);
      icn_.push_back(e.col);
      values_.push_back(e.value);
    }
    nz_ = static_cast<int>(entries.size());
    ma27id_(icntl_, cntl_);
    std::vector<int> iw(2 * (2 * nz_ + 3 * n_ + 1)), iw1(2 * n_);
    int liw = static_cast<int>(iw.size()), iflag = 0;
    double ops = 0.0;
    ikeep_.resize(3 * n_);
    ma27ad_(&n_, &nz_, irn_.data(), icn_.data(), iw.data(), &liw, ikeep_.data(), iw1.data(),
            &nsteps_, &iflag, icntl_, cntl_, analysis_, &ops);
    la_ = std::max(nz_, analysis_[4]);
    liw_ = analysis_[5];
  }

  const int* analysis() const { return analysis_; }

  // Factors the entries (or `values`, same pattern); returns INFO(1); fills info_.
  int factor(const std::vector<double>* values = nullptr) {
    a_.assign(la_, 0.0);
    iw_.assign(liw_, 0);
    const std::vector<double>& v = values != nullptr ? *values : values_;
    std::copy(v.begin(), v.end(), a_.begin());
    std::vector<int> iw1(2 * n_);
    ma27bd_(&n_, &nz_, irn_.data(), icn_.data(), a_.data(), &la_, iw_.data(), &liw_, ikeep_.data(),
            &nsteps_, &maxfrt_, iw1.data(), icntl_, cntl_, info_);
    return info_[0];
  }
  int negativeEigenvalues() const { return info_[14]; }
  void setPivotThreshold(double u) { cntl_[0] = u; }  // CNTL(1); Ipopt sets ma27_pivtol
  int rank() const { return info_[1]; }
  void shrinkWorkspaces(int la, int liw) {
    la_ = la;
    liw_ = liw;
  }

  std::vector<double> solve(std::vector<double> rhs) {
    std::vector<double> w(maxfrt_);
    std::vector<int> iw1(nsteps_);
    ma27cd_(&n_, a_.data(), &la_, iw_.data(), &liw_, w.data(), &maxfrt_, rhs.data(), iw1.data(),
            &nsteps_, icntl_, cntl_);
    return rhs;
  }

  int info(int fortran_index) const { return info_[fortran_index - 1]; }

 private:
  int n_, nz_ = 0;
  std::vector<int> irn_, icn_, ikeep_, iw_;
  std::vector<double> values_, a_;
  int icntl_[30] = {}, analysis_[20] = {}, info_[20] = {};
  double cntl_[5] = {};
  int nsteps_ = 0, maxfrt_ = 0, la_ = 0, liw_ = 0;
};

void expectVectorNear(const std::vector<double>& actual, const std::vector<double>& expected,
                      double tol) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
  }
}

TEST(DenseKkt, TwoByTwoSaddle) {
  // [[2, 1], [1, -3]]: det = -7 < 0, one negative eigenvalue.
  // [[2, 1], [1, -3]] x = [3, -2]: y = 3 - 2x, x - 9 + 6x = -2 -> x = 1, y = 1.
  DenseKkt m(2, {{1, 1, 2.0}, {2, 1, 1.0}, {2, 2, -3.0}});
  ASSERT_EQ(m.analysis()[0], 0);
  ASSERT_EQ(m.factor(), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 1);
  expectVectorNear(m.solve({3.0, -2.0}), {1.0, 1.0}, 1e-14);
}

TEST(DenseKkt, KktBlockOneConstraint) {
  // [[H, A^T], [A, 0]], H = diag(1, 2), A = [1 1]: H positive definite and A of full row
  // rank give inertia (2 positive, 1 negative). Entries of A given in the upper triangle.
  // rhs [0, 0, 1]: x1 + l = 0, 2 x2 + l = 0, x1 + x2 = 1 -> l = -2/3, x = (2/3, 1/3).
  DenseKkt m(3, {{1, 1, 1.0}, {2, 2, 2.0}, {1, 3, 1.0}, {2, 3, 1.0}});
  ASSERT_EQ(m.factor(), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 1);
  expectVectorNear(m.solve({0.0, 0.0, 1.0}), {2.0 / 3.0, 1.0 / 3.0, -2.0 / 3.0}, 1e-14);
}

TEST(DenseKkt, KktBlockTwoConstraints) {
  // H = diag(1, 2), A = [[1, 1], [1, -1]]: inertia (2, 2).
  // rhs [0, 0, 1, 0]: x1 + x2 = 1, x1 - x2 = 0 -> x = (1/2, 1/2);
  // 1/2 + l1 + l2 = 0 and 1 + l1 - l2 = 0 -> l1 = -3/4, l2 = 1/4.
  DenseKkt m(4, {{1, 1, 1.0}, {2, 2, 2.0}, {3, 1, 1.0}, {3, 2, 1.0}, {4, 1, 1.0}, {4, 2, -1.0}});
  ASSERT_EQ(m.factor(), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 2);
  expectVectorNear(m.solve({0.0, 0.0, 1.0, 0.0}), {0.5, 0.5, -0.75, 0.25}, 1e-14);
}

TEST(DenseKkt, ZeroDiagonalNeedsATwoByTwoPivot) {
  // [[0, 1], [1, 0]]: eigenvalues +1 and -1 (no 1x1 pivot exists: Bunch-Kaufman takes the
  // 2x2 block, INFO(14) = 1). [[0, 1], [1, 0]] x = [2, 5] -> x = (5, 2).
  DenseKkt m(2, {{2, 1, 1.0}});
  ASSERT_EQ(m.factor(), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 1);
  EXPECT_EQ(m.info(14), 1);
  expectVectorNear(m.solve({2.0, 5.0}), {5.0, 2.0}, 1e-14);
}

TEST(DenseKkt, NegativeDefinite) {
  // [[-2, 1], [1, -2]]: eigenvalues -1 and -3. x = (1, 1) gives rhs (-1, -1).
  DenseKkt m(2, {{1, 1, -2.0}, {1, 2, 1.0}, {2, 2, -2.0}});
  ASSERT_EQ(m.factor(), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 2);
  expectVectorNear(m.solve({-1.0, -1.0}), {1.0, 1.0}, 1e-14);
}

TEST(DenseKkt, DuplicateEntriesAreSummed) {
  // The saddle of TwoByTwoSaddle split into pieces, off-diagonal in both triangles:
  // (1,1) = 1.5 + 0.5, (2,1) + (1,2) = 0.25 + 0.75, (2,2) = -1 - 2.
  DenseKkt m(2, {{1, 1, 1.5}, {2, 1, 0.25}, {2, 2, -1.0}, {1, 1, 0.5}, {1, 2, 0.75}, {2, 2, -2.0}});
  ASSERT_EQ(m.factor(), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 1);
  expectVectorNear(m.solve({3.0, -2.0}), {1.0, 1.0}, 1e-14);
}

TEST(DenseKkt, RefactorisationWithNewValues) {
  // Ipopt refills A[0, NZ) every iteration and factors again on the same workspaces.
  // Pattern (1,1), (2,1), (2,2). First [[4, 0], [0, 1]] (no negative eigenvalue),
  // then [[1, 2], [2, 1]]: det = -3, one negative; x = (1, 1) gives rhs (3, 3).
  DenseKkt m(2, {{1, 1, 4.0}, {2, 1, 0.0}, {2, 2, 1.0}});
  ASSERT_EQ(m.factor(), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 0);
  expectVectorNear(m.solve({8.0, 3.0}), {2.0, 3.0}, 1e-14);
  const std::vector<double> second = {1.0, 2.0, 1.0};
  ASSERT_EQ(m.factor(&second), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 1);
  expectVectorNear(m.solve({3.0, 3.0}), {1.0, 1.0}, 1e-14);
}

// Ipopt's augmented system with inequality slacks:
//   [[H, 0, J^T], [0, S, -I], [J, -I, -D]]
// H = diag(1 + i) and S = diag(sigma) positive definite, D = diag(1/2) positive: the
// Schur complement -D - J H^-1 J^T - S^-1 is negative definite, so the inertia is
// (nx + m positive, m negative) whatever J is. Without slacks (m = 0 slack rows) the
// same with (nx positive, m negative). The solution x is chosen; rhs = K x.
void checkKkt(bool slacks, double pivot_threshold) {
  const int nx = 30, m = 50, ns = slacks ? m : 0, n = nx + ns + m;
  std::vector<std::vector<double>> k(n, std::vector<double>(n, 0.0));
  for (int i = 0; i < nx; ++i) k[i][i] = 1.0 + i;
  for (int r = 0; r < m; ++r) {
    const int row = nx + ns + r;
    k[row][row] = -0.5;
    for (int c = 0; c < nx; ++c) {
      if ((r + c) % 3 == 0) continue;  // some structural zeros
      k[row][c] = k[c][row] = std::sin(7.0 * r + 3.0 * c + 1.0);
    }
    if (slacks) {
      // Slack pivots from 1e-9 to 1e3: some fail the threshold test (kept in the rest).
      k[nx + r][nx + r] = std::pow(10.0, -9.0 + 12.0 * r / (m - 1));
      k[row][nx + r] = k[nx + r][row] = -1.0;
    }
  }
  std::vector<Entry> entries;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      if (k[i][j] != 0.0) entries.push_back({i + 1, j + 1, k[i][j]});
    }
  }
  std::vector<double> x(n), rhs(n, 0.0);
  for (int i = 0; i < n; ++i) x[i] = std::cos(0.37 * i) + 0.1 * i;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) rhs[i] += k[i][j] * x[j];
  }
  DenseKkt kkt(n, entries);
  kkt.setPivotThreshold(pivot_threshold);
  ASSERT_EQ(kkt.factor(), 0);
  EXPECT_EQ(kkt.negativeEigenvalues(), m);
  // Components scale with 1 / sigma through the slacks: a relative tolerance.
  const std::vector<double> solution = kkt.solve(rhs);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(solution[i], x[i], 1e-8 * (1.0 + std::abs(x[i])));
}

TEST(DenseKkt, LargerKktWithKnownInertiaAndSolution) { checkKkt(false, 0.1); }
TEST(DenseKkt, KktWithSlacksMa27Threshold) { checkKkt(true, 0.1); }
// Ipopt's ma27_pivtol (1e-8) would accept slack pivots of 1e-8: the elimination then
// grows |c| / |d| = 1e8 and loses digits. The leaves' threshold stays at least 0.1.
TEST(DenseKkt, KktWithSlacksIpoptPivotToleranceKeepsAccuracy) { checkKkt(true, 1e-8); }

TEST(DenseKkt, LeavesAreEliminatedExactly) {
  // [[2, 0, 1], [0, 1/2, -1], [1, -1, 0]]: rows 1 and 2 are leaves of row 3.
  // Eliminating both: a33 = 0 - 1/2 - 1/(1/2) = -2.5; pivots 2, 1/2, -2.5: inertia
  // (2, 1). det by cofactors: 2 (0 - 1) + 1 (0 - 1/2) = -2.5 = 2 * 0.5 * -2.5.
  // x = (1, 2, 3): rhs = (2 + 3, 1 - 3, 1 - 2) = (5, -2, -1).
  DenseKkt m(3, {{1, 1, 2.0}, {2, 2, 0.5}, {3, 1, 1.0}, {3, 2, -1.0}});
  ASSERT_EQ(m.factor(), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 1);
  EXPECT_EQ(m.info(14), 0);  // no 2x2 block
  expectVectorNear(m.solve({5.0, -2.0, -1.0}), {1.0, 2.0, 3.0}, 1e-14);
}

TEST(DenseKkt, SmallLeafPivotFailsTheThresholdTest) {
  // [[e, 1], [1, 0]], e = 1e-12: |e| < 0.1 * 1, so row 1 is not eliminated; the dense
  // factorisation takes the 2x2 block (det = -1: one negative eigenvalue).
  // x0 + 0 = 2 -> x0 = 2 (second row); e x0 + x1 = 1 -> x1 = 1 - 2e.
  const double e = 1e-12;
  DenseKkt m(2, {{1, 1, e}, {2, 1, 1.0}});
  ASSERT_EQ(m.factor(), 0);
  EXPECT_EQ(m.negativeEigenvalues(), 1);
  EXPECT_EQ(m.info(14), 1);
  expectVectorNear(m.solve({1.0, 2.0}), {2.0, 1.0 - 2.0 * e}, 1e-15);
}

TEST(DenseKkt, SingularMatrixIsReportedWithItsRank) {
  // [[1, 1], [1, 1]]: rank 1. MA27 reports INFO(1) = 3 and the rank in INFO(2).
  DenseKkt m(2, {{1, 1, 1.0}, {2, 1, 1.0}, {2, 2, 1.0}});
  EXPECT_EQ(m.factor(), 3);
  EXPECT_EQ(m.rank(), 1);
  // A consistent right-hand side is still solved (the zero pivot's component set to 0,
  // as MA27 does): any x with x1 + x2 = 2.
  const std::vector<double> x = m.solve({2.0, 2.0});
  EXPECT_NEAR(x[0] + x[1], 2.0, 1e-14);
  EXPECT_TRUE(x[0] == 0.0 || x[1] == 0.0);
}

TEST(DenseKkt, DependentConstraintsAreSingular) {
  // [[I, A^T], [A, 0]] with A = [[1, 1], [2, 2]] (second row twice the first): rank 3.
  DenseKkt m(4, {{1, 1, 1.0}, {2, 2, 1.0}, {3, 1, 1.0}, {3, 2, 1.0}, {4, 1, 2.0}, {4, 2, 2.0}});
  EXPECT_EQ(m.factor(), 3);
  EXPECT_EQ(m.rank(), 3);
}

TEST(DenseKkt, ZeroMatrixHasRankZero) {
  DenseKkt m(3, {{1, 1, 0.0}, {3, 2, 0.0}});
  EXPECT_EQ(m.factor(), 3);
  EXPECT_EQ(m.rank(), 0);
}

TEST(DenseKkt, WorkspaceSizesAndTooSmallWorkspaces) {
  // A: the entries, the dense matrix, dsytrf's work, leaf pivots and multipliers:
  // NZ + N^2 + 3 N = 4 + 9 + 9; IW: a header of 4 and five arrays of N = 4 + 15.
  DenseKkt m(3, {{1, 1, 1.0}, {2, 2, 2.0}, {1, 3, 1.0}, {2, 3, 1.0}});
  EXPECT_EQ(m.analysis()[4], 22);
  EXPECT_EQ(m.analysis()[5], 19);
  m.shrinkWorkspaces(21, 19);
  EXPECT_EQ(m.factor(), -4);  // LA too small, needed length in INFO(2)
  EXPECT_EQ(m.info(2), 22);
  m.shrinkWorkspaces(22, 18);
  EXPECT_EQ(m.factor(), -3);  // LIW too small
  EXPECT_EQ(m.info(2), 19);
}

TEST(DenseKkt, OutOfRangeEntriesAreIgnoredWithAWarning) {
  // The entry (3, 1) of a 2x2 matrix is ignored: MA27's INFO(1) = 1, INFO(2) = count.
  DenseKkt m(2, {{1, 1, 2.0}, {3, 1, 5.0}, {2, 1, 1.0}, {2, 2, -3.0}});
  EXPECT_EQ(m.analysis()[0], 1);
  EXPECT_EQ(m.analysis()[1], 1);
  EXPECT_EQ(m.factor(), 1);
  EXPECT_EQ(m.negativeEigenvalues(), 1);
  expectVectorNear(m.solve({3.0, -2.0}), {1.0, 1.0}, 1e-14);
}

TEST(DenseKkt, BadDimensionIsAnError) {
  DenseKkt m(0, {});
  EXPECT_EQ(m.analysis()[0], -1);
}

}  // namespace
