// Storage that only grows, behind Eigen views of the present QP's size.
//
// The QPs of a frame have sizes of their own, one after the other. Eigen's
// own vectors and sparse matrices are exactly their size, and reallocate
// whenever it changes; the QP layer's containers instead keep arrays that
// only grow and show the present size through an Eigen::Map onto them, so
// that they stop allocating once they have met the largest QP (issue #17).
//
// * Vector and SparseMatrix own their arrays and are the layer's interface
//   types (Problem's and Result's members): they behave as Eigen's
//   VectorXd and compressed-column SparseMatrix in expressions, resize on
//   assignment as those do, copy deeply and hand their arrays over on a
//   move or swap;
// * VectorView, carve and grown_head place the work vectors of a solver
//   object in one buffer of its own.
//
// A view is pointed at its storage with placement new, Eigen's documented
// way of changing a Map's array ("Changing the mapped array", Eigen's Map
// class tutorial). Vector and SparseMatrix apply it to their Map base,
// which the tutorial does not cover: the language allows a base subobject
// to be replaced so only when the compiler's layout leaves it no tail
// padding to reuse, which holds for GCC and Clang (tests/qp/storage_test.cpp
// exercises every re-seat). Every vector's entries start at the start of
// an Eigen-allocated buffer (or a whole number of cache lines into it), so
// it is aligned as a VectorXd would be, and Eigen's vectorised reductions
// sum its entries in the same order: the numbers are those of Eigen's own
// types.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <initializer_list>
#include <new>
#include <utility>
#include <vector>

namespace oba::qp {

/// Eigen's own compressed-column matrix of the layer's index type, for
/// matrices built entry by entry (setFromTriplets, insert) and then
/// assigned to a SparseMatrix, or handed to CHOLMOD (cholmod_view.h).
using EigenSparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
/// A matrix of the same storage on arrays of the caller's.
using SparseView = Eigen::Map<const EigenSparse>;

/// A view of a QP-sized vector into a buffer of the caller's (carve).
using VectorView = Eigen::Map<Eigen::VectorXd>;

/// A vector of the present QP's size on a buffer of its own that only
/// grows. resize, setZero(n), setConstant(n, value) and assignment from an
/// Eigen expression size it as they size a VectorXd (resize keeps no
/// entries); copies copy the entries, moves and swaps exchange buffers.
/// Everything else writes through the Map and does not resize: `noalias()`
/// assignment, `+=`, the comma initialiser and functions taking
/// `Eigen::Ref` need a vector of the right size already.
class Vector : public VectorView {
 public:
  using Base = VectorView;

  Vector() : Base(nullptr, 0) {}
  explicit Vector(Eigen::Index n) : Base(nullptr, 0) { resize(n); }
  Vector(const Vector& other) : Vector(other.size()) { Base::operator=(other); }
  Vector(Vector&& other) noexcept : Base(nullptr, 0) { swap(other); }
  /// From any Eigen expression, as VectorXd's constructor.
  template <typename Derived>
  Vector(const Eigen::DenseBase<Derived>& other) : Vector(other.size()) {  // NOLINT: implicit, as Eigen's
    Base::operator=(other);
  }

  Vector& operator=(const Vector& other) {
    resize(other.size());
    Base::operator=(other);
    return *this;
  }
  Vector& operator=(Vector&& other) noexcept {
    swap(other);
    return *this;
  }
  /// As VectorXd's: `v = M * v` is safe even when v grows, because a
  /// growing vector is evaluated into its new buffer before the old one is
  /// freed.
  template <typename Derived>
  Vector& operator=(const Eigen::DenseBase<Derived>& other) {
    if (buffer_.size() < other.size()) {
      Eigen::VectorXd grown = other;
      buffer_.swap(grown);
      new (static_cast<Base*>(this)) Base(buffer_.data(), buffer_.size());
      return *this;
    }
    resize(other.size());
    Base::operator=(other);
    return *this;
  }

  /// n entries, of unspecified values; the buffer grows if it is too short.
  void resize(Eigen::Index n) {
    if (buffer_.size() < n) buffer_.resize(n);
    new (static_cast<Base*>(this)) Base(buffer_.data(), n);
  }
  using Base::setConstant;
  using Base::setZero;
  Vector& setZero(Eigen::Index n) {
    resize(n);
    Base::setZero();
    return *this;
  }
  Vector& setConstant(Eigen::Index n, double value) {
    resize(n);
    Base::setConstant(value);
    return *this;
  }

  /// Exchanges buffers and sizes (Eigen's DenseBase::swap, which exchanges
  /// entries, is hidden).
  void swap(Vector& other) noexcept {
    const Eigen::Index n = size(), other_n = other.size();
    buffer_.swap(other.buffer_);
    new (static_cast<Base*>(this)) Base(buffer_.data(), other_n);
    new (static_cast<Base*>(&other)) Base(other.buffer_.data(), n);
  }
  friend void swap(Vector& a, Vector& b) noexcept { a.swap(b); }

 private:
  Eigen::VectorXd buffer_;
};

/// A compressed-column matrix (rows in increasing order within each
/// column, no duplicates) of the present QP's size on arrays of its own
/// that only grow; an Eigen sparse matrix in expressions and iteration
/// (SparseMatrix::InnerIterator, selfadjointView, products). Assignment
/// from an Eigen sparse expression evaluates it; a matrix built in place
/// is sized by reset, filled through outerIndexPtr(), innerIndexPtr()
/// and valuePtr(), and closed by finish.
class SparseMatrix : public Eigen::Map<EigenSparse> {
 public:
  using Base = Eigen::Map<EigenSparse>;

  SparseMatrix() : Base(0, 0, 0, nullptr, nullptr, nullptr) { seat(0, 0, 0); }
  SparseMatrix(const SparseMatrix& other) : SparseMatrix() { *this = other; }
  SparseMatrix(SparseMatrix&& other) noexcept : Base(0, 0, 0, nullptr, nullptr, nullptr) {
    seat(0, 0, 0);
    swap(other);
  }
  /// From any Eigen sparse expression. Explicit, unlike EigenSparse's: a
  /// temporary made to bind a `const SparseMatrix&` would leave a dangling
  /// pointer in the objects that keep theirs (KktSystem, NormalEquations).
  template <typename Derived>
  explicit SparseMatrix(const Eigen::SparseMatrixBase<Derived>& other) : SparseMatrix() {
    *this = other;
  }

  SparseMatrix& operator=(const SparseMatrix& other);
  SparseMatrix& operator=(SparseMatrix&& other) noexcept {
    swap(other);
    return *this;
  }
  template <typename Derived>
  SparseMatrix& operator=(const Eigen::SparseMatrixBase<Derived>& other) {
    EigenSparse evaluated(other);
    evaluated.makeCompressed();
    return assign(evaluated.rows(), evaluated.cols(), evaluated.nonZeros(), evaluated.outerIndexPtr(),
                  evaluated.innerIndexPtr(), evaluated.valuePtr());
  }

  /// A rows×cols matrix with room for `capacity` entries, its arrays
  /// (cols + 1 column starts, then entries) left for the caller to fill;
  /// nonZeros() is 0 until finish.
  void reset(Eigen::Index rows, Eigen::Index cols, Eigen::Index capacity);
  /// Closes a matrix filled after reset: its entries are the first
  /// outerIndexPtr()[cols()] of the arrays.
  void finish();

  void swap(SparseMatrix& other) noexcept;
  friend void swap(SparseMatrix& a, SparseMatrix& b) noexcept { a.swap(b); }

 private:
  SparseMatrix& assign(Eigen::Index rows, Eigen::Index cols, Eigen::Index nonzeros, const int* outer,
                       const int* inner, const double* values);
  void seat(Eigen::Index rows, Eigen::Index cols, Eigen::Index nonzeros);

  std::vector<int> outer_, inner_;
  std::vector<double> values_;
  // The column start of a matrix with no arrays yet (0×0, or moved from),
  // so that outerIndexPtr()[0] is always there to read.
  int no_columns_ = 0;
};

/// The first `n` entries of `buffer`, which grows (and only grows) to hold
/// them: scratch vectors of QPs of changing sizes that stop allocating once
/// they have met the largest.
Eigen::VectorBlock<Eigen::VectorXd> grown_head(Eigen::VectorXd& buffer, Eigen::Index n);

/// Points each of `views` at `size` entries of `buffer`, one after the
/// other, growing the buffer if it is too short: the work vectors of QPs of
/// changing sizes, which stop allocating once they have met the largest.
/// Each view starts a whole number of cache lines into the buffer, so that
/// it is aligned as a vector of its own would be and Eigen's vectorised
/// reductions sum its entries in the same order.
void carve(Eigen::VectorXd& buffer, std::initializer_list<std::pair<VectorView*, Eigen::Index>> views);

}  // namespace oba::qp
