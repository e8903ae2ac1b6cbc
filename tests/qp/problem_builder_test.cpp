#include "oba/qp/problem_builder.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace oba::qp {
namespace {

TEST(ProblemBuilder, SumsDuplicatesAndKeepsTheUpperTriangle) {
  ProblemBuilder b;
  const int x = b.add_variable(-1.0, 2.0, 3.0);
  const int y = b.add_variable();
  b.add_quadratic(x, x, 2.0);
  b.add_quadratic(y, x, 0.5);  // below the diagonal: stored as (x, y)
  b.add_quadratic(x, y, 0.25);
  const int r = b.add_row(0.0, kInfinity);
  b.add_coefficient(r, y, 1.0);
  b.add_coefficient(r, x, 4.0);
  b.add_coefficient(r, y, 1.0);
  b.add_constant(7.0);
  Problem p;
  b.build(p);
  validate(p);
  EXPECT_EQ(p.P.nonZeros(), 2);
  EXPECT_EQ(p.P.coeff(0, 0), 2.0);
  EXPECT_EQ(p.P.coeff(0, 1), 0.75);
  EXPECT_EQ(p.P.coeff(1, 0), 0.0);
  EXPECT_EQ(p.A.nonZeros(), 2);
  EXPECT_EQ(p.A.coeff(0, 0), 4.0);
  EXPECT_EQ(p.A.coeff(0, 1), 2.0);
  EXPECT_EQ(p.q[0], 3.0);
  EXPECT_EQ(p.r, 7.0);
  // ½·2·1 + 0.75·1·1 + 3·1 + 7 at x = y = 1.
  EXPECT_DOUBLE_EQ(p.objective(Eigen::Vector2d(1.0, 1.0)), 1.0 + 0.75 + 3.0 + 7.0);
}

TEST(ProblemBuilder, RebuildingTheSameSizeReusesStorage) {
  ProblemBuilder b;
  Problem p;
  auto fill = [&b](double scale) {
    b.clear();
    for (int j = 0; j < 50; ++j) b.add_variable(-1.0, 1.0);
    for (int i = 0; i < 80; ++i) {
      const int r = b.add_row(-kInfinity, scale * i);
      b.add_coefficient(r, i % 50, scale);
      b.add_coefficient(r, (7 * i + 3) % 50, -scale);
    }
    for (int j = 0; j < 50; ++j) b.add_quadratic(j, j, scale);
  };
  fill(1.0);
  b.build(p);
  const double* a_values = p.A.valuePtr();
  const int* a_outer = p.A.outerIndexPtr();
  const double* p_values = p.P.valuePtr();
  fill(2.0);
  b.build(p);
  EXPECT_EQ(p.A.valuePtr(), a_values);
  EXPECT_EQ(p.A.outerIndexPtr(), a_outer);
  EXPECT_EQ(p.P.valuePtr(), p_values);
  EXPECT_EQ(p.A.coeff(1, 1), 2.0);
  EXPECT_EQ(p.u[3], 6.0);
}

TEST(ProblemBuilder, RejectsEntriesOutsideTheProblem) {
  ProblemBuilder b;
  b.add_variable();
  b.add_row(0.0, 1.0);
  b.add_coefficient(0, 3, 1.0);
  Problem p;
  EXPECT_THROW(b.build(p), std::out_of_range);
}

TEST(Problem, ValidateNamesTheOffendingEntry) {
  ProblemBuilder b;
  b.add_variable(2.0, 1.0);
  Problem p;
  b.build(p);
  try {
    validate(p);
    FAIL() << "crossed bounds accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("variable 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace oba::qp
