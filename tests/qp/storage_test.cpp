// The QP layer's containers (qp/storage.h): Eigen views of the present size
// onto storage that only grows. They keep their arrays when the size goes
// down and up again, copy deeply, hand their arrays over on a move or swap,
// are aligned as Eigen's own vectors (so that reductions give the same
// bits), and a matrix built in place or assigned from Eigen's equals
// Eigen's entry for entry.
#include "oba/qp/storage.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace oba::qp {
namespace {

Eigen::VectorXd ramp(Eigen::Index n) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = 1.0 / (3.0 + static_cast<double>(i));
  return v;
}

TEST(Vector, KeepsItsBufferWhenTheSizeFallsAndRisesAgain) {
  Vector v;
  EXPECT_EQ(v.size(), 0);
  v = ramp(100);
  const double* buffer = v.data();
  v.setZero(7);
  EXPECT_EQ(v.size(), 7);
  EXPECT_TRUE(v.isZero(0.0));
  EXPECT_EQ(v.data(), buffer);
  v = ramp(100);
  EXPECT_EQ(v.data(), buffer);
  EXPECT_EQ(v, ramp(100));
  v.setConstant(3, 2.5);
  EXPECT_EQ(v, Eigen::VectorXd::Constant(3, 2.5));
  EXPECT_EQ(v.data(), buffer);
}

TEST(Vector, CopiesDeeplyAndMovesByHandingTheBufferOver) {
  Vector a = ramp(10);
  Vector b = a;
  EXPECT_NE(b.data(), a.data());
  b[0] = -1.0;
  EXPECT_EQ(a[0], ramp(10)[0]);

  const double* a_buffer = a.data();
  const double* b_buffer = b.data();
  Vector c = std::move(a);
  EXPECT_EQ(c.data(), a_buffer);
  EXPECT_EQ(c, ramp(10));
  swap(b, c);
  EXPECT_EQ(b.data(), a_buffer);
  EXPECT_EQ(c.data(), b_buffer);
  EXPECT_EQ(b, ramp(10));
  EXPECT_EQ(c[0], -1.0);
  // Move assignment exchanges: the moved-from vector keeps the other buffer.
  Vector d = ramp(4);
  const double* d_buffer = d.data();
  d = std::move(b);
  EXPECT_EQ(d.data(), a_buffer);
  EXPECT_EQ(b.data(), d_buffer);
}

TEST(Vector, IsAlignedAsEigensOwnAndSumsToTheSameBits) {
  for (Eigen::Index n : {1, 5, 17, 33, 1001}) {
    Vector v;
    v = ramp(2000);  // the buffer is larger than the vector
    v = ramp(n);
    const Eigen::VectorXd own = ramp(n);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % EIGEN_MAX_ALIGN_BYTES, 0u);
    EXPECT_EQ(v.sum(), own.sum()) << n;
    EXPECT_EQ(v.dot(v), own.dot(own)) << n;
    EXPECT_EQ(v.squaredNorm(), own.squaredNorm()) << n;
  }
}

// A 3×4 matrix with an empty column, and Eigen's version of it.
EigenSparse eigen_example() {
  EigenSparse m(3, 4);
  std::vector<Eigen::Triplet<double>> entries{{0, 0, 1.0}, {2, 0, -2.0}, {1, 2, 3.0}, {0, 3, 4.0}, {2, 3, 5.0}};
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

void expect_equal(const SparseMatrix& ours, const EigenSparse& eigen) {
  ASSERT_EQ(ours.rows(), eigen.rows());
  ASSERT_EQ(ours.cols(), eigen.cols());
  ASSERT_EQ(ours.nonZeros(), eigen.nonZeros());
  EXPECT_EQ(Eigen::MatrixXd(ours), Eigen::MatrixXd(eigen));
  for (int j = 0; j < ours.outerSize(); ++j) {
    SparseMatrix::InnerIterator it(ours, j);
    EigenSparse::InnerIterator reference(eigen, j);
    for (; it && reference; ++it, ++reference) {
      EXPECT_EQ(it.row(), reference.row());
      EXPECT_EQ(it.value(), reference.value());
    }
    EXPECT_FALSE(it || reference) << "column " << j;
  }
}

TEST(SparseMatrix, BuiltInPlaceEqualsEigens) {
  SparseMatrix m;
  m.reset(3, 4, 8);
  EXPECT_EQ(m.nonZeros(), 0);
  int* outer = m.outerIndexPtr();
  int* inner = m.innerIndexPtr();
  double* value = m.valuePtr();
  const int starts[] = {0, 2, 2, 3, 5};
  const int rows[] = {0, 2, 1, 0, 2};
  const double values[] = {1.0, -2.0, 3.0, 4.0, 5.0};
  std::copy(std::begin(starts), std::end(starts), outer);
  std::copy(std::begin(rows), std::end(rows), inner);
  std::copy(std::begin(values), std::end(values), value);
  m.finish();
  expect_equal(m, eigen_example());
  const Eigen::Vector4d x(1.0, 2.0, 3.0, 4.0);
  EXPECT_EQ(Eigen::Vector3d(m * x), Eigen::Vector3d(eigen_example() * x));
}

TEST(SparseMatrix, KeepsItsArraysAndCopiesDeeply) {
  SparseMatrix m(eigen_example());
  expect_equal(m, eigen_example());
  const int* outer = m.outerIndexPtr();
  const double* values = m.valuePtr();
  // Smaller, then the first again: the same arrays.
  EigenSparse small(2, 2);
  small.insert(1, 1) = 7.0;
  m = small;
  expect_equal(m, small);
  m = eigen_example();
  EXPECT_EQ(m.outerIndexPtr(), outer);
  EXPECT_EQ(m.valuePtr(), values);

  SparseMatrix copy = m;
  EXPECT_NE(copy.valuePtr(), m.valuePtr());
  copy.valuePtr()[0] = 100.0;
  expect_equal(m, eigen_example());

  SparseMatrix other(small);
  swap(m, other);
  expect_equal(m, small);
  expect_equal(other, eigen_example());
  EXPECT_EQ(other.valuePtr(), values);

  // From an expression: the transpose, as the Clp backend reads P.
  const SparseMatrix transposed(eigen_example().transpose());
  expect_equal(transposed, EigenSparse(eigen_example().transpose()));
}

TEST(SparseMatrix, AMovedFromMatrixIsAnEmptyOne) {
  SparseMatrix m(eigen_example());
  SparseMatrix taken(std::move(m));
  expect_equal(taken, eigen_example());
  // NOLINTNEXTLINE(bugprone-use-after-move): what a moved-from matrix is, is the point
  const SparseMatrix copy(m);
  EXPECT_EQ(copy.rows(), 0);
  EXPECT_EQ(copy.cols(), 0);
  EXPECT_EQ(copy.nonZeros(), 0);
  m.finish();
  EXPECT_EQ(m.nonZeros(), 0);
  m = eigen_example();
  expect_equal(m, eigen_example());
}

TEST(Vector, AnExpressionOfItselfMayGrowIt) {
  // v = M v with M taller than v: the product reads v's old buffer while
  // the new one is filled, as it would with a VectorXd.
  Vector v(Eigen::Vector2d(1.0, 2.0));
  Eigen::MatrixXd tall(5, 2);
  tall << 1, 0, 0, 1, 1, 1, 2, 0, 0, 3;
  const Eigen::VectorXd expected = tall * Eigen::Vector2d(1.0, 2.0);
  v = tall * v;
  EXPECT_EQ(Eigen::VectorXd(v), expected);
}

}  // namespace
}  // namespace oba::qp
