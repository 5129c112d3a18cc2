#pragma once
// Worst-case motor torque and load cases by trajectory optimisation (paper
// 000, problem (2)): find the motion of all eight motors (the hexapod's six
// actuators and the serial axes 7 and 8, each a cubic B-spline of
// motor_inputs.hpp) that maximises the torque of one serial axis, or one load
// component (load_case.hpp), at its worst instant, subject to the stroke,
// velocity and acceleration limits of every motor and the joint cone limits,
// the model's motion limits and (limit_leg_forces) the legs' force limits.
//
// The max over time. A solve maximises the value at a fixed instant t*
// (options.peak_times, or knots spread over [0.25, 0.75] t_end by a turned
// van der Corput sequence, startSetups in worst_case.cpp; accelerations are
// piecewise linear, so inertial peaks fall on knots): max over motions of max over t equals
// max over t* of (max over motions of the value at t*), and each inner
// problem is smooth. When the solved motion peaks elsewhere on the
// verification grid (the value is only continuous in t: accelerations are
// piecewise linear), t* moves to that peak and the problem is solved again
// from the motion found (peak_search_rounds times at most), so that the
// value at t* is the motion's peak. The multi-start searches over starting
// instants and motions; the reported peak is the largest value on the dense
// verification grid.
//
// Constraints, enforced so that a check at verification density finds them
// held: the model's motion limits (the platform's pose range, velocity and
// acceleration per coordinate, and the Jacobian's condition bound) at the
// same instants as the cone angles, the stroke (and a bounded axis's range) through the B-spline's convex
// hull (every control point within the range; sufficient), the velocity
// through the hull of the derivative's quadratic B-spline (every derivative
// control point within the limit; sufficient), the acceleration exactly at
// the knots (it is piecewise linear between them), the cone angles at
// constraint_samples_per_span instants per knot span, with verification at
// verification_density times as many instants; instants where a cone or
// motion limit is exceeded by more than constraint_tolerance (relative) are added, the
// knot spans they lie in get twice the samples per round, and the problem is
// solved again (refinement_rounds times at most).
//
// Derivatives are exact: Eigen's AutoDiff through the leg-length and cone
// functions, the map from pose rates to actuator rates (inverted by the
// implicit function theorem), the serial-axes Newton-Euler of
// engine/dynamics/serial_chain.hpp and the legs' and platform's dynamics of
// engine/dynamics/leg_dynamics.hpp (the leg forces). The solver is Ipopt (MUMPS,
// limited-memory Hessian).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/model/model.hpp"
#include "engine/optimization/load_case.hpp"
#include "engine/optimization/motor_inputs.hpp"

namespace stewart {

struct WorstCaseObjective {
  enum class Kind { AxisTorque, Load };
  Kind kind = Kind::AxisTorque;
  int axis = 0;   // serial axis (AxisTorque): its joint torque at the axis side, reflected drive inertia included
  LoadCase load;  // (Load)

  std::string label() const;  // "axis7", "axis8" or "load:NAME"
  const char* unit() const;   // "N m" or "N"
};

// "axis7", "axis8" (serial axis k is "axis" 7 + k) or "load:NAME" (one of
// load_cases). Throws InputError naming `field`, the text and the choices.
WorstCaseObjective parseWorstCaseObjective(const Model& model, const std::vector<LoadCase>& load_cases,
                                           const std::string& text, const std::string& field);

struct WorstCaseOptions {
  int control_points = 30;           // N per motor (paper 000: 30)
  double t_end = 5.0;                // s (paper 000: 5 s for axis 7, 3 s for axis 8)
  int starts = 1;                    // K per sign (solved to the end)
  std::uint64_t seed = 1;            // the random starting motions and the turn of the instants' sequence
  std::vector<int> signs = {1, -1};  // maximise +value, -value, or both (reported separately)
  std::vector<double> peak_times;    // s: t* of start k (k < size, used as given), else the default above
  bool move_hexapod = true;          // false: legs held at neutral
  std::vector<bool> move_axes;       // one per serial axis; empty = all move
  int constraint_samples_per_span = 2;
  int verification_density = 10;  // verification grid: this many times the constraint samples
  int refinement_rounds = 3;
  int peak_search_rounds = 3;
  double constraint_tolerance = 1e-6;  // relative: violation / limit (stroke: / stroke range)
  int max_iterations = 1000;           // Ipopt iterations per solve
  double tolerance = 1e-7;             // Ipopt's tol (the objective is scaled by the static estimate)
  double max_wall_time_s = 0.0;        // per solve; 0 = no limit
  // Stall stop of each solve (status "STALLED", counted as converged): the
  // best feasible value has improved by at most stall_tolerance (relative to
  // the larger of the value and the static estimate)
  // over the last stall_iterations iterations and no iterate of that window
  // went beyond it by more. 0 iterations = off (run to tolerance or limit).
  int stall_iterations = 50;
  double stall_tolerance = 1e-5;
  // Screening (0 = off): screening_starts starting motions per sign, each
  // solved for screening_iterations iterations only (no refinement, no move
  // of t*); the `starts` of each sign that reached the largest value at their
  // t* go on from where they stopped to a full solve. Where local optima are
  // many (the example's axis 8: 24 full starts reach 8 different peaks) this
  // tries many more starting motions and instants for the same time.
  int screening_starts = 0;
  int screening_iterations = 30;
  // Solves run at once, each start and sign in its own process
  // (engine/core/process_pool.hpp; MUMPS is not thread-safe); 0 = one per
  // core this process may use. The results do not depend on it. A derivative
  // test or an Ipopt log runs the solves one after another, in this process.
  int workers = 0;
  // Also bound the legs' forces (the inverse dynamics with the legs' masses)
  // at the path instants by the actuator model of
  // engine/control/actuator_model.hpp: |f| <= max_force, the side in the
  // direction of motion derated linearly to zero at max_velocity, so that
  // the worst case is one the actuators can deliver. Paper 000's problem
  // bounds only stroke, velocity and acceleration (false). No effect where
  // no leg has a max_force.
  bool limit_leg_forces = true;
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  // Test support: run Ipopt's first-order derivative checker before each
  // solve and write Ipopt's output (print level ipopt_print_level) to ipopt_log.
  bool derivative_test = false;
  std::filesystem::path ipopt_log;
  int ipopt_print_level = 5;
};

// The static estimate of paper 000, eq. (1): M = alpha I + M_L, with I the
// inertia about the axis of everything it turns (reflected drive inertia
// included) and M_L the largest gravity torque over the axis angle, the
// hexapod at home and the other axes at 0. For a load case: only the value
// at rest in the neutral configuration (gravity), as a reference.
struct StaticEstimate {
  bool applies = false;  // true for an axis torque
  double alpha = 0.0;    // rad/s^2: the axis's acceleration limit
  double inertia = 0.0;  // kg m^2
  double load = 0.0;     // N m: M_L
  double value = 0.0;    // N m: alpha I + M_L (axis); the value at rest (load case)
};
StaticEstimate staticEstimate(const Model& model, const WorstCaseObjective& objective, const Vec3& gravity);

struct IpoptIterate {
  int iteration = 0;
  double objective = 0.0;  // the maximised value (sign applied, unscaled): N m or N
  double primal_infeasibility = 0.0;
  double dual_infeasibility = 0.0;
  double barrier = 0.0;  // mu
  double step = 0.0;     // primal step length
};

struct SolveStatistics {
  // Ipopt's SolverReturn, e.g. "SUCCESS", "MAXITER_EXCEEDED", or "STALLED"
  // (WorstCaseOptions::stall_iterations)
  std::string status;
  bool converged = false;  // SUCCESS, STOP_AT_ACCEPTABLE_POINT or STALLED
  int iterations = 0;
  int objective_evaluations = 0;
  int gradient_evaluations = 0;
  int constraint_evaluations = 0;
  int jacobian_evaluations = 0;
  double wall_time_s = 0.0;
};

// A limit a motion reaches: within 0.1 % of it (stroke: of the stroke range).
struct ActiveLimit {
  std::string motor;  // MotorInput::id, e.g. "leg3"
  std::string limit;  // "stroke_min", "stroke_max", "range_min", "range_max", "velocity", "acceleration",
                      // "lower_cone", "upper_cone"; motor "platform": "x_min", "yaw_max", "yaw_velocity",
                      // "z_acceleration", ..., "condition_number" (the motion limits); a leg
                      // also "force", "force_speed" (limit_leg_forces)
  double first_s = 0.0, last_s = 0.0;  // first and last time at the limit
  double fraction = 0.0;               // of the verification samples at the limit
  bool at_peak = false;                // at the limit at the peak instant
};

// A motion sampled on a grid, evaluated by the double-precision inverse
// dynamics of engine/dynamics/inverse_dynamics.hpp (forward kinematics,
// twist from the actuator Jacobian): independent of the optimiser's
// AutoDiff path.
struct MotionSamples {
  std::vector<double> time;                          // s
  Eigen::MatrixXd position, velocity, acceleration;  // samples x motors: m or rad, per s, per s^2
  std::vector<Pose> poses;                           // platform, base frame
  Eigen::MatrixXd axis_torques;                      // samples x serial axes, N m at the axis side
  Eigen::MatrixXd lower_cone, upper_cone;            // samples x legs, rad
  Eigen::MatrixXd twist, twist_dot;                  // samples x 6: (v, w) and (a, alpha), base frame
  std::vector<double> condition;                     // the Jacobian's condition number (NaN unless bounded)
  // samples x legs: the force each leg's actuator must deliver (N along the
  // leg, or N m about a crank; the inverse dynamics with the legs' masses).
  // Paper 000's problem does not bound it: compare with the actuators' max_force.
  Eigen::MatrixXd leg_forces;
  std::vector<double> value;  // the objective's quantity (no sign): N m or N
  // Load case only (else empty): the acceleration of the load point (a point
  // fixed in the load frame) and the angular acceleration of that frame's
  // body, without gravity, and gravity, all in the load frame.
  Eigen::MatrixXd point_acceleration, angular_acceleration, gravity;  // samples x 3: m/s^2, rad/s^2, m/s^2
  // Load case only: the whole wrench through the cut, about the point, in the
  // load frame (fx, fy, fz [N], mx, my, mz [N m]); `value` is one column of it.
  Eigen::MatrixXd load_wrench;      // samples x 6
  std::vector<int> failed_samples;  // forward kinematics failed (values NaN there)
};
MotionSamples sampleMotion(const Model& model, const MotorInputs& inputs, const Eigen::MatrixXd& control,
                           const WorstCaseObjective& objective, const std::vector<double>& times, const Vec3& gravity);

struct LimitCheck {
  double max_relative_violation = 0.0;  // 0 if every limit holds
  std::string worst;  // e.g. "leg 2 velocity 0.6000012 m/s above 0.6 m/s at t = 1.234 s"; empty if none
  // s: samples where a path constraint (a joint cone or a motion limit) is exceeded beyond the tolerance
  std::vector<double> path_violation_times;
  std::vector<ActiveLimit> active;
};
// leg_forces: also the legs' forces against the actuator model's force and
// force-speed limits (limit "force", or "force_speed" where the side in the
// direction of motion is derated; the bound named is max_force).
LimitCheck checkLimits(const Model& model, const MotorInputs& inputs, const MotionSamples& samples, double tolerance,
                       double peak_time, bool leg_forces = false);

// One solve: one start, one sign.
struct WorstCaseRun {
  int start = 0;                      // 0-based
  int sign = 1;                       // +1: maximise the value, -1: maximise its negative
  double peak_instant_s = 0.0;        // t*
  SolveStatistics solve;              // summed over the refinement rounds
  std::vector<IpoptIterate> history;  // every iteration of every round, renumbered consecutively
  int refinements = 0;                // re-solves after the verification added cone samples
  int peak_moves = 0;                 // re-solves after t* moved to the motion's peak
  int constraint_samples = 0;         // path-constraint instants of the last round
  // The point returned: Ipopt's final iterate if it converged and is
  // feasible, else the best feasible point evaluated (best_iterate = true);
  // feasible = false if no feasible point was found.
  bool best_iterate = false;
  bool feasible = false;
  double optimiser_value = 0.0;  // value at t* (optimiser's evaluation), no sign applied
  double peak_value = 0.0;       // most extreme value in the sign's direction on the verification grid
  double peak_time_s = 0.0;
  LimitCheck limits;        // at the verification grid
  Eigen::MatrixXd control;  // N x motors
  bool ok() const { return solve.converged && feasible; }
};

struct WorstCaseSign {
  int sign = 1;
  // Index into WorstCaseResult::runs of the feasible run (verified on the
  // grid) with the most extreme peak, converged or not; -1 if none is feasible.
  int best_run = -1;
  MotionSamples motion;  // of the best run, on the verification grid
  // Spread of peak_value over the runs that converged to a feasible point.
  int converged_runs = 0;
  double best = 0.0, worst = 0.0, median = 0.0;
};

struct WorstCaseResult {
  std::string objective;  // label
  std::string unit;       // "N m" or "N"
  StaticEstimate static_estimate;
  WorstCaseOptions options;
  std::vector<WorstCaseRun> runs;  // sign-major: every start of the first sign, then the second
  // With screening: every screening solve, sign-major (runs then holds the
  // continued solves; WorstCaseRun::start is the screening start's index).
  std::vector<WorstCaseRun> screening;
  std::vector<WorstCaseSign> signs;  // in options.signs order
  // Every sign has a feasible best run and at least one start that
  // converged to a feasible point (the best may be another, unconverged one:
  // its motion is verified, so the worst case is at least that).
  bool ok = false;
  std::string message;  // one line: the peaks, or what failed
  double wall_time_s = 0.0;
};

// Called with the fraction done in [0, 1].
using WorstCaseProgress = std::function<void(double fraction)>;

// Solves every start of every sign. Throws InputError for bad options (N < 7,
// t_end <= 0, starts < 1, no moving motor, an objective the model does not
// have); a failed or unconverged solve is a status in the result. Cancelling
// (cancel set) stops the current solve and skips the rest.
WorstCaseResult solveWorstCase(const Model& model, const WorstCaseObjective& objective,
                               const WorstCaseOptions& options = {}, const WorstCaseProgress& progress = {},
                               const std::atomic<bool>* cancel = nullptr);

}  // namespace stewart
