#include "engine/trajectory/lift_profile.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/resource_limits.hpp"
#include "engine/core/text_number.hpp"

namespace stewart {

namespace {

// One phase of a rest-to-rest move in the move's own positive direction.
struct UnsignedPhase {
  double duration, jerk, a0;
};

std::string number(double v) {
  return std::to_string(v);
}

void requireLimit(bool ok, const std::string& where, const std::string& field, double got,
                  const std::string& expected) {
  if (!ok) throw InputError(where + ": " + field + ": got " + number(got) + ", expected " + expected);
}

// Trapezoid (or triangle when the distance is short) over distance d > 0.
std::vector<UnsignedPhase> trapezoidPhases(double d, double v, double a) {
  if (d >= v * v / a) {
    const double ta = v / a;
    return {{ta, 0.0, a}, {(d - v * v / a) / v, 0.0, 0.0}, {ta, 0.0, -a}};
  }
  const double ta = std::sqrt(d * a) / a;  // peak speed sqrt(d a) < v
  return {{ta, 0.0, a}, {ta, 0.0, -a}};
}

// 7-phase jerk-limited profile over distance d > 0: jerk time tj, constant
// acceleration time ta, cruise time tc.
std::vector<UnsignedPhase> sCurvePhases(double d, double v, double a, double j) {
  double tj = v * j >= a * a ? a / j : std::sqrt(v / j);  // speed reached before the acceleration limit?
  double ta = v * j >= a * a ? v / a - tj : 0.0;
  double ap = j * tj, vp = ap * (tj + ta);
  double tc = 0.0;
  if (d >= vp * (2.0 * tj + ta)) {
    tc = (d - vp * (2.0 * tj + ta)) / vp;
  } else {
    // Too short to cruise: keep the acceleration limit if d allows (d = a (tj + ta)(2 tj + ta)), else no
    // constant-acceleration phase (d = 2 j tj^3).
    tj = a / j;
    ta = 0.5 * (-3.0 * tj + std::sqrt(tj * tj + 4.0 * d / a));
    if (!(ta >= 0.0)) {
      ta = 0.0;
      tj = std::cbrt(d / (2.0 * j));
    }
    ap = j * tj;
  }
  return {{tj, j, 0.0}, {ta, 0.0, ap}, {tj, -j, ap}, {tc, 0.0, 0.0}, {tj, -j, 0.0}, {ta, 0.0, -ap}, {tj, j, -ap}};
}

}  // namespace

LiftPlan::LiftPlan(const LiftProfile& profile) {
  const std::string name = "lift profile \"" + profile.name + "\"";
  requireLimit(
      std::isfinite(profile.start_height) && std::isfinite(profile.start_roll) && std::isfinite(profile.start_pitch),
      name, "start state", profile.start_height, "finite height, roll and pitch");
  current_.height = profile.start_height;
  current_.roll = profile.start_roll;
  current_.pitch = profile.start_pitch;
  for (std::size_t s = 0; s < profile.segments.size(); ++s) {
    const std::string where = name + " segment " + std::to_string(s + 1);
    if (const auto* move = std::get_if<LiftMove>(&profile.segments[s]))
      addMove(*move, where);
    else
      addHold(std::get<LiftHold>(profile.segments[s]), where);
    segment_ends_.push_back(end_time_);
  }
}

void LiftPlan::addMove(const LiftMove& move, const std::string& where) {
  requireLimit(std::isfinite(move.height), where, "move_to height", move.height, "a finite height [m]");
  requireLimit(std::isfinite(move.speed) && move.speed > 0.0, where, "move_to speed", move.speed, "> 0 m/s");
  requireLimit(std::isfinite(move.acceleration) && move.acceleration > 0.0, where, "move_to acceleration",
               move.acceleration, "> 0 m/s^2");
  requireLimit(std::isfinite(move.jerk) && move.jerk >= 0.0, where, "move_to jerk", move.jerk,
               ">= 0 m/s^3 (0 = trapezoid)");
  requireLimit(std::isfinite(move.roll) && std::isfinite(move.pitch), where, "move_to roll/pitch", move.roll,
               "finite angles [rad]");
  const double distance = std::abs(move.height - current_.height);
  if (distance > 0.0) {
    const double sign = move.height > current_.height ? 1.0 : -1.0;
    const auto phases = move.jerk > 0.0 ? sCurvePhases(distance, move.speed, move.acceleration, move.jerk)
                                        : trapezoidPhases(distance, move.speed, move.acceleration);
    const double move_start = current_.height;
    const double roll0 = current_.roll, pitch0 = current_.pitch;
    for (const UnsignedPhase& u : phases) {
      Phase p;
      p.duration = u.duration;
      p.j = sign * u.jerk;
      p.a0 = sign * u.a0;
      p.move_start = move_start;
      p.move_end = move.height;
      p.roll0 = roll0;
      p.pitch0 = pitch0;
      p.roll1 = move.roll;
      p.pitch1 = move.pitch;
      push(p);
    }
  }
  // Snap to the exact target: rounding in the phase sums must not accumulate over segments.
  current_ = LiftState{move.height, 0.0, 0.0, 0.0, move.roll, move.pitch};
}

void LiftPlan::addHold(const LiftHold& hold, const std::string& where) {
  requireLimit(std::isfinite(hold.duration) && hold.duration >= 0.0, where, "hold duration", hold.duration, ">= 0 s");
  Phase p;
  p.duration = hold.duration;
  p.move_start = p.move_end = current_.height;
  p.roll0 = p.roll1 = current_.roll;
  p.pitch0 = p.pitch1 = current_.pitch;
  push(p);
}

void LiftPlan::push(Phase phase) {
  if (!(phase.duration > 0.0)) return;
  phase.start = end_time_;
  phase.h0 = current_.height;
  phase.v0 = current_.velocity;
  phases_.push_back(phase);
  end_time_ += phase.duration;
  current_ = stateIn(phase, phase.duration);
}

LiftState LiftPlan::stateIn(const Phase& p, double dt) {
  LiftState s;
  s.jerk = p.j;
  s.acceleration = p.a0 + p.j * dt;
  s.velocity = p.v0 + dt * (p.a0 + 0.5 * p.j * dt);
  s.height = p.h0 + dt * (p.v0 + dt * (0.5 * p.a0 + p.j * dt / 6.0));
  const double span = p.move_end - p.move_start;
  const double progress = span == 0.0 ? 0.0 : std::clamp((s.height - p.move_start) / span, 0.0, 1.0);
  s.roll = p.roll0 + (p.roll1 - p.roll0) * progress;
  s.pitch = p.pitch0 + (p.pitch1 - p.pitch0) * progress;
  return s;
}

LiftState LiftPlan::evaluate(double t) const {
  if (phases_.empty() || t >= end_time_) return current_;
  if (t <= 0.0) return stateIn(phases_.front(), 0.0);
  // The last phase starting at or before t.
  const auto it =
      std::upper_bound(phases_.begin(), phases_.end(), t, [](double time, const Phase& p) { return time < p.start; });
  const Phase& p = *std::prev(it);
  return stateIn(p, t - p.start);
}

void requireLiftSamplesWithinLimit(const LiftPlan& plan, double rate, const std::string& where) {
  const std::vector<double>& ends = plan.segmentEndTimes();
  std::size_t longest = 0;
  double longest_s = 0.0;
  for (std::size_t s = 0; s < ends.size(); ++s) {
    const double length = ends[s] - (s == 0 ? 0.0 : ends[s - 1]);
    if (length > longest_s) longest = s, longest_s = length;
  }
  requireWithinLimit(trajectorySamples(), plan.duration() * rate, where,
                     numberText(plan.duration()) + " s of profile (segment " + std::to_string(longest + 1) + ": " +
                         numberText(longest_s) + " s) at " + numberText(rate) + " Hz",
                     "; a larger jerk, acceleration or speed shortens a move, a lower rate gives fewer samples");
}

PoseTrajectory sampleLiftProfile(const LiftProfile& profile, double rate, double base_height) {
  if (!(std::isfinite(rate) && rate > 0.0))
    throw InputError("lift profile \"" + profile.name + "\": sample rate: got " + number(rate) + ", expected > 0 Hz");
  const LiftPlan plan(profile);
  const double T = plan.duration();
  requireLiftSamplesWithinLimit(plan, rate, "lift profile \"" + profile.name + "\"");
  PoseTrajectory trajectory;
  trajectory.origin = "lift profile " + profile.name;
  const auto last = static_cast<long>(std::floor(T * rate + 1e-9));
  for (long k = 0; k <= last; ++k) trajectory.times.push_back(static_cast<double>(k) / rate);
  // End exactly at the profile's end: replace a last sample within rounding of it, else append one.
  if (T - trajectory.times.back() > 1e-9 / rate)
    trajectory.times.push_back(T);
  else
    trajectory.times.back() = std::max(T, trajectory.times.back());
  for (const double t : trajectory.times) {
    const LiftState s = plan.evaluate(t);
    trajectory.poses.push_back(makePose(0.0, 0.0, base_height + s.height, s.roll, s.pitch, 0.0));
  }
  return trajectory;
}

Paper002Test paper002Test(int test, int speed_index, double speed, const Paper002Options& o) {
  if (test < 1 || test > 6) throw InputError("paper 002 test: got test " + std::to_string(test) + ", expected 1..6");
  if (speed_index < 1 || speed_index > 3)
    throw InputError("paper 002 test: got speed index " + std::to_string(speed_index) + ", expected 1..3 (V1..V3)");
  if (!(speed > 0.0) || !std::isfinite(speed))
    throw InputError("paper 002 test: speed: got " + number(speed) + ", expected a number > 0 [m/s]");
  static const char* const kKinds[3] = {"unloaded", "loaded", "tilted"};
  Paper002Test t;
  t.test = test;
  t.speed_index = speed_index;
  t.loaded = test >= 3;
  t.up = test % 2 == 1;
  const bool tilted = test >= 5;
  LiftProfile& p = t.profile;
  p.name = "test" + std::to_string(test) + "_" + kKinds[(test - 1) / 2] + (t.up ? "_up" : "_down") + "_V" +
           std::to_string(speed_index);
  p.start_height = t.up ? o.low : o.high;
  p.start_roll = tilted ? o.tilt_roll : 0.0;
  p.start_pitch = tilted ? o.tilt_pitch : 0.0;
  p.segments = {LiftHold{o.hold_before},
                LiftMove{t.up ? o.high : o.low, speed, o.acceleration, o.jerk, p.start_roll, p.start_pitch},
                LiftHold{o.hold_after}};
  return t;
}

std::vector<Paper002Test> paper002Tests(double v1, double v2, double v3, const Paper002Options& o) {
  if (!(v1 > 0.0 && v1 < v2 && v2 < v3 && std::isfinite(v3)))
    throw InputError("paper 002 tests: speeds: got V1 = " + number(v1) + ", V2 = " + number(v2) +
                     ", V3 = " + number(v3) + ", expected 0 < V1 < V2 < V3 [m/s]");
  const double speeds[3] = {v1, v2, v3};
  std::vector<Paper002Test> tests;
  for (int n = 1; n <= 6; ++n)
    for (int k = 1; k <= 3; ++k) tests.push_back(paper002Test(n, k, speeds[k - 1], o));
  return tests;
}

}  // namespace stewart
