#pragma once
// What the motor of a serial axis must deliver for a given axis motion, and
// whether the axis's motor (SerialAxis::motor) can: motor-side sizing after
// paper 000's axis-side worst case.
//
// Motor side of a gear of ratio N (motor turns per axis turn) with motor and
// gear inertia J = motor_inertia + gear_inertia at the motor shaft:
//   speed   n = N w
//   torque  tau_m = J N alpha + tau_load / (N eta_d)   driving (tau_load w >= 0)
//           tau_m = J N alpha + tau_load eta_b / N      back-driven (tau_load w < 0)
// with tau_load = tau_axis - N^2 J alpha the torque the gear passes to the
// axis (tau_axis, the axis-side joint torque, includes the reflected drive
// inertia), eta_d and eta_b the gear's efficiencies driving and back-driven.
// At standstill the gear is taken as driving (no efficiency credit for
// holding).
//
// Checks, as servo-drive sizing does: every sample (|n|, |tau_m|) under the
// intermittent (S3) curve, the RMS torque over the motion under the
// continuous (S1) curve at the mean |speed|, the peak |speed| below the
// maximum. An axis that does not move (held while the hexapod moves) rests on
// its holding brake if the motor has one: then only the largest |torque|
// against the brake's torque counts (the motor is off); without a brake the
// motor holds it and the curves apply. Margins are fractions
// of the available value: 1 - needed / available (negative: exceeded).

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "engine/model/model.hpp"

namespace stewart {

// The torque a curve allows at |speed| (linear between points, 0 beyond the last).
double curveTorque(const std::vector<MotorCurvePoint>& curve, double speed);

struct MotorDuty {
  std::vector<double> time, speed, torque;  // s; motor side rad/s and N m
  double peak_torque = 0.0;                 // max |tau_m|
  double peak_torque_time = 0.0;            // s
  double peak_torque_speed = 0.0;           // rad/s there
  double rms_torque = 0.0;                  // sqrt(integral tau_m^2 dt / T)
  double mean_speed = 0.0;                  // integral |n| dt / T
  double peak_speed = 0.0;                  // max |n|
  bool held = false;                        // the axis stays still throughout (holding)

  // Against the axis's motor (only when it has one).
  bool rated = false;
  std::string motor;
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double intermittent_margin = kNaN;  // min over samples of 1 - |tau_m| / S3(|n|)
  double intermittent_time = kNaN;    // s, where that minimum is
  double continuous_margin = kNaN;    // 1 - rms / S1(mean speed)
  double speed_margin = kNaN;         // 1 - peak speed / max speed
  double brake_margin = kNaN;         // held: 1 - peak torque / brake torque (NaN without a brake)
  bool pass = false;
  std::string verdict;  // one line: "pass: ..." or "fail: <the first check that fails>"
};

// The duty of axis `axis` of the model for an axis motion sampled at `time`
// (increasing, at least 2 samples): axis velocity [rad/s], acceleration
// [rad/s^2] and axis-side torque [N m] per sample. Throws InputError on
// mismatched sizes or too few samples.
MotorDuty motorDuty(const SerialAxis& axis, std::span<const double> time, std::span<const double> velocity,
                    std::span<const double> acceleration, std::span<const double> axis_torque);

}  // namespace stewart
