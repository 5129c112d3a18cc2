#include "engine/simulation/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/dynamics/inverse_dynamics.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/simulation/closed_loop.hpp"
#include "engine/simulation/simulate.hpp"
#include "engine/simulation/tracking_metrics.hpp"
#include "tests/engine/simulation/simulation_test_support.hpp"

namespace stewart {
namespace {

// The hexapod's default gains without the integral, as an explicit PD: its
// static stiffness is Kp exactly, so what the plant adds shows undiluted.
struct Hexapod {
  Project project = test::loadExampleProject("dlr_8dof");
  const Model& model = project.model;
  std::vector<PidGains> gains = defaultGains(model);
  VecN home;
  Hexapod() {
    for (PidGains& g : gains) g.ki = 0.0;
    EXPECT_TRUE(actuatorCoordinates(model, model.home, home));
  }
  LoopSettings settings(const Plant& plant, bool gravity = false) const {
    LoopSettings s;
    s.control.gains = gains;
    s.control.discretisation = FeedbackDiscretisation::Explicit;
    if (!gravity) s.physics.gravity = Vec3::Zero();
    s.plant = plant;
    return s;
  }
  // A leg displacement whose Kp effort stays a fifth of the force limit.
  double displacement(int j) const {
    return std::min(0.002 * (model.actuator_limits[j].max - model.actuator_limits[j].min),
                    0.2 * model.actuator_limits[j].max_force / gains[j].kp);
  }
};

// Holds home against `disturbance` (unknown to the model) for `seconds`;
// returns the joint sag (home minus the true leg lengths).
VecN holdHome(const Model& model, const LoopSettings& settings, const VecN& home, const VecN& disturbance,
              double seconds, const VecN& feedforward = VecN()) {
  ClosedLoop loop(model, settings, model.home);
  LoopReference r;
  r.position = home;
  r.disturbance_effort = disturbance;
  r.feedforward_effort = feedforward;
  const long steps = std::lround(seconds / loop.stepSeconds());
  for (long k = 0; k < steps; ++k) loop.step(k * loop.stepSeconds(), r);
  EXPECT_TRUE(loop.state().finite);
  return home - loop.state().actuator_positions;
}

VecN unit(int n, int j, double value) {
  VecN v = VecN::Zero(n);
  v[j] = value;
  return v;
}

TEST(Plant, IdealByDefaultAndSummarised) {
  Plant p;
  EXPECT_TRUE(p.ideal());
  const Hexapod h;
  EXPECT_EQ(plantSummary(h.model, p), "ideal (the controller's model)");
  p.coulomb_friction = 20.0;
  p.delay_s = 0.002;
  EXPECT_FALSE(p.ideal());
  EXPECT_EQ(plantSummary(h.model, p), "Coulomb friction 20 N, delay 2 ms");
}

// Static balance with Coulomb friction: the leg moves under a load E until
// the PD's Kp e plus the friction Fc it can hold carries it, then sticks:
// the sag is (E - Fc) / Kp, not E / Kp; a load below Fc does not move it.
TEST(Plant, CoulombFrictionHoldsWhatThePdNeedNotCarry) {
  const Hexapod h;
  const int j = 2;
  const double kp = h.gains[j].kp;
  const double load = kp * h.displacement(j);
  Plant plant;
  plant.coulomb_friction = 0.4 * load;
  const VecN sag = holdHome(h.model, h.settings(plant), h.home, unit(6, j, -load), 1.0);
  EXPECT_NEAR(sag[j] / (0.6 * load / kp), 1.0, 0.02) << sag.transpose();
  plant.coulomb_friction = 1.2 * load;
  const VecN stuck = holdHome(h.model, h.settings(plant), h.home, unit(6, j, -load), 1.0);
  EXPECT_LT(std::abs(stuck[j]), 0.01 * load / kp) << stuck.transpose();
}

// Sliding at a constant rate v the joint needs Fc + b v more than the
// frictionless one, which the PD (no feed-forward, zero rate error once
// steady) carries with an error of (Fc + b v) / Kp.
TEST(Plant, SlidingFrictionLagsARampByCoulombPlusViscousOverKp) {
  const Hexapod h;
  const int j = 3;
  const double kp = h.gains[j].kp, v = 0.05;
  Plant plant;
  plant.coulomb_friction = 2000.0;
  plant.viscous_friction = 2e4;
  ClosedLoop loop(h.model, h.settings(plant), h.model.home);
  LoopReference r;
  r.position = h.home;
  r.velocity = VecN::Zero(6);
  r.velocity[j] = v;
  const double dt = loop.stepSeconds();
  for (int k = 0; k < 300; ++k) {
    r.position[j] = h.home[j] + v * k * dt;
    loop.step(k * dt, r);
  }
  const double lag = h.home[j] + v * 300 * dt - loop.state().actuator_positions[j];
  EXPECT_NEAR(lag / ((2000.0 + 2e4 * v) / kp), 1.0, 0.03) << lag;
  EXPECT_NEAR(loop.state().actuator_velocities[j], v, 1e-3 * v);
}

// A dead band D in the drive: to deliver E the command must be E + D, so
// the PD sags (E + D) / Kp.
TEST(Plant, DeadBandAddsItsWidthToTheCommandTheLoadNeeds) {
  const Hexapod h;
  const int j = 0;
  const double kp = h.gains[j].kp, load = 0.5 * kp * h.displacement(j);
  Plant plant;
  plant.dead_band = 0.5 * load;
  const VecN sag = holdHome(h.model, h.settings(plant), h.home, unit(6, j, -load), 1.0);
  EXPECT_NEAR(sag[j] / (1.5 * load / kp), 1.0, 0.02) << sag.transpose();
}

// With the sensor at the drive, the joint sits half the play behind what
// the controller reads while the drive bears on one flank: sag E / Kp + b/2.
// With the sensor at the joint the play costs nothing at rest.
TEST(Plant, BacklashSensedAtTheDriveAddsHalfThePlayToTheSag) {
  const Hexapod h;
  const int j = 4;
  const double kp = h.gains[j].kp, d = 0.5 * h.displacement(j), load = kp * d;
  Plant plant;
  plant.backlash = d;
  plant.sensor.side = SensorSide::Drive;
  const VecN at_drive = holdHome(h.model, h.settings(plant), h.home, unit(6, j, -load), 1.0);
  EXPECT_NEAR(at_drive[j] / (d + 0.5 * d), 1.0, 0.02) << at_drive.transpose();
  plant.sensor.side = SensorSide::Joint;
  const VecN at_joint = holdHome(h.model, h.settings(plant), h.home, unit(6, j, -load), 1.0);
  EXPECT_NEAR(at_joint[j] / d, 1.0, 0.02) << at_joint.transpose();
}

// Each reversal of the command leaves the joint without effort while the
// drive crosses the play at the speed limit: backlash / (v_max dt) steps
// (the joint held still by friction larger than the commands).
TEST(Plant, ReversalCostsThePlayOverTheSpeedLimit) {
  const Hexapod h;
  const int j = 1;
  Plant plant;
  const double v = h.model.actuator_limits[j].max_velocity;
  ASSERT_GT(v, 0.0);
  plant.backlash = 10.0 * v * 1e-3;  // 10 steps of crossing at 1 ms
  plant.coulomb_friction = 1e5;
  ClosedLoop loop(h.model, h.settings(plant), h.model.home);
  LoopReference r;
  r.position = h.home;
  r.open_loop_command = VecN::Constant(6, std::nan(""));
  std::vector<int> idle_after_reversal;
  int idle = 0;
  for (int k = 0; k < 400; ++k) {
    r.open_loop_command[j] = (k / 100) % 2 == 0 ? 100.0 : -100.0;
    if (k % 100 == 0 && k > 0) {
      idle_after_reversal.push_back(idle);
      idle = 0;
    }
    loop.step(k * 1e-3, r);
    if (loop.output().delivered[j].delivered == 0.0) ++idle;
  }
  idle_after_reversal.push_back(idle);
  // The first push starts from the middle of the play: half the crossing.
  const double crossing = plant.backlash / (v * 1e-3);
  EXPECT_NEAR(idle_after_reversal[0], 0.5 * crossing, 1.0);
  for (std::size_t k = 1; k < idle_after_reversal.size(); ++k)
    EXPECT_NEAR(idle_after_reversal[k], crossing, 1.0) << "reversal " << k;
}

// The command reaches the drive delay_s later: what the drive gets at step
// k is what the controller gave at step k - 3 (the first command before).
TEST(Plant, DelayHandsEachCommandOnWholeStepsLater) {
  const Hexapod h;
  Plant plant;
  plant.delay_s = 0.003;
  ClosedLoop loop(h.model, h.settings(plant, true), h.model.home);
  LoopReference r;
  r.position = h.home;
  std::vector<VecN> commands, delivered;
  for (int k = 0; k < 50; ++k) {
    r.position = h.home + VecN::Constant(6, 1e-4 * std::sin(0.3 * k));
    loop.step(k * 1e-3, r);
    commands.push_back(loop.output().command);
    VecN got(6);
    for (int i = 0; i < 6; ++i) got[i] = loop.output().delivered[i].command;
    delivered.push_back(got);
  }
  for (int k = 0; k < 50; ++k) {
    const VecN& expected = commands[std::max(0, k - 3)];
    EXPECT_EQ(delivered[k], expected) << "step " << k;
  }
}

// The plant's payload differs from the model's: the feed-forward carries
// the model's gravity load, the PD the rest, so each leg sags by the
// difference of the two models' static inverse dynamics over Kp.
TEST(Plant, HeavierPayloadSagsByTheInverseDynamicsDifferenceOverKp) {
  const Hexapod h;
  Plant plant;
  plant.payload_mass = h.model.payload.mass + 150.0;
  plant.payload_com = h.model.payload.com + Vec3(0.1, 0.0, 0.05);
  const Model heavy = plantModel(h.model, plant);
  PlatformMotion still;
  still.pose = h.model.home;
  const InverseDynamicsResult model_load = inverseDynamics(h.model, still);
  const InverseDynamicsResult plant_load = inverseDynamics(heavy, still);
  ASSERT_TRUE(model_load.valid && plant_load.valid);
  const VecN extra = plant_load.actuator_efforts - model_load.actuator_efforts;
  const VecN sag = holdHome(h.model, h.settings(plant, true), h.home, VecN(), 1.5, model_load.actuator_efforts);
  for (int i = 0; i < 6; ++i) {
    const double expected = extra[i] / h.gains[i].kp;
    EXPECT_NEAR(sag[i], expected, 0.03 * extra.cwiseAbs().maxCoeff() / h.gains[i].kp) << "leg " << i;
  }
  EXPECT_GT(extra.cwiseAbs().maxCoeff(), 100.0);  // the test has a load to measure
}

// The sensor: readings are whole quanta; noise of the given RMS; the rate
// estimate of white noise through the difference and the low-pass has the
// RMS sigma / dt * alpha * sqrt(2 / (2 - alpha)), alpha = dt / (dt + tau).
TEST(Plant, SensorQuantisesAndAddsNoiseAndFiltersTheRate) {
  const Hexapod h;
  Plant plant;
  plant.sensor.resolution = 1e-5;
  LoopSettings settings = h.settings(plant);
  settings.actuated = false;
  {
    ClosedLoop loop(h.model, settings, h.model.home);
    for (int k = 0; k < 20; ++k) {
      loop.step(k * 1e-3, LoopReference{});
      for (int i = 0; i < 6; ++i) {
        const double quanta = loop.measuredPosition()[i] / 1e-5;
        EXPECT_NEAR(quanta, std::round(quanta), 1e-6);
        EXPECT_NEAR(loop.measuredPosition()[i], loop.state().actuator_positions[i], 0.5e-5 + 1e-12);
      }
    }
  }
  plant.sensor.resolution = 0.0;
  plant.sensor.noise_rms = 2e-5;
  plant.sensor.velocity_filter_hz = 50.0;
  settings.plant = plant;
  ClosedLoop loop(h.model, settings, h.model.home);
  double position_sq = 0.0, rate_sq = 0.0;
  int samples = 0;
  for (int k = 0; k < 3000; ++k) {
    loop.step(k * 1e-3, LoopReference{});
    if (k < 200) continue;  // the filter settles
    for (int i = 0; i < 6; ++i) {
      position_sq += std::pow(loop.measuredPosition()[i] - h.home[i], 2);
      rate_sq += std::pow(loop.measuredVelocity()[i], 2);
      ++samples;
    }
  }
  const double dt = 1e-3, tau = 1.0 / (2.0 * std::numbers::pi * 50.0), alpha = dt / (dt + tau);
  EXPECT_NEAR(std::sqrt(position_sq / samples) / 2e-5, 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(rate_sq / samples) / (2e-5 / dt * alpha * std::sqrt(2.0 / (2.0 - alpha))), 1.0, 0.08);
}

TEST(Plant, TheSameSeedGivesTheSameNoise) {
  const Hexapod h;
  Plant plant;
  plant.sensor.noise_rms = 1e-5;
  LoopSettings settings = h.settings(plant);
  ClosedLoop a(h.model, settings, h.model.home), b(h.model, settings, h.model.home);
  settings.plant.seed = 2;
  ClosedLoop c(h.model, settings, h.model.home);
  LoopReference r;
  r.position = h.home;
  for (int k = 0; k < 5; ++k) {
    a.step(k * 1e-3, r);
    b.step(k * 1e-3, r);
    c.step(k * 1e-3, r);
  }
  EXPECT_EQ(a.measuredPosition(), b.measuredPosition());
  EXPECT_NE(a.measuredPosition(), c.measuredPosition());
}

// Paper 001's hardware: MG-995 servos under pulse commands. Holding home
// against gravity, a servo drives only once its pot reads more than the
// dead band (5 us, 0.45 deg) off the held pulse, and then pushes back into
// it: every crank settles at the edge of the dead band around the angle of
// the quantised home pulse.
TEST(Plant, HobbyServosHoldHomeAtTheEdgeOfTheirDeadBand) {
  const Project organ = test::loadExampleProject("organ_breathing");
  const Model& model = organ.model;
  VecN home;
  ASSERT_TRUE(actuatorCoordinates(model, model.home, home));
  LoopSettings settings;
  settings.plant.servo = mg995ServoParams();
  ClosedLoop loop(model, settings, model.home);
  LoopReference r;
  r.position = home;
  for (int k = 0; k < 1500; ++k) loop.step(k * 1e-3, r);
  ASSERT_TRUE(loop.state().finite);
  const HobbyServoParams& servo = *settings.plant.servo;
  const double dead_band = servo.dead_band_us * servo.travel_rad / (servo.pulse_max_us - servo.pulse_min_us);
  for (int i = 0; i < 6; ++i) {
    HobbyServoParams centred = servo;
    centred.neutral_angle_rad = home[i];
    const double target = angleForPulse(centred, quantisePulse(centred, pulseForAngle(centred, home[i]).value)).value;
    const double off = std::abs(loop.state().actuator_positions[i] - target);
    EXPECT_NEAR(off / dead_band, 1.0, 0.05) << "crank " << i + 1 << ": " << off << " rad";
    EXPECT_NEAR(loop.output().command[i], pulseForAngle(centred, home[i]).value, 1e-9);  // the pulse, in us
  }
  // The rotors' reflected inertia is part of the plant's cranks.
  EXPECT_NEAR(plantModel(model, settings.plant).leg_inertia[0].drive_inertia, hobbyServoReflectedInertia(servo), 1e-15);
}

// Paper 001's cascaded scheme on the servos (ControllerSettings::servo_loop):
// a load of 0.3 N m on every crank makes a servo alone sag by its
// proportional band times load over stall torque (10 deg x 0.3 / 1.275 =
// 2.4 deg, give or take the held pulse's tick and the gravity load's share);
// the outer PI on the crank angle moves the setpoint until the crank sits
// where it is told, to well within the 0.44 deg the pulse generator's
// 4.88 us tick can express (it dithers between ticks).
TEST(Plant, ServoCascadeRemovesTheSagOfALoadedServo) {
  const Project organ = test::loadExampleProject("organ_breathing");
  const Model& model = organ.model;
  VecN home;
  ASSERT_TRUE(actuatorCoordinates(model, model.home, home));
  const HobbyServoParams servo = mg995ServoParams();
  const double tick_angle = servo.pwm_resolution_us * servo.travel_rad / (servo.pulse_max_us - servo.pulse_min_us);
  const double load = 0.3;
  const double alone_sag = servo.proportional_band_rad * load / servo.stall_torque_nm;
  // Mean and RMS of the crank errors over the last second of 4 s held at home.
  const auto hold = [&](std::optional<PidGains> loop_gains) {
    LoopSettings settings;
    settings.plant.servo = servo;
    settings.control.servo_loop = loop_gains;
    ClosedLoop loop(model, settings, model.home);
    LoopReference r;
    r.position = home;
    r.disturbance_effort = VecN::Constant(6, load);
    std::vector<double> mean(6, 0.0), square(6, 0.0);
    const int steps = 4000, from = 3000;
    for (int k = 0; k < steps; ++k) {
      loop.step(k * 1e-3, r);
      if (k < from) continue;
      for (int i = 0; i < 6; ++i) {
        const double e = loop.state().actuator_positions[i] - home[i];
        mean[i] += e / (steps - from);
        square[i] += e * e / (steps - from);
      }
    }
    EXPECT_TRUE(loop.state().finite);
    for (double& v : square) v = std::sqrt(v);
    return std::pair{mean, square};
  };
  PidGains pi;
  pi.kp = 1.0;
  pi.ki = 20.0;
  const auto [alone_mean, alone_rms] = hold(std::nullopt);
  const auto [cascade_mean, cascade_rms] = hold(pi);
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE("crank " + std::to_string(i + 1));
    // The load turns the crank the way the torque pushes, by the servo's droop.
    EXPECT_NEAR(alone_mean[i], alone_sag, tick_angle);
    EXPECT_LT(std::abs(cascade_mean[i]), 0.5 * tick_angle);
    EXPECT_LT(cascade_rms[i], tick_angle);
  }
}

// On breathing, the cascade's integral removes the servos' lag (their
// proportional band over their speed, about 33 ms, and half the 20 ms
// frame): the crank errors fall at least fourfold.
TEST(Plant, ServoCascadeCutsTheServosBreathingLag) {
  const Project organ = test::loadExampleProject("organ_breathing");
  const PoseTrajectory breathing = test::projectTrajectory(organ, "breathing_model", 6.0);
  const auto worstCrankRms = [&](std::optional<PidGains> loop_gains) {
    SimulationOptions options;
    options.plant.servo = mg995ServoParams();
    options.control.servo_loop = loop_gains;
    const SimulationResult run = simulateTrajectory(organ.model, breathing, options);
    EXPECT_TRUE(run.completed());
    EXPECT_EQ(run.servo_loop, loop_gains.has_value());
    double worst = 0.0;
    for (const ErrorStats& e : trackingMetrics(organ.model, run, 1.0).position_error) worst = std::max(worst, e.rms);
    return worst;
  };
  PidGains pi;
  pi.kp = 1.0;
  pi.ki = 20.0;
  const double alone = worstCrankRms(std::nullopt), cascade = worstCrankRms(pi);
  EXPECT_GT(alone, 0.005);  // about 0.5 deg: what the servos alone leave
  EXPECT_LT(cascade, alone / 4.0) << alone << " rad alone, " << cascade << " rad cascaded";
}

// Electric cylinders on the hexapod's legs: the work their forces (and the
// serial axes' torques) do equals the kinetic energy of the bodies Bullet
// moves plus that of the rotors and screws, 1/2 m_r v^2 per leg, which only
// the plant's reflected mass accounts for (about a fifth of the total here).
TEST(Plant, CylinderWorkGoesIntoTheMechanismAndTheRotors) {
  const Hexapod h;
  Plant plant;
  plant.cylinder = rexrothEmc100Params();
  const double m_r = cylinderReflectedMass(*plant.cylinder);
  ClosedLoop loop(h.model, h.settings(plant), h.model.home);
  LoopReference r;
  r.position = h.home;
  r.open_loop_command = VecN::Constant(6, 2000.0);  // N, extending every leg
  double work = 0.0;
  for (int k = 0; k < 200; ++k) {
    const PlatformPhysicsState before = loop.state();
    loop.step(k * 1e-3, r);
    const PlatformPhysicsState& after = loop.state();
    for (int i = 0; i < 6; ++i)
      work += loop.output().delivered[i].delivered * (after.actuator_positions[i] - before.actuator_positions[i]);
    for (std::size_t a = 0; a < after.axis_angles.size(); ++a)
      work += loop.output().axis_torque[a] * (after.axis_angles[a] - before.axis_angles[a]);
  }
  const PlatformPhysicsState& end = loop.state();
  const double rotors = 0.5 * m_r * end.actuator_velocities.squaredNorm();
  EXPECT_GT(end.actuator_velocities.minCoeff(), 0.05);  // the legs really moved
  EXPECT_NEAR((end.kinetic_energy + rotors) / work, 1.0, 0.01)
      << "work " << work << " J, Bullet's bodies " << end.kinetic_energy << " J, rotors " << rotors;
  EXPECT_GT(rotors / work, 0.1);
  // 2000 N is within the current limit: the cylinder delivers the command.
  EXPECT_NEAR(loop.output().delivered[0].delivered, 2000.0, 1e-6);
}

TEST(Plant, CylinderForceIsCutAtItsPeakCurrent) {
  const Hexapod h;
  Plant plant;
  plant.cylinder = rexrothEmc100Params();
  ClosedLoop loop(h.model, h.settings(plant), h.model.home);
  LoopReference r;
  r.position = h.home;
  r.open_loop_command = VecN::Constant(6, 5e4);  // N, far beyond the 28.5 kN peak
  loop.step(0.0, r);
  EXPECT_NEAR(loop.output().delivered[0].delivered, cylinderPeakForce(*plant.cylinder), 1e-6);
  EXPECT_TRUE(loop.output().delivered[0].saturated);
}

void expectRefused(const Model& model, const Plant& plant, double step, const std::string& part) {
  try {
    validatePlant(model, plant, step);
    ADD_FAILURE() << "accepted; expected an error containing: " << part;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Plant, BadValuesAreRefusedNamingTheField) {
  const Hexapod h;
  Plant p;
  p.delay_s = 0.0025;
  expectRefused(h.model, p, 1e-3, "plant.delay is 0.0025 s, expected a whole number of 0.001 s steps");
  p = Plant{};
  p.coulomb_friction = -1.0;
  expectRefused(h.model, p, 1e-3, "plant.friction.coulomb is -1");
  p = Plant{};
  p.sensor.noise_rms = 1e-5;
  p.sensor.velocity_filter_hz = 600.0;
  expectRefused(h.model, p, 1e-3, "plant.sensor.velocity_filter is 600 Hz, expected a cut-off in (0, 500] Hz");
  p = Plant{};
  p.viscous_friction = 1e9;
  expectRefused(h.model, p, 1e-3, "plant.friction.viscous is 1e+09 N s/m: times the 0.001 s step it exceeds");
  Model no_speed = h.model;
  for (ActuatorLimits& l : no_speed.actuator_limits) l.max_velocity = 0.0;
  p = Plant{};
  p.backlash = 1e-4;
  expectRefused(no_speed, p, 1e-3, "plant.backlash needs a speed limit for actuator 1");
  p = Plant{};
  p.servo = mg995ServoParams();
  expectRefused(h.model, p, 1e-3, "plant.servo: a hobby servo drives the cranks of a 6-RSS platform");
  const Project organ = test::loadExampleProject("organ_breathing");
  p.sensor.resolution = 0.001;
  expectRefused(organ.model, p, 1e-3, "plant.sensor: a hobby servo closes its own loop");
  EXPECT_NO_THROW(validatePlant(organ.model, p, 1e-3, true));  // the outer loop reads it
  p.sensor.resolution = 0.0;
  p.sensor.side = SensorSide::Drive;
  expectRefused(organ.model, p, 1e-3, "plant.sensor.at is \"drive\": a hobby servo has no sensor at its motor");
  p.sensor.side = SensorSide::Joint;
  p.servo->stall_torque_nm = -1.0;
  expectRefused(organ.model, p, 1e-3, "plant.servo/stall_torque_nm");
  p = Plant{};
  p.cylinder = rexrothEmc100Params();
  expectRefused(organ.model, p, 1e-3, "plant.cylinder: an electric cylinder drives the legs of a hexapod");
}

}  // namespace
}  // namespace stewart
