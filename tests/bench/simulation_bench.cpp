// The Bullet world of each example project, stepped at 1 kHz while a PD on
// the actuator coordinates (plus the static inverse dynamics as
// feed-forward) makes it follow a slow heave and tilt around home, so the
// solver works on a loaded, moving mechanism. One benchmark iteration is one
// control step: read the state, compute the efforts from a precomputed
// command table, step the world. Counters: steps per second (items/s), the
// real-time factor at 1 kHz (simulated seconds per wall second) and the
// largest loop drift seen. Target (6-UPS with its two serial axes): the
// world step well under 20 us, so that the whole simulation loop runs at
// least 50x faster than real time on one core.
//
// BM_BulletHexapodIterations/N caps the solver at N iterations per step:
// the trade-off between speed and loop drift.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/dynamics/inverse_dynamics.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/project/project.hpp"
#include "engine/simulation/bullet_platform.hpp"
#include "tests/bench/bench_support.hpp"

namespace {

using namespace stewart;

constexpr double kStep = 1e-3;         // s
constexpr int kCommandSamples = 2000;  // one 0.5 Hz period at 1 kHz

Model projectModel(const std::string& name) {
  return loadProject(std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / (name + ".json")).model;
}

struct Command {
  std::vector<VecN> q;            // actuator coordinates by IK
  std::vector<VecN> feedforward;  // static inverse dynamics at that pose
  std::vector<std::vector<double>> axis_feedforward;
};

// Heave by 2 % of the characteristic length and tilt by 1 degree at 0.5 Hz
// (the lift: its free coordinates only).
Command makeCommand(const Model& m) {
  Command c;
  const double L = m.characteristic_length;
  for (int k = 0; k < kCommandSamples; ++k) {
    const double phase = 2.0 * std::numbers::pi * k / kCommandSamples;
    Pose p = m.home;
    p[kZ] += 0.02 * L * std::sin(phase);
    p[kRoll] += 0.0175 * std::sin(phase);
    p[kPitch] += 0.0175 * std::cos(phase) - 0.0175;
    if (m.free_coordinates[kX]) p[kX] += 0.01 * L * std::sin(phase);
    VecN q;
    if (!actuatorCoordinates(m, p, q)) throw std::runtime_error("bench command leaves the workspace");
    PlatformMotion motion;
    motion.pose = p;
    const InverseDynamicsResult id = inverseDynamics(m, motion);
    if (!id.valid) throw std::runtime_error("inverse dynamics failed: " + id.failure);
    std::vector<double> axis_ff;
    for (const SerialAxisLoad& a : id.axes) axis_ff.push_back(a.joint_torque);
    c.q.push_back(q);
    c.feedforward.push_back(id.actuator_efforts);
    c.axis_feedforward.push_back(axis_ff);
  }
  return c;
}

// PD gains that place each actuator near 10 Hz, damping ~0.7, on a rough
// effective inertia per actuator.
void gainsFor(const Model& m, double& kp, double& kd) {
  double moving = m.platform.mass + m.payload.mass;
  for (const SerialAxis& a : m.serial_axes) moving += a.moving.mass;
  moving += m.cabin.mass;
  double inertia = moving / m.legCount();  // kg per leg (prismatic)
  if (m.isRotary()) {
    const double r = m.legs[0].crank_length;
    inertia = inertia * r * r + m.leg_inertia[0].lower_inertia +
              m.leg_inertia[0].lower_mass * std::pow(m.leg_inertia[0].lower_com_distance, 2);
  }
  const double w = 2.0 * std::numbers::pi * 10.0;
  kp = inertia * w * w;
  kd = 2.0 * 0.7 * inertia * w;
}

void runWorld(benchmark::State& state, const std::string& project, int solver_iterations) {
  bench::guarded(state, [&] {
    const Model m = projectModel(project);
    const Command command = makeCommand(m);
    BulletSettings settings;
    settings.step_s = kStep;
    if (solver_iterations > 0) settings.solver_iterations = solver_iterations;
    BulletPlatform world(m, m.home, settings);  // where the command starts
    double kp = 0.0, kd = 0.0;
    gainsFor(m, kp, kd);
    const double axis_kp = 2e5, axis_kd = 2e4;
    std::vector<double> axis_torques(m.serial_axes.size(), 0.0);
    double drift = 0.0;
    std::size_t k = 0;
    for (auto _ : state) {
      const PlatformPhysicsState s = world.state();
      const VecN efforts =
          command.feedforward[k] + kp * (command.q[k] - s.actuator_positions) - kd * s.actuator_velocities;
      for (std::size_t a = 0; a < axis_torques.size(); ++a)
        axis_torques[a] = command.axis_feedforward[k][a] - axis_kp * s.axis_angles[a] - axis_kd * s.axis_velocities[a];
      world.step(efforts, axis_torques);
      drift = std::max(drift, s.loop_drift_m);
      if (!s.finite) {
        state.SkipWithError("the world diverged");
        break;
      }
      k = (k + 1) % command.q.size();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["real_time_factor"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * kStep, benchmark::Counter::kIsRate);
    state.counters["loop_drift_m"] = drift;
    state.counters["sim_s"] = static_cast<double>(state.iterations()) * kStep;
  });
}

// The 8-DOF simulator: 6-UPS hexapod with its yaw and roll axes (15 bodies,
// 20 joints), default settings (at most 50 iterations, early exit).
void BM_BulletHexapodStep(benchmark::State& state) {
  runWorld(state, "dlr_8dof", 0);
}
BENCHMARK(BM_BulletHexapodStep)->Unit(benchmark::kMicrosecond);

void BM_BulletHexapodIterations(benchmark::State& state) {
  runWorld(state, "dlr_8dof", static_cast<int>(state.range(0)));
}
BENCHMARK(BM_BulletHexapodIterations)->Arg(3)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Unit(benchmark::kMicrosecond);

// The organ-motion platform: 6-RSS (13 bodies, 18 joints).
void BM_BulletOrganStep(benchmark::State& state) {
  runWorld(state, "organ_breathing", 0);
}
BENCHMARK(BM_BulletOrganStep)->Unit(benchmark::kMicrosecond);

// The Stewart lift: 3-RSS with its guidance (7 bodies, 10 joints).
void BM_BulletLiftStep(benchmark::State& state) {
  runWorld(state, "stewart_lift", 0);
}
BENCHMARK(BM_BulletLiftStep)->Unit(benchmark::kMicrosecond);

}  // namespace
