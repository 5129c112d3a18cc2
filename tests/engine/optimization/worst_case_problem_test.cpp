// The worst-case NLP's derivatives against central finite differences, on the
// DLR model, for an axis torque and a load case, at random motions.

#include "engine/optimization/worst_case_problem.hpp"

#include <gtest/gtest.h>

#include <random>

#include "engine/kinematics/kinematics.hpp"
#include "engine/project/project.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using optimization_detail::WorstCaseProblem;

Model dlr() {
  return loadProject(test::sourceDir() / "projects" / "dlr_8dof.json").model;
}

// A motion well inside the limits: neutral plus small random control offsets.
std::vector<double> randomPoint(const WorstCaseProblem& problem, const MotorInputs& inputs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd control = inputs.neutralControlPoints();
  for (int m = 0; m < inputs.motorCount(); ++m)
    for (int c = 3; c < control.rows() - 3; ++c) control(c, m) += (m < 6 ? 0.05 : 0.8) * u(rng);
  std::vector<double> x(problem.variableCount());
  problem.variables(control, x.data());
  return x;
}

void expectGradientMatchesDifferences(WorstCaseProblem& problem, std::vector<double> x) {
  const int n = problem.variableCount();
  std::vector<double> grad(n);
  ASSERT_TRUE(problem.objectiveGradient(x.data(), grad.data()));
  double scale = 0.0;
  for (double g : grad) scale = std::max(scale, std::abs(g));
  ASSERT_GT(scale, 0.0);
  for (int v = 0; v < n; ++v) {
    const double h = 1e-6, x0 = x[v];
    double fp = 0.0, fm = 0.0;
    x[v] = x0 + h;
    ASSERT_TRUE(problem.objective(x.data(), fp));
    x[v] = x0 - h;
    ASSERT_TRUE(problem.objective(x.data(), fm));
    x[v] = x0;
    EXPECT_NEAR(grad[v], (fp - fm) / (2 * h), 1e-6 * scale + 1e-5 * std::abs(grad[v])) << "variable " << v;
  }
}

void expectJacobianMatchesDifferences(WorstCaseProblem& problem, std::vector<double> x) {
  const int n = problem.variableCount(), m = problem.constraintCount(), nnz = problem.jacobianNonZeros();
  std::vector<int> rows(nnz), cols(nnz);
  problem.jacobianStructure(rows.data(), cols.data());
  std::vector<double> values(nnz);
  ASSERT_TRUE(problem.constraintJacobian(x.data(), values.data()));
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(m, n);
  for (int k = 0; k < nnz; ++k) dense(rows[k], cols[k]) += values[k];
  std::vector<double> gp(m), gm(m);
  for (int v = 0; v < n; ++v) {
    const double h = 1e-6, x0 = x[v];
    x[v] = x0 + h;
    ASSERT_TRUE(problem.constraints(x.data(), gp.data()));
    x[v] = x0 - h;
    ASSERT_TRUE(problem.constraints(x.data(), gm.data()));
    x[v] = x0;
    for (int r = 0; r < m; ++r)
      ASSERT_NEAR(dense(r, v), (gp[r] - gm[r]) / (2 * h), 1e-6 + 1e-5 * std::abs(dense(r, v)))
          << "row " << r << " variable " << v;
  }
}

TEST(WorstCaseProblem, AxisTorqueGradientMatchesFiniteDifferences) {
  const Model model = dlr();
  const MotorInputs inputs = motorInputs(model, 10, 3.0);
  for (int axis : {0, 1}) {
    WorstCaseObjective objective;
    objective.axis = axis;
    WorstCaseProblem problem(model, inputs, objective, 1, 1.37, 1000.0, {0.5, 1.37, 2.2}, Vec3(0, 0, -9.81));
    EXPECT_EQ(problem.variableCount(), 8 * 4);
    expectGradientMatchesDifferences(problem, randomPoint(problem, inputs, 3 + axis));
  }
}

TEST(WorstCaseProblem, LoadCaseGradientMatchesFiniteDifferences) {
  const Model model = dlr();
  const MotorInputs inputs = motorInputs(model, 10, 3.0);
  for (int component = 0; component < 6; ++component) {
    WorstCaseObjective objective;
    objective.kind = WorstCaseObjective::Kind::Load;
    objective.load.cut_axis = component % 2;
    objective.load.frame = component % 3 - 1;
    objective.load.point = Vec3(0.3, -0.2, 0.5);
    objective.load.component = component;
    WorstCaseProblem problem(model, inputs, objective, -1, 1.81, 1000.0, {1.0}, Vec3(0, 0, -9.81));
    expectGradientMatchesDifferences(problem, randomPoint(problem, inputs, 11 + component));
  }
}

TEST(WorstCaseProblem, ConstraintJacobianMatchesFiniteDifferences) {
  const Model model = dlr();
  const MotorInputs inputs = motorInputs(model, 9, 2.0);
  WorstCaseProblem problem(model, inputs, WorstCaseObjective{}, 1, 1.0, 1.0, {0.3, 0.71, 1.0, 1.64}, Vec3(0, 0, -9.81));
  // Velocity hull and knot accelerations of 8 motors, 12 cone rows per sample.
  EXPECT_GT(problem.constraintCount(), 4 * 12);
  expectJacobianMatchesDifferences(problem, randomPoint(problem, inputs, 5));
}

TEST(WorstCaseProblem, NeutralMotionIsFeasibleAndAtRest) {
  const Model model = dlr();
  const MotorInputs inputs = motorInputs(model, 12, 5.0);
  WorstCaseProblem problem(model, inputs, WorstCaseObjective{}, 1, 2.5, 1.0, {1.0, 2.0}, Vec3(0, 0, -9.81));
  std::vector<double> x(problem.variableCount()), g(problem.constraintCount());
  problem.variables(inputs.neutralControlPoints(), x.data());
  ASSERT_TRUE(problem.constraints(x.data(), g.data()));
  EXPECT_EQ(problem.relativeViolation(g.data()), 0.0);
  // Axis 7 turns about the vertical: no torque at rest.
  EXPECT_NEAR(problem.value(x.data()), 0.0, 1e-9);
}

TEST(WorstCaseProblem, MotionLimitRowsAreTheIndependentlyEvaluatedPoseTwistAndCondition) {
  // One path instant: the example's motion limits add 6 range, 6 velocity, 6
  // acceleration rows and the condition row after the 12 cone rows. Their
  // values must equal the offset from home, the twist over its limit and the
  // inverse condition number that sampleMotion (forward kinematics, the
  // double-precision Jacobian) and analyzeJacobian give at that instant.
  const Model model = dlr();
  const Model plain = test::exampleWithMotionLimits(nullptr).model;
  const MotorInputs inputs = motorInputs(model, 9, 2.0);
  const double t = 0.71;
  WorstCaseProblem limited(model, inputs, WorstCaseObjective{}, 1, 1.0, 1.0, {t}, Vec3(0, 0, -9.81));
  WorstCaseProblem unlimited(plain, inputs, WorstCaseObjective{}, 1, 1.0, 1.0, {t}, Vec3(0, 0, -9.81));
  ASSERT_EQ(limited.constraintCount(), unlimited.constraintCount() + 19);
  const std::vector<double> x = randomPoint(limited, inputs, 9);
  std::vector<double> g(limited.constraintCount());
  ASSERT_TRUE(limited.constraints(x.data(), g.data()));
  const MotionSamples s =
      sampleMotion(model, inputs, limited.controlPoints(x.data()), WorstCaseObjective{}, {t}, Vec3(0, 0, -9.81));
  ASSERT_TRUE(s.failed_samples.empty());
  const int first = limited.constraintCount() - 19;
  const Pose offset = offsetFromHome(model, s.poses[0]);
  const MotionLimits& ml = model.motion_limits;
  for (int c = 0; c < 6; ++c) {
    EXPECT_NEAR(g[first + c], offset[c], 1e-9) << c;
    EXPECT_NEAR(g[first + 6 + c], s.twist(0, c) / ml.max_velocity[c], 1e-8) << c;
    EXPECT_NEAR(g[first + 12 + c], s.twist_dot(0, c) / ml.max_acceleration[c], 1e-7) << c;
  }
  EXPECT_NEAR(g[first + 18], 1.0 / analyzeJacobian(model, s.poses[0]).condition_number, 1e-9);
  EXPECT_GT(std::abs(s.twist(0, kYaw)), 1e-3);  // the instant moves: the rows are not trivially zero
  EXPECT_GT(std::abs(s.twist_dot(0, kZ)), 1e-2);
  expectJacobianMatchesDifferences(limited, x);
}

TEST(WorstCaseProblem, LegForceRowsAreTheInverseDynamicsForcesAndTheirDerating) {
  // With limit_leg_forces, each path instant gets 6 force rows f_i / max_force
  // and 6 force-speed rows f_i / max_force + q'_i / max_velocity after the
  // others. Their values must be the double-precision inverse dynamics'
  // actuator efforts (sampleMotion: legs' masses, the serial chain's
  // reaction) and the legs' rates at that instant; the derivatives (through
  // the pose rates and the axes' motion) must match finite differences.
  const Model model = dlr();
  const MotorInputs inputs = motorInputs(model, 9, 2.0);
  const double t = 0.71;
  const Vec3 g(0, 0, -9.81);
  WorstCaseProblem plain(model, inputs, WorstCaseObjective{}, 1, 1.0, 1.0, {t}, g);
  WorstCaseProblem limited(model, inputs, WorstCaseObjective{}, 1, 1.0, 1.0, {t}, g, true);
  ASSERT_EQ(limited.constraintCount(), plain.constraintCount() + 12);
  const std::vector<double> x = randomPoint(limited, inputs, 9);
  std::vector<double> gv(limited.constraintCount());
  ASSERT_TRUE(limited.constraints(x.data(), gv.data()));
  const MotionSamples s = sampleMotion(model, inputs, limited.controlPoints(x.data()), WorstCaseObjective{}, {t}, g);
  ASSERT_TRUE(s.failed_samples.empty());
  const int first = plain.constraintCount();
  for (int i = 0; i < 6; ++i) {
    const ActuatorLimits& a = model.actuator_limits[i];
    const double force = s.leg_forces(0, i) / a.max_force;
    EXPECT_NEAR(gv[first + i], force, 1e-9) << "leg " << i + 1;
    EXPECT_NEAR(gv[first + 6 + i], force + s.velocity(0, i) / a.max_velocity, 1e-9) << "leg " << i + 1;
  }
  EXPECT_GT(s.velocity.row(0).head(6).cwiseAbs().maxCoeff(), 1e-2);  // the derating term is not trivially zero
  expectJacobianMatchesDifferences(limited, x);
  // Axes 7 and 8 load the legs: all eight motors' free control points of the
  // instant's span are in each force row.
  int first_point = 0;
  double N[4], dN[4], ddN[4];
  inputs.spline.basis(t, first_point, N, dN, ddN);
  int free_points = 0;
  for (int j = 0; j < 4; ++j) {
    const int k = first_point + j;
    free_points += k >= CubicBSpline::kRestControlPoints &&
                   k < inputs.spline.controlPointCount() - CubicBSpline::kRestControlPoints;
  }
  ASSERT_GT(free_points, 0);
  EXPECT_EQ(limited.jacobianNonZeros() - plain.jacobianNonZeros(), 12 * 8 * free_points);
}

}  // namespace
}  // namespace stewart
