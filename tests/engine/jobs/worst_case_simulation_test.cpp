// Issue 16 part 6: a worst-case motion followed in the Bullet simulation with
// all eight motors. With actuators strong enough to follow it, the axis
// torque the simulated drive delivers equals the optimiser's inverse dynamics
// (an independent multibody integration against the Newton-Euler of the
// serial chain) within 2 %. On the example's 20 kN actuators, whose force is
// also derated to zero at their 0.6 m/s limit, paper 000's worst case (legs'
// forces not bounded) saturates the legs and cannot be delivered; the worst
// case with the legs' forces bounded (limit_leg_forces) is delivered.

#include "engine/jobs/worst_case_simulation.hpp"

#include <gtest/gtest.h>

#include "engine/core/error.hpp"
#include "engine/jobs/optimize_report.hpp"
#include "engine/project/project.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

struct Solved {
  Model model;
  WorstCaseObjective objective;
  WorstCaseOptions options;
  WorstCaseResult result;
};

Solved solveAxis(Model model, int axis, double t_end, bool limit_leg_forces = true) {
  Solved s{std::move(model), {}, {}, {}};
  s.objective.axis = axis;
  s.options.control_points = 30;
  s.options.t_end = t_end;
  s.options.signs = {1};
  s.options.limit_leg_forces = limit_leg_forces;
  s.result = solveWorstCase(s.model, s.objective, s.options);
  return s;
}

WorstCaseSimulation simulateBest(const Solved& s) {
  const MotorInputs inputs = motorInputs(s.model, s.options.control_points, s.options.t_end);
  const WorstCaseRun& best = s.result.runs.at(s.result.signs.at(0).best_run);
  return simulateWorstCaseMotion(s.model, inputs, s.objective, best.control, 1, s.options.gravity);
}

Model exampleModel() {
  return loadProject(test::exampleProject("dlr_8dof.json")).model;
}

TEST(WorstCaseSimulation, DeliveredAxisTorquesMatchTheInverseDynamicsWhenTheLegsCanFollow) {
  Model strong = exampleModel();
  for (ActuatorLimits& limits : strong.actuator_limits) limits.max_force = 0.0;  // the legs can follow any motion
  for (const auto& [axis, t_end] : {std::pair{0, 5.0}, std::pair{1, 3.0}}) {
    SCOPED_TRACE(axis);
    const Solved s = solveAxis(strong, axis, t_end);
    ASSERT_TRUE(s.result.ok) << s.result.message;
    const WorstCaseSimulation sim = simulateBest(s);
    ASSERT_TRUE(sim.completed()) << sim.simulation.message;
    EXPECT_EQ(sim.saturated_samples, 0);
    EXPECT_LT(sim.max_leg_error, 2e-4);  // m: the hexapod follows the motion
    EXPECT_LT(sim.max_axis_error_rad, 5e-4);
    // The peak within 2 %, the whole motion within 1 % RMS (of the peak) and
    // every sample within 5 % (the PID's answer to a jerk step at a knot):
    // the drive's reflected inertia answers the acceleration relative to the
    // parent, as in the inverse dynamics (as inertia of the axis body alone
    // it took 3.3 % more at the example's axis-7 peak, where the platform
    // yaws at 400 deg/s^2).
    EXPECT_LE(std::abs(sim.peak_difference), 0.02) << sim.delivered_peak << " N m against " << sim.id_peak;
    EXPECT_LE(sim.rms_difference, 0.01);
    EXPECT_LE(sim.largest_difference, 0.05) << "at " << sim.largest_difference_time << " s";
    EXPECT_NEAR(sim.id_peak_time, sim.delivered_peak_time, 0.01);
    // The legs' forces two ways: the largest the simulated controllers
    // commanded, and the optimiser's inverse dynamics with the legs' masses.
    const PeakLegForce needed = peakLegForce(s.result.signs[0].motion);
    ASSERT_GE(needed.leg, 0);
    EXPECT_NEAR(sim.max_leg_command, std::abs(needed.force), 0.02 * std::abs(needed.force));
  }
}

TEST(WorstCaseSimulation, TheExamplesActuatorsDeliverTheAxis8WorstCaseOnlyWithTheLegForcesBounded) {
  const Model model = exampleModel();
  const Solved paper = solveAxis(model, 1, 3.0, false);
  ASSERT_TRUE(paper.result.ok) << paper.result.message;
  const WorstCaseSimulation beyond = simulateBest(paper);
  ASSERT_TRUE(beyond.completed()) << beyond.simulation.message;
  EXPECT_GT(beyond.saturated_samples, 100);  // of 3001: the legs reach their (speed-derated) 20 kN
  EXPECT_GT(beyond.max_leg_error, 0.01);     // m
  // Saturated legs do not follow the motion: the axis torque departs from
  // the inverse dynamics' by a tenth of the peak or more somewhere.
  EXPECT_GT(beyond.largest_difference, 0.1) << "at " << beyond.largest_difference_time << " s";
  // One start asks a leg for 21.7 kN of its 20 kN (the example job's 3 screened: 30.2 kN).
  EXPECT_GT(std::abs(peakLegForce(paper.result.signs[0].motion).force), 1.05 * model.actuator_limits[0].max_force);

  const Solved bounded = solveAxis(model, 1, 3.0);
  ASSERT_TRUE(bounded.result.ok) << bounded.result.message;
  const WorstCaseRun& run = bounded.result.runs[bounded.result.signs[0].best_run];
  EXPECT_LE(run.limits.max_relative_violation, 1e-6) << run.limits.worst;
  EXPECT_LE(std::abs(peakLegForce(bounded.result.signs[0].motion).force),
            model.actuator_limits[0].max_force * (1 + 1e-6));
  const WorstCaseSimulation delivered = simulateBest(bounded);
  ASSERT_TRUE(delivered.completed()) << delivered.simulation.message;
  EXPECT_LE(std::abs(delivered.peak_difference), 0.02)
      << delivered.delivered_peak << " N m against " << delivered.id_peak;
  EXPECT_LT(delivered.max_leg_error, 1e-3);  // m
  // A leg at its limit has no headroom for the PID's corrections: a few steps
  // saturate (the example's job: 16 of 3001), not a tenth of the motion.
  EXPECT_LT(delivered.saturated_samples, 100);
  EXPECT_LT(run.peak_value, paper.result.runs[paper.result.signs[0].best_run].peak_value);
}

TEST(WorstCaseSimulation, ALoadCaseObjectiveIsRefused) {
  const Model model = exampleModel();
  const MotorInputs inputs = motorInputs(model, 10, 3.0);
  WorstCaseObjective load;
  load.kind = WorstCaseObjective::Kind::Load;
  EXPECT_THROW(simulateWorstCaseMotion(model, inputs, load, inputs.neutralControlPoints(), 1, Vec3(0, 0, -9.81)),
               InputError);
}

}  // namespace
}  // namespace stewart
