#pragma once
// Conditioning of sampled pose trajectories before they drive a platform:
// resampling, zero-phase low-pass filtering, mean and trend removal, cropping,
// and scaling a motion down until it fits the platform's limits.
//
// Convention: every function takes the trajectory by const reference and
// returns a new one; the input is never modified. `origin` is kept and a short
// note of the operation is appended ("... | resampled 100 Hz").
//
// Orientation coordinates. Resampling, filtering and mean/trend removal work
// per coordinate on x, y, z and on the roll, pitch and yaw angles *unwrapped*
// over time: each angle is shifted by a multiple of 2 pi so that it never
// jumps by more than pi between consecutive samples, starting from the first
// sample's value as given. So a yaw that crosses +-pi moves on smoothly
// (3.1, 3.2, ...) instead of jumping to -3.1, and the output angles are
// continuous and may leave (-pi, pi]; consumers that difference poses over
// time (actuatorTrajectory) need exactly that. The rpy chart is smooth away
// from pitch = +-pi/2 (gimbal lock), which no platform of the three families
// reaches; rotations are therefore interpolated and filtered accurately as
// long as |pitch| stays clear of pi/2 (the spline error grows with the rpy
// rates, which diverge there).
//
// Errors: bad parameters or unusable trajectories throw ConditioningError (an
// InputError) naming the function, the parameter and its value.

#include <limits>
#include <optional>
#include <string>

#include "engine/core/error.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/model/model.hpp"
#include "engine/trajectory/pose_trajectory.hpp"
#include "engine/trajectory/trajectory_limits.hpp"

namespace stewart {

// What the functions below throw: an InputError whose what() is
// "<function>: <parameter> <detail>", e.g. "lowPassZeroPhase: cutoff_hz 50 Hz
// must be below the Nyquist frequency 25 Hz of its input (sample step 0.02 s)".
// parameter() names the argument at fault, or is empty when the input
// trajectory itself is (too few samples, uneven sampling); a caller that knows
// where the argument came from (a conditioning step of a project file) names
// that field instead and adds detail().
class ConditioningError : public InputError {
 public:
  ConditioningError(const std::string& function, std::string parameter, std::string detail)
      : InputError(function + ": " + (parameter.empty() ? "" : parameter + " ") + detail),
        parameter_(std::move(parameter)),
        detail_(std::move(detail)) {}
  const std::string& parameter() const { return parameter_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string parameter_, detail_;
};

// Samples at t0 + k / rate_hz (k = 0, 1, ...) for every such time up to the
// last input time (a time within 1e-9 of a step past it counts as the last).
// Each of the six coordinates (angles unwrapped, see above) is interpolated by
// a cubic spline with not-a-knot end conditions (as scipy's CubicSpline): C2,
// exact for cubics, interpolation error about (5/384) h^4 max|f''''| for input
// step h: relative to a sine's amplitude 2e-7 at 100 samples per period, 2e-6
// at 60 (the tests measure 6e-8 at ~110 irregular samples per period). Two input
// samples interpolate linearly, three by the parabola through them. Needs at
// least two samples with strictly increasing finite times.
PoseTrajectory resample(const PoseTrajectory& trajectory, double rate_hz);

// Zero-phase Butterworth low-pass (filtfilt): a cascade of order/2 biquads
// (bilinear transform with the cutoff prewarped, so the digital response is
// exactly Butterworth at cutoff_hz), run forward and then backward over each
// coordinate (angles unwrapped). The magnitude response is therefore the
// square of the Butterworth one: |H(f)|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^(2 order)),
// i.e. 0.5 (-6.02 dB) at the cutoff, with no phase shift at any frequency.
// Edges: as scipy's filtfilt, the signal is extended at both ends by odd
// reflection (2 x[0] - x[k]) over 3 settling lengths of the filter (samples
// for the slowest pole to decay to 1 %, capped at n - 1), and each pass starts
// from the filter's steady state for the first padded value, so the ends do
// not droop and a linear ramp passes unchanged. Needs uniform sampling (every
// step within 1e-6 relative of the mean step; else InputError "... resample
// first"), at least 3 samples, 0 < cutoff_hz < fs / 2 and an even order from
// 2 to 8.
PoseTrajectory lowPassZeroPhase(const PoseTrajectory& trajectory, double cutoff_hz, int order = 2);

// Subtracts the mean of each coordinate (angles unwrapped) over all samples and
// adds the corresponding coordinate of `centre`: the result's mean is `centre`.
PoseTrajectory removeMean(const PoseTrajectory& trajectory, const Pose& centre);

// Subtracts the least-squares straight line a + b t of each coordinate (angles
// unwrapped, fitted over the samples' times) and adds back `centre` if given,
// else the coordinate's mean (only the drift is removed). Afterwards each
// coordinate's least-squares line is the constant centre (or mean).
PoseTrajectory removeTrend(const PoseTrajectory& trajectory, const std::optional<Pose>& centre = std::nullopt);

// The samples with t_begin <= t <= t_end (with 1e-9 relative tolerance at the
// bounds). A window that reaches past the data is clipped to it. Throws if
// t_begin > t_end, a bound is not finite, the window lies entirely outside the
// data, or it holds no sample. rebase_time shifts the times so the first kept
// sample is at t = 0.
PoseTrajectory crop(const PoseTrajectory& trajectory, double t_begin, double t_end, bool rebase_time = true);

struct ScaleToFitResult {
  PoseTrajectory trajectory;  // the scaled trajectory (the input itself when scale == 1)
  double scale = 1.0;         // s in (0, 1]
  int samples_checked = 0;    // samples verified within limits at s and at s (1 + margin): every sample
  int ik_evaluations = 0;     // IK solves spent in total (bisection and verification)
  // The limit that stops a larger scale: the first violated limit of the
  // first (in time) failing sample at the bisection's upper bound, within
  // `tolerance` of s (1 + margin). Either an IK limit (`binding`: stroke or
  // crank range, a joint cone, a leg that cannot close, ...; a "position"
  // limit) or an actuator's velocity or acceleration limit (`rate_binding`,
  // kind Velocity or Acceleration, or PoseVelocity or PoseAcceleration with
  // the pose coordinate in `actuator`; value and bound signed, one sample). Both
  // empty when scale == 1.
  std::optional<LimitViolation> binding;
  std::optional<TrajectoryViolation> rate_binding;
  int binding_sample = -1;                                         // index of that sample
  double binding_time = std::numeric_limits<double>::quiet_NaN();  // s

  // "position" (an IK limit), "velocity", "acceleration", "pose_velocity" or
  // "pose_acceleration"; "" when nothing binds.
  std::string bindingKind() const;
  // The binding limit in words, e.g. "leg 1 lower joint cone angle 0.6981 rad
  // (40.000 deg) above max ..." or "leg 2 velocity -0.600000 m/s beyond
  // +-0.600000 m/s"; "" when nothing binds.
  std::string describeBinding() const;
};

// Largest s in (0, 1] such that the motion scaled by s about `centre` is
// within the limits at every sample, with a margin: the motion must stay
// within the limits even when scaled by s (1 + margin). The limits are every
// IK limit (inverseKinematics().withinLimits(): stroke or crank range, joint
// cones, closure, the motion limits' pose range and condition bound, ...)
// and, for three samples or more, each actuator's velocity and acceleration
// limit (ActuatorLimits; 0 = not limited) and the motion limits' platform
// velocity and acceleration (on platformMotionFromStencil's twist), on the
// rates that actuatorTrajectory computes from the scaled poses (three-point
// differences of the IK values, as the limit check of a built trajectory
// sees them). Velocities and accelerations grow about linearly with the
// scale, so a rate-bound result moves at about limit / (1 + margin); exactly,
// the result enlarged by (1 + margin) reaches the limit.
//
// Scaling by u: positions c + u (p - c); rotations R_c exp(u r)
// with r the rotation vector of R_c^T R (the rotation relative to the centre
// orientation, in the centre's frame). For families that hold a rotational
// coordinate fixed (the 3-RSS lift's yaw) rotations are scaled linearly in
// unwrapped rpy instead, so held coordinates stay exactly zero. Times are
// never changed: only the amplitude is scaled.
//
// Search: bisection on the scale u = s (1 + margin) over (0, 1 + margin],
// assuming the set of fitting scales is an interval [0, u*] (true when every
// limit value moves monotonically away from the centre along the scaled
// motion, which holds for the limits of all three families in practice;
// actuator rates are nearly proportional to u). The
// assumption is checked: the trajectory is verified at s and at s (1 + margin)
// over every sample; if a sample fails, the search continues below it. Stops
// when the bracket is narrower than `tolerance` (absolute, in scale). If the
// motion fits at 1 + margin it is returned unchanged with s = 1. Throws
// InputError if the centre itself violates a limit (naming the violation), for
// a negative or non-finite margin, a tolerance outside (0, 0.01], or an empty
// trajectory. Output angles are unwrapped, starting within pi of the centre's.
ScaleToFitResult scaleToFit(const Model& model, const PoseTrajectory& trajectory, const Pose& centre, double margin,
                            double tolerance = 1e-9);

}  // namespace stewart
