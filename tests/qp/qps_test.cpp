#include "oba/qp/clp_solver.h"
#include "oba/qp/interior_point_solver.h"
#include "oba/qp/qps.h"

#include "synthetic_position_update.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace oba::qp {
namespace {

const std::string kData = std::string(OBA_SOURCE_DIR) + "/tests/qp/data/";

Problem parse(const std::string& text) {
  std::istringstream in(text);
  return read_qps(in, "test.qps");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const QpsError& e) {
    return e.what();
  }
  return "";
}

TEST(Qps, ReadsHs21WithRangesAndTheObjectiveConstant) {
  const Problem p = read_qps_file(kData + "HS21.qps");
  ASSERT_EQ(p.num_variables(), 2);
  ASSERT_EQ(p.num_constraints(), 3);
  EXPECT_EQ(p.r, -100.0);  // RHS OBJ 100 means r = −100
  EXPECT_EQ(p.l[1], 2.0);
  EXPECT_EQ(p.u[1], 50.0);  // G row with range 48
  EXPECT_EQ(p.xl[0], -kInfinity);
  EXPECT_EQ(p.P.coeff(0, 0), 0.02);
  EXPECT_EQ(p.P.coeff(1, 1), 2.0);
}

TEST(Qps, MpsRules) {
  const Problem p = parse(
      "NAME T\nROWS\n N COST\n E EQ\n L LE\n N FREE\nCOLUMNS\n"
      "    X COST 1 EQ 2\n    X LE 1\n    Y EQ 1 FREE 3\n"
      "RHS\n    RHS EQ 4 LE 5\nRANGES\n    RNG EQ -2 LE 3\n"
      "BOUNDS\n UP BND X -1\n LO BND Y -2\n UP BND Y -1\nQUADOBJ\n    X X 2\n    X Y 1\nENDATA\n");
  ASSERT_EQ(p.num_constraints(), 3);
  EXPECT_EQ(p.l[0], 2.0);  // E with negative range: [rhs + R, rhs]
  EXPECT_EQ(p.u[0], 4.0);
  EXPECT_EQ(p.l[1], 2.0);  // L with range: [rhs − |R|, rhs]
  EXPECT_EQ(p.u[1], 5.0);
  EXPECT_EQ(p.l[2], -kInfinity);  // extra N row kept as a free row
  EXPECT_EQ(p.xl[0], -kInfinity);  // negative UP with default lower bound
  EXPECT_EQ(p.xl[1], -2.0);        // ... but not when LO was given
  EXPECT_EQ(p.P.coeff(0, 1), 1.0);
}

TEST(Qps, ErrorsNameTheLine) {
  EXPECT_EQ(error_of("NAME T\nROWS\n N OBJ\nCOLUMNS\n    X OBJ abc\nENDATA\n"), "test.qps:5: 'abc' is not a number");
  EXPECT_EQ(error_of("NAME T\nROWS\n N OBJ\nCOLUMNS\n    X NOPE 1\nENDATA\n"), "test.qps:5: unknown row 'NOPE'");
  EXPECT_EQ(error_of("NAME T\nROWS\n N OBJ\n"), "test.qps:3: missing ENDATA");
  EXPECT_EQ(error_of("NAME T\nWHAT\n"), "test.qps:2: unknown section 'WHAT'");
  EXPECT_NE(error_of("NAME T\nROWS\n N OBJ\nCOLUMNS\n    X OBJ 1\nBOUNDS\n UP BND X\nENDATA\n").find("test.qps:7:"),
            std::string::npos);
  try {
    read_qps_file(kData + "does-not-exist.qps");
    FAIL();
  } catch (const QpsError& e) {
    EXPECT_EQ(e.line(), 0);
  }
}

void expect_equal(const Problem& a, const Problem& b) {
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.r, b.r);
  EXPECT_EQ(a.l, b.l);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.xl, b.xl);
  EXPECT_EQ(a.xu, b.xu);
  EXPECT_EQ(Eigen::MatrixXd(a.P), Eigen::MatrixXd(b.P));
  EXPECT_EQ(Eigen::MatrixXd(a.A), Eigen::MatrixXd(b.A));
}

TEST(Qps, WriteThenReadGivesTheSameProblemBitForBit) {
  for (const char* name : {"HS21.qps", "HS35.qps", "QAFIRO.qps"}) {
    const Problem p = read_qps_file(kData + name);
    std::stringstream s;
    write_qps(s, p);
    expect_equal(parse(s.str()), p);
  }
  testing::SyntheticOptions o;
  o.bodies = 5;
  o.pairs = 6;
  const Problem synthetic = testing::make_position_update_qp(o).problem;
  std::stringstream s;
  write_qps(s, synthetic);
  expect_equal(parse(s.str()), synthetic);
}

TEST(Qps, TinyMarosMeszarosProblemsSolveWithBothBackends) {
  const struct {
    const char* file;
    double reference;
  } cases[] = {{"HS21.qps", -99.96}, {"HS35.qps", 0.111111111129}, {"QAFIRO.qps", -1.59078179389}};
  for (const auto& c : cases) {
    const Problem p = read_qps_file(kData + c.file);
    InteriorPointSolver oba;
    ClpSolver clp;
    for (Solver* solver : {static_cast<Solver*>(&oba), static_cast<Solver*>(&clp)}) {
      const Result r = solver->solve(p);
      EXPECT_EQ(r.status, Status::Optimal) << c.file << " " << solver->name();
      EXPECT_NEAR(r.objective, c.reference, 1e-6 * std::max(1.0, std::abs(c.reference))) << c.file << " " << solver->name();
    }
  }
}

}  // namespace
}  // namespace oba::qp
