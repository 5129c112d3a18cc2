// Worst-case optimisation on the DLR 8-DOF model: the hand-derivable optimum
// of a single axis, the full problem against the static estimate, an
// independent re-evaluation at ten times the sampling, and Ipopt's own
// derivative checker.

#include "engine/optimization/worst_case.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "engine/core/error.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/project/project.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

Model dlr() {
  return loadProject(test::sourceDir() / "projects" / "dlr_8dof.json").model;
}

WorstCaseObjective axisObjective(int axis) {
  WorstCaseObjective o;
  o.axis = axis;
  return o;
}

TEST(MotorInputs, EightMotorsWithTheModelsLimitsStartingAtNeutral) {
  const Model model = dlr();
  const MotorInputs inputs = motorInputs(model, 30, 5.0);
  ASSERT_EQ(inputs.motorCount(), 8);
  EXPECT_EQ(inputs.motors[0].id, "leg1");
  EXPECT_EQ(inputs.motors[6].id, "axis7");
  EXPECT_EQ(inputs.motors[7].id, "axis8");
  EXPECT_NEAR(inputs.motors[6].max_velocity, 230.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(inputs.motors[7].max_acceleration, 130.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_FALSE(inputs.motors[6].bounded);
  EXPECT_TRUE(inputs.motors[0].bounded);
  Eigen::VectorXd q, qd, qdd;
  inputs.sample(inputs.neutralControlPoints(), 1.7, q, qd, qdd);
  EXPECT_GT(q[0], 1.75);
  EXPECT_LT(q[0], 2.45);
  EXPECT_LT(qd.norm(), 1e-12);  // basis derivatives sum to zero up to rounding
  EXPECT_LT(qdd.norm(), 1e-12);
}

TEST(MotorInputs, RejectsTooFewControlPointsAndModelsWithoutAxes) {
  const Model model = dlr();
  EXPECT_NE(test::errorOf([&] { motorInputs(model, 6, 5.0); }).find("at least 7"), std::string::npos);
  Model no_axes = model;
  no_axes.serial_axes.clear();
  EXPECT_NE(test::errorOf([&] { motorInputs(no_axes, 30, 5.0); }).find("serial axes"), std::string::npos);
}

TEST(StaticEstimate, AlphaTimesInertiaPlusGravityLoad) {
  const Model model = dlr();
  const StaticEstimate e7 = staticEstimate(model, axisObjective(0), Vec3(0, 0, -9.81));
  const SerialAxis& a7 = model.serial_axes[0];
  const SerialAxis& a8 = model.serial_axes[1];
  // About axis 7 (vertical): turntable 300, axis-8 body (its z horizontal
  // along the base x) and the cabin about the vertical at their offsets, and
  // the reflected drive inertia.
  EXPECT_GT(e7.inertia, a7.moving.inertia(2, 2) + a7.reflectedInertia());
  EXPECT_NEAR(e7.load, 0.0, 1e-9);  // a vertical axis carries no gravity torque
  EXPECT_NEAR(e7.value, e7.alpha * e7.inertia, 1e-9);
  const StaticEstimate e8 = staticEstimate(model, axisObjective(1), Vec3(0, 0, -9.81));
  // Cabin com 0.1 m off the roll axis: M_L = 500 kg g 0.1 m.
  EXPECT_NEAR(e8.load, 500.0 * 9.81 * 0.1, 1e-6);
  const double cabin_about_axis = model.cabin.inertia(2, 2) + model.cabin.mass * 0.1 * 0.1;
  EXPECT_NEAR(e8.inertia, cabin_about_axis + a8.moving.inertia(2, 2) + a8.reflectedInertia(), 1e-9);
}

// Axis 8 alone, the hexapod held: the torque is I theta'' + gravity, so the
// worst case is alpha_max I + M_L (the cabin's com horizontal while the axis
// accelerates at its limit).
TEST(WorstCase, SingleAxisFindsAlphaMaxTimesInertiaPlusLoad) {
  const Model model = dlr();
  WorstCaseOptions o;
  o.control_points = 30;
  o.t_end = 8.0;
  o.move_hexapod = false;
  o.move_axes = {false, true};
  // A start near the neutral motion can stop at a local optimum near the hanging position
  // (alpha I plus little gravity); the larger random starts reach the cabin's com
  // horizontal.
  o.starts = 4;
  const WorstCaseResult r = solveWorstCase(model, axisObjective(1), o);
  ASSERT_TRUE(r.ok) << r.message;
  const double expected = r.static_estimate.value;
  ASSERT_EQ(r.signs.size(), 2u);
  const WorstCaseRun& up = r.runs[r.signs[0].best_run];
  const WorstCaseRun& down = r.runs[r.signs[1].best_run];
  EXPECT_NEAR(up.peak_value, expected, 0.005 * expected) << r.message;
  EXPECT_NEAR(down.peak_value, -expected, 0.005 * expected) << r.message;
  EXPECT_LE(up.limits.max_relative_violation, 1e-6) << up.limits.worst;
  // At the peak the axis is at its acceleration limit.
  bool acceleration_at_peak = false;
  for (const ActiveLimit& a : up.limits.active)
    acceleration_at_peak = acceleration_at_peak || (a.motor == "axis8" && a.limit == "acceleration" && a.at_peak);
  EXPECT_TRUE(acceleration_at_peak);
}

// Axis 7 alone (vertical, no gravity torque): alpha_max I from the neutral
// start, for both signs.
TEST(WorstCase, SingleVerticalAxisFindsAlphaMaxTimesInertia) {
  const Model model = dlr();
  WorstCaseOptions o;
  o.control_points = 12;
  o.t_end = 3.0;
  o.move_hexapod = false;
  o.move_axes = {true, false};
  const WorstCaseResult r = solveWorstCase(model, axisObjective(0), o);
  ASSERT_TRUE(r.ok) << r.message;
  const double expected = r.static_estimate.alpha * r.static_estimate.inertia;
  EXPECT_NEAR(r.runs[r.signs[0].best_run].peak_value, expected, 1e-4 * expected) << r.message;
  EXPECT_NEAR(r.runs[r.signs[1].best_run].peak_value, -expected, 1e-4 * expected) << r.message;
}

// The solves in worker processes give the runs of the solves one after
// another, bit for bit: the same control points, values, statistics and
// iterate history, in the same order, and the same best motion.
void expectSameRuns(const std::vector<WorstCaseRun>& here, const std::vector<WorstCaseRun>& spread) {
  ASSERT_EQ(spread.size(), here.size());
  for (std::size_t r = 0; r < here.size(); ++r) {
    const WorstCaseRun &a = here[r], &b = spread[r];
    EXPECT_EQ(a.start, b.start);
    EXPECT_EQ(a.sign, b.sign);
    EXPECT_EQ(a.control, b.control) << r;
    EXPECT_EQ(a.peak_value, b.peak_value);
    EXPECT_EQ(a.peak_time_s, b.peak_time_s);
    EXPECT_EQ(a.optimiser_value, b.optimiser_value);
    EXPECT_EQ(a.solve.status, b.solve.status);
    EXPECT_EQ(a.solve.iterations, b.solve.iterations);
    EXPECT_EQ(a.feasible, b.feasible);
    EXPECT_EQ(a.limits.worst, b.limits.worst);
    EXPECT_EQ(a.limits.active.size(), b.limits.active.size());
    ASSERT_EQ(a.history.size(), b.history.size());
    for (std::size_t i = 0; i < a.history.size(); ++i) EXPECT_EQ(a.history[i].objective, b.history[i].objective);
  }
}

TEST(WorstCase, WorkerProcessesGiveTheSameRunsAsOneProcess) {
  const Model model = dlr();
  for (int screening : {0, 3}) {
    SCOPED_TRACE(screening);
    WorstCaseOptions o;
    o.control_points = 10;
    o.t_end = 3.0;
    o.starts = 2;
    o.max_iterations = 40;
    o.screening_starts = screening;
    o.screening_iterations = 5;
    o.workers = 1;
    const WorstCaseResult here = solveWorstCase(model, axisObjective(0), o);
    o.workers = 3;
    std::vector<double> progress;
    const WorstCaseResult spread = solveWorstCase(model, axisObjective(0), o, [&](double f) { progress.push_back(f); });
    ASSERT_EQ(here.runs.size(), 4u);
    EXPECT_EQ(here.screening.size(), 2u * screening);
    expectSameRuns(here.runs, spread.runs);
    expectSameRuns(here.screening, spread.screening);
    for (std::size_t s = 0; s < here.signs.size(); ++s) {
      EXPECT_EQ(here.signs[s].best_run, spread.signs[s].best_run);
      EXPECT_EQ(here.signs[s].motion.value, spread.signs[s].motion.value);
    }
    EXPECT_EQ(here.message, spread.message);
    ASSERT_FALSE(progress.empty());
    EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
    EXPECT_EQ(progress.back(), 1.0);
  }
}

// Screening: every starting motion solved for a few iterations, and the
// ones that got furthest (largest value at their t*, per sign) go on to a
// full solve from where they stopped.
TEST(WorstCase, ScreeningContinuesTheStartsThatGotFurthest) {
  const Model model = dlr();
  WorstCaseOptions o;
  o.control_points = 10;
  o.t_end = 3.0;
  o.starts = 2;
  o.screening_starts = 5;
  o.screening_iterations = 4;
  const WorstCaseResult r = solveWorstCase(model, axisObjective(1), o);
  ASSERT_EQ(r.screening.size(), 10u);
  ASSERT_EQ(r.runs.size(), 4u);
  for (const WorstCaseRun& screen : r.screening) EXPECT_LE(screen.solve.iterations, 4);
  for (int sign : {1, -1}) {
    std::vector<std::pair<double, int>> reached;  // sign * value, start
    for (const WorstCaseRun& screen : r.screening)
      if (screen.sign == sign) reached.push_back({sign * screen.optimiser_value, screen.start});
    std::sort(reached.rbegin(), reached.rend());
    std::vector<int> continued;
    for (const WorstCaseRun& run : r.runs)
      if (run.sign == sign) continued.push_back(run.start);
    EXPECT_EQ(continued, (std::vector<int>{reached[0].second, reached[1].second})) << "sign " << sign;
  }
  // The full solves go on past the screening's iteration cap, from its motion.
  EXPECT_GT(r.runs[0].solve.iterations, 4);
  EXPECT_TRUE(r.ok) << r.message;
  o.screening_starts = 1;
  EXPECT_NE(test::errorOf([&] { solveWorstCase(model, axisObjective(1), o); }).find("at least starts (2)"),
            std::string::npos);
}

// The instants t* of the starts: knots in [0.25, 0.75] t_end, spread by the
// turned van der Corput sequence (no two of the first four in one quarter of the
// window), and another set for another seed.
TEST(WorstCase, StartInstantsCoverTheWindowEvenly) {
  const Model model = dlr();
  WorstCaseOptions o;
  o.control_points = 30;
  o.t_end = 5.0;
  o.starts = 4;
  o.screening_starts = 4;
  o.screening_iterations = 1;
  o.signs = {1};
  std::vector<double> first;
  for (std::uint64_t seed : {1u, 2u}) {
    o.seed = seed;
    const WorstCaseResult r = solveWorstCase(model, axisObjective(0), o);
    std::vector<int> quarter_count(4, 0);
    std::vector<double> instants;
    for (const WorstCaseRun& screen : r.screening) {
      const double u = (screen.peak_instant_s / o.t_end - 0.25) / 0.5;
      EXPECT_GE(u, -0.05);
      EXPECT_LE(u, 1.05);
      quarter_count[std::clamp(static_cast<int>(u * 4), 0, 3)] += 1;
      instants.push_back(screen.peak_instant_s);
    }
    EXPECT_EQ(quarter_count, (std::vector<int>{1, 1, 1, 1})) << "seed " << seed;
    if (seed == 1)
      first = instants;
    else
      EXPECT_NE(instants, first);
  }
}

// The whole platform: the hexapod's motion raises the worst case well above
// alpha I + M_L (paper 000, Figure 2); the optimiser's peak is reproduced
// by the independent inverse dynamics on a grid ten times as fine, where
// every limit holds.
TEST(WorstCase, HexapodMotionRaisesAxis7TorqueAboveTheStaticEstimate) {
  const Model model = dlr();
  WorstCaseOptions o;
  o.control_points = 14;
  o.t_end = 5.0;
  o.signs = {1};
  const WorstCaseResult r = solveWorstCase(model, axisObjective(0), o);
  ASSERT_TRUE(r.ok) << r.message;
  const WorstCaseRun& run = r.runs[r.signs[0].best_run];
  EXPECT_GT(run.peak_value, 1.5 * r.static_estimate.value) << r.message;
  EXPECT_NEAR(run.peak_value, run.optimiser_value, 0.01 * std::abs(run.optimiser_value));
  EXPECT_NEAR(run.peak_time_s, run.peak_instant_s, 0.05);
  const MotorInputs inputs = motorInputs(model, o.control_points, o.t_end);
  const int intervals = inputs.spline.spanCount() * o.constraint_samples_per_span * 10;
  std::vector<double> fine;
  for (int k = 0; k <= intervals; ++k) fine.push_back(o.t_end * k / intervals);
  const MotionSamples check = sampleMotion(model, inputs, run.control, axisObjective(0), fine, o.gravity);
  ASSERT_TRUE(check.failed_samples.empty());
  const double peak = *std::max_element(check.value.begin(), check.value.end());
  EXPECT_NEAR(peak, run.optimiser_value, 0.01 * run.optimiser_value);
  const LimitCheck limits = checkLimits(model, inputs, check, 1e-6, run.peak_time_s);
  EXPECT_LE(limits.max_relative_violation, 1e-6) << limits.worst;
  // Motion starts and ends at neutral at rest.
  const Eigen::MatrixXd neutral = inputs.neutralControlPoints();
  Eigen::VectorXd q, qd, qdd;
  for (double t : {0.0, o.t_end}) {
    inputs.sample(run.control, t, q, qd, qdd);
    for (int m = 0; m < 8; ++m) {
      EXPECT_NEAR(q[m], neutral(0, m), 1e-12);
      EXPECT_NEAR(qd[m], 0.0, 1e-9);
      EXPECT_NEAR(qdd[m], 0.0, 1e-9);
    }
  }
  EXPECT_GT(run.solve.iterations, 0);
  EXPECT_GT(run.solve.objective_evaluations, 0);
  EXPECT_FALSE(run.history.empty());
}

// Every verification-grid value of the motion limits, evaluated without the
// optimiser: the pose from forward kinematics, the twist from the actuator
// Jacobian (sampleMotion), the condition number from analyzeJacobian; and the
// largest condition number seen.
double expectWithinMotionLimits(const Model& model, const MotionSamples& s) {
  const MotionLimits& ml = model.motion_limits;
  double worst_condition = 0.0;
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    const Pose offset = offsetFromHome(model, s.poses[k]);
    for (int c = 0; c < 6; ++c) {
      EXPECT_GE(offset[c], ml.min[c] - 1e-6) << c << " at " << s.time[k];
      EXPECT_LE(offset[c], ml.max[c] + 1e-6) << c << " at " << s.time[k];
      if (ml.max_velocity[c] > 0.0) {
        EXPECT_LE(std::abs(s.twist(k, c)), ml.max_velocity[c] * (1 + 1e-5)) << c;
      }
      if (ml.max_acceleration[c] > 0.0) {
        EXPECT_LE(std::abs(s.twist_dot(k, c)), ml.max_acceleration[c] * (1 + 1e-5)) << c << " at " << s.time[k];
      }
    }
    worst_condition = std::max(worst_condition, analyzeJacobian(model, s.poses[k]).condition_number);
  }
  if (ml.max_condition_number > 0.0) {
    EXPECT_LE(worst_condition, ml.max_condition_number * (1 + 1e-5));
  }
  return worst_condition;
}

// The done-when of the sizing issue: on the example (N = 30, 5 s, as paper
// 000), the axis-7 worst case stays inside the Cartesian envelope and the
// condition bound on the whole verification grid, and the envelope binds:
// the same solve without it finds more.
TEST(WorstCase, TheExamplesAxis7WorstCaseStaysInsideTheMotionLimits) {
  const Model model = dlr();
  ASSERT_TRUE(model.motion_limits.any());
  WorstCaseOptions o;
  o.signs = {1};
  const WorstCaseResult r = solveWorstCase(model, axisObjective(0), o);
  ASSERT_TRUE(r.ok) << r.message;
  expectWithinMotionLimits(model, r.signs[0].motion);
  const WorstCaseRun& run = r.runs[r.signs[0].best_run];
  bool envelope_active = false;
  for (const ActiveLimit& a : run.limits.active)
    envelope_active = envelope_active || (a.motor == "platform" && a.at_peak);
  EXPECT_TRUE(envelope_active) << "no motion limit is active at the peak";
  const WorstCaseResult free = solveWorstCase(test::exampleWithMotionLimits(nullptr).model, axisObjective(0), o);
  ASSERT_TRUE(free.ok) << free.message;
  EXPECT_GT(free.runs[free.signs[0].best_run].peak_value, 1.05 * run.peak_value) << free.message << " / " << r.message;
}

// The steep geometry's axis-7 worst case (35 kN m) sits near a yaw/heave
// singularity (condition 7.7 at the peak); a condition bound of 4.5 holds the
// motion off it: the bound holds on the grid, binds at the peak, and the
// torque falls.
TEST(WorstCase, AConditionBoundHoldsTheWorstCaseOffAYawSingularity) {
  Project steep = test::steepHexapodExample();
  WorstCaseOptions o;
  o.signs = {1};
  o.limit_leg_forces = false;  // they hold it off the singularity too; the condition bound alone here
  const WorstCaseResult free = solveWorstCase(steep.model, axisObjective(0), o);
  ASSERT_TRUE(free.ok) << free.message;
  const MotionSamples& unbounded = free.signs[0].motion;
  EXPECT_GT(expectWithinMotionLimits(steep.model, unbounded), 6.0);
  steep.model.motion_limits.max_condition_number = 4.5;
  const WorstCaseResult held = solveWorstCase(steep.model, axisObjective(0), o);
  ASSERT_TRUE(held.ok) << held.message;
  const double worst = expectWithinMotionLimits(steep.model, held.signs[0].motion);
  EXPECT_GT(worst, 4.5 * (1 - 1e-3));  // the bound is reached
  const WorstCaseRun& run = held.runs[held.signs[0].best_run];
  EXPECT_LT(run.peak_value, 0.8 * free.runs[free.signs[0].best_run].peak_value) << held.message;
  EXPECT_GT(run.peak_value, 2.0 * held.static_estimate.value);
}

// Cone limits checked at one instant per span are exceeded in between; the
// verification finds those instants, adds them, and the re-solve holds every
// limit on the fine grid.
TEST(WorstCase, ConeViolationsBetweenSamplesAreRefinedAway) {
  // Joint cones of 3 deg about the home leg directions bind every motion.
  Model model = dlr();
  model.joint_limits.lower_cone_max = model.joint_limits.upper_cone_max = 3.0 * std::numbers::pi / 180.0;
  WorstCaseOptions o;
  o.control_points = 14;
  o.t_end = 5.0;
  o.signs = {1};
  o.constraint_samples_per_span = 1;
  o.peak_times = {30.0 / 11.0};  // the knot nearest the middle
  const WorstCaseResult r = solveWorstCase(model, axisObjective(0), o);
  ASSERT_TRUE(r.ok) << r.message << " " << r.runs.front().limits.worst << " refinements " << r.runs.front().refinements;
  const WorstCaseRun& run = r.runs.front();
  EXPECT_GE(run.refinements, 1);
  EXPECT_GT(run.constraint_samples, 11 - 1);
  EXPECT_LE(run.limits.max_relative_violation, 1e-6) << run.limits.worst;
}

// Stopped after three iterations: not converged, the job must fail, but the
// best feasible point evaluated is returned and labelled as such.
TEST(WorstCase, UnconvergedSolveReturnsTheBestFeasibleIterate) {
  const Model model = dlr();
  WorstCaseOptions o;
  o.control_points = 12;
  o.t_end = 3.0;
  o.signs = {1};
  o.max_iterations = 3;
  const WorstCaseResult r = solveWorstCase(model, axisObjective(0), o);
  EXPECT_FALSE(r.ok);
  const WorstCaseRun& run = r.runs.front();
  EXPECT_EQ(run.solve.status, "MAXITER_EXCEEDED");
  EXPECT_FALSE(run.ok());
  EXPECT_TRUE(run.feasible);
  EXPECT_TRUE(run.best_iterate);
  EXPECT_EQ(r.signs[0].best_run, 0);
  EXPECT_EQ(r.signs[0].converged_runs, 0);
  EXPECT_LE(run.limits.max_relative_violation, 1e-6);
  EXPECT_NE(r.message.find("best feasible iterate; Ipopt MAXITER_EXCEEDED"), std::string::npos) << r.message;
}

// The axial turntable-bearing load on the example's earlier, steeper
// hexapod with N = 12 and seed 3, paper 000's problem (legs' forces not
// bounded): start 1 converges (32 iterations, 15.3 kN) and start 2 needs
// 269 (19.3 kN).
struct AxialLoad {
  Project project = test::steepHexapodExample();
  WorstCaseObjective objective =
      parseWorstCaseObjective(project.model, project.load_cases, "load:turntable_bearing_axial", "test");
  WorstCaseOptions options() const {
    WorstCaseOptions o;
    o.control_points = 12;
    o.t_end = 5.0;
    o.starts = 2;
    o.signs = {1};
    o.seed = 3;
    o.limit_leg_forces = false;
    return o;
  }
};

// A start cut short by the iteration limit has found a larger load than
// the start that converged: its feasible motion (verified on the grid) is
// the one reported, labelled, because reporting the converged start's
// smaller value would understate the load case.
TEST(WorstCase, ALargerFeasibleMotionOfAnUnconvergedStartIsReported) {
  const AxialLoad axial;
  WorstCaseOptions o = axial.options();
  o.max_iterations = 60;
  o.stall_iterations = 0;
  const WorstCaseResult r = solveWorstCase(axial.project.model, axial.objective, o);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_TRUE(r.runs[0].ok()) << r.runs[0].solve.status;
  EXPECT_EQ(r.runs[1].solve.status, "MAXITER_EXCEEDED");
  ASSERT_TRUE(r.runs[1].feasible);
  EXPECT_LE(r.runs[1].limits.max_relative_violation, 1e-6) << r.runs[1].limits.worst;
  ASSERT_GT(r.runs[1].peak_value, r.runs[0].peak_value * 1.05);
  EXPECT_EQ(r.signs[0].best_run, 1);
  EXPECT_EQ(r.signs[0].converged_runs, 1);
  EXPECT_TRUE(r.ok);  // a start converged; the best is the larger verified motion
  EXPECT_NE(r.message.find("best feasible iterate; Ipopt MAXITER_EXCEEDED"), std::string::npos) << r.message;
}

// The stall stop: start 2, stopped once its best feasible value has gained
// under 0.1 % over 10 iterations, reports that value (its verified peak), a
// step away from the converged 19.3 kN, in fewer iterations.
TEST(WorstCase, AStalledSolveReportsItsSettledBestFeasibleValue) {
  const AxialLoad axial;
  WorstCaseOptions o = axial.options();
  o.stall_iterations = 0;
  const WorstCaseResult full = solveWorstCase(axial.project.model, axial.objective, o);
  ASSERT_EQ(full.runs[1].solve.status, "SUCCESS");
  o.stall_iterations = 10;
  o.stall_tolerance = 1e-3;
  const WorstCaseResult stalled = solveWorstCase(axial.project.model, axial.objective, o);
  const WorstCaseRun& run = stalled.runs[1];
  EXPECT_EQ(run.solve.status, "STALLED");
  EXPECT_TRUE(run.ok());
  EXPECT_LT(run.solve.iterations, full.runs[1].solve.iterations);
  EXPECT_LE(run.limits.max_relative_violation, 1e-6) << run.limits.worst;
  const double converged = full.runs[1].peak_value;
  EXPECT_LE(run.peak_value, converged * (1.0 + 1e-6));
  EXPECT_GT(run.peak_value, converged * (1.0 - 1e-2)) << run.peak_value << " N against " << converged << " N";
  // What is reported is the run's own best feasible point, re-verified.
  EXPECT_EQ(stalled.signs[0].best_run, 1);
  EXPECT_DOUBLE_EQ(stalled.runs[stalled.signs[0].best_run].peak_value, run.peak_value);
}

// Ipopt's options come from the project and the CLI only: an ipopt.opt in
// the working folder (Ipopt reads one by default) changes nothing.
TEST(WorstCase, AnIpoptOptFileInTheWorkingFolderChangesNothing) {
  const AxialLoad axial;
  WorstCaseOptions o = axial.options();
  o.starts = 1;
  const WorstCaseResult clean = solveWorstCase(axial.project.model, axial.objective, o);
  test::TempDir dir;
  std::ofstream(dir.path() / "ipopt.opt") << "max_iter 1\nlinear_solver ma27\n";
  const std::filesystem::path previous = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  const WorstCaseResult stray = solveWorstCase(axial.project.model, axial.objective, o);
  std::filesystem::current_path(previous);
  EXPECT_EQ(stray.runs[0].solve.status, clean.runs[0].solve.status);
  EXPECT_EQ(stray.runs[0].solve.iterations, clean.runs[0].solve.iterations);
  EXPECT_DOUBLE_EQ(stray.runs[0].peak_value, clean.runs[0].peak_value);
}

TEST(WorstCase, CancelStopsBeforeTheNextSolve) {
  const Model model = dlr();
  WorstCaseOptions o;
  o.control_points = 12;
  o.t_end = 3.0;
  o.starts = 3;
  std::atomic<bool> cancel{false};
  const WorstCaseResult r = solveWorstCase(
      model, axisObjective(0), o, [&](double f) { cancel = cancel || f > 0.0; }, &cancel);
  EXPECT_FALSE(r.ok);
  EXPECT_LT(r.runs.size(), 6u);
  EXPECT_EQ(r.message.rfind("cancelled", 0), 0u) << r.message;
}

TEST(WorstCase, IpoptDerivativeCheckerFindsNoErrors) {
  const Model model = dlr();
  test::TempDir dir;
  for (const char* which : {"axis", "load"}) {
    WorstCaseObjective objective = axisObjective(0);
    if (std::string(which) == "load") {
      objective.kind = WorstCaseObjective::Kind::Load;
      objective.load.name = "tilt";
      objective.load.cut_axis = 1;
      objective.load.frame = 1;
      objective.load.point = Vec3(0.0, 0.0, 0.4);
      objective.load.component = 4;
    }
    WorstCaseOptions o;
    o.control_points = 9;
    o.t_end = 3.0;
    o.starts = 2;  // the second start is a random motion
    o.signs = {1};
    o.max_iterations = 2;
    o.derivative_test = true;
    o.ipopt_log = dir.path() / (std::string(which) + "_ipopt.log");
    solveWorstCase(model, objective, o);
    std::ifstream in(o.ipopt_log);
    std::stringstream log;
    log << in.rdbuf();
    const std::string text = log.str();
    EXPECT_NE(text.find("Starting derivative checker for first derivatives."), std::string::npos) << which;
    EXPECT_NE(text.find("No errors detected by derivative checker."), std::string::npos) << which << "\n" << text;
    EXPECT_EQ(text.find("Derivative checker detected"), std::string::npos) << which << "\n" << text;
  }
}

TEST(WorstCase, BadOptionsAreInputErrors) {
  const Model model = dlr();
  WorstCaseOptions o;
  o.t_end = 0.0;
  EXPECT_NE(test::errorOf([&] { solveWorstCase(model, axisObjective(0), o); }).find("t_end 0 s"), std::string::npos);
  o = {};
  o.peak_times = {7.0};
  EXPECT_NE(test::errorOf([&] { solveWorstCase(model, axisObjective(0), o); }).find("peak time 7 s"),
            std::string::npos);
  o = {};
  o.move_hexapod = false;
  o.move_axes = {false, false};
  EXPECT_NE(test::errorOf([&] { solveWorstCase(model, axisObjective(0), o); }).find("no motor moves"),
            std::string::npos);
  EXPECT_NE(test::errorOf([&] { solveWorstCase(model, axisObjective(2), {}); }).find("axis9"), std::string::npos);
}

TEST(WorstCase, ObjectiveNames) {
  const Model model = dlr();
  LoadCase load;
  load.name = "flange";
  EXPECT_EQ(parseWorstCaseObjective(model, {load}, "axis8", "--objective").axis, 1);
  const WorstCaseObjective o = parseWorstCaseObjective(model, {load}, "load:flange", "--objective");
  EXPECT_EQ(o.kind, WorstCaseObjective::Kind::Load);
  EXPECT_EQ(o.label(), "load:flange");
  EXPECT_NE(test::errorOf([&] { parseWorstCaseObjective(model, {load}, "load:x", "--objective"); }).find("flange"),
            std::string::npos);
  EXPECT_NE(test::errorOf([&] {
              parseWorstCaseObjective(model, {}, "axis9", "/jobs/3/objective");
            }).find("/jobs/3/objective: \"axis9\" is not an objective, expected axis7, axis8, or load:NAME"),
            std::string::npos);
}

}  // namespace
}  // namespace stewart
