#pragma once
// CSV, JSON and metrics of a worst-case optimisation (paper 000, problem (2);
// engine/optimization/worst_case.hpp), shared by the optimize job and (later)
// the GUI so that every front end reports the same fields. Starts are
// numbered from 1 in every output; signs are the words "positive" (+1,
// maximise the value) and "negative" (-1, maximise its negative).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/control/servo_drive.hpp"
#include "engine/dynamics/motor_duty.hpp"
#include "engine/jobs/worst_case_simulation.hpp"
#include "engine/model/model.hpp"
#include "engine/optimization/motor_inputs.hpp"
#include "engine/optimization/worst_case.hpp"

namespace stewart {

// "positive" for +1, "negative" for -1.
const char* signWord(int sign);

// The unit as a key suffix: "N m" -> "N_m", "N" -> "N".
std::string unitKeySuffix(const std::string& unit);

// One row per sample of a sign's best motion: t_s; per motor (MotorInputs
// order) position, velocity and acceleration (<id>_m, <id>_m_per_s,
// <id>_m_per_s2 or _rad...); <axis id>_torque_N_m of every serial axis;
// value_<u>; for a load case also the wrench (fx_N .. mz_N_m), the point's
// acceleration (ax_m_per_s2 ..), the angular acceleration (alphax_rad_per_s2
// ..) and gravity (gx_m_per_s2 ..), all in the load frame; with a motor duty
// (an axis objective: worstCaseMotorDuties, on the same samples) the objective
// axis's motor speed and torque, motor side (<axis id>_motor_rpm,
// <axis id>_motor_torque_N_m). Written atomically; InputError if it cannot
// be written.
void writeWorstCaseMotionCsv(const Model& model, const MotorInputs& inputs, const WorstCaseObjective& objective,
                             const MotionSamples& motion, const std::filesystem::path& path,
                             const MotorDuty* duty = nullptr);

// One object per run (sign-major, as WorstCaseResult::runs): sign, start,
// peak_instant_s, ipopt_status, converged, feasible, best_iterate, iterations,
// the four evaluation counts, wall_time_s, optimiser_value_<u>, peak_value_<u>,
// peak_time_s, max_relative_violation, worst_violation, refinements,
// peak_moves (re-solves after t* moved to the motion's peak),
// constraint_samples.
nlohmann::json worstCaseRunsTable(const WorstCaseResult& result);

// The largest |force| any leg's actuator must deliver over a motion
// (MotionSamples::leg_forces); leg -1 if none is finite.
struct PeakLegForce {
  double force = 0.0;  // N or N m, signed
  int leg = -1;        // 0-based
  double time_s = 0.0;
};
PeakLegForce peakLegForce(const MotionSamples& motion);
// <sign>_peak_leg_force_N (or _N_m), _peak_leg_force_time_s, _peak_leg_force_leg
// (1-based) and, for a limited actuator, _leg_force_margin (1 - |force| / max_force).
void legForceMetrics(const Model& model, const PeakLegForce& peak, const std::string& sign_prefix,
                     nlohmann::json& metrics, nlohmann::json& units);
// "; positive: leg 3 needs 3.12e+04 N at 1.85 s, above its 2e+04 N (...)" per sign whose
// best motion asks a leg for more than its max_force; "" if none does.
std::string legForceVerdict(const Model& model, const WorstCaseResult& result);

// The legs' electric cylinders over each sign's best motion (cylinderDuty):
// per sign the leg with the least torque margin, and the largest RMS torque
// and speed over the legs.
struct SignLegDrive {
  int sign = 1;
  int leg = -1;                                                   // 0-based: the least torque margin
  CylinderDuty duty;                                              // of that leg
  double rms_torque = 0.0, peak_speed = 0.0, speed_margin = 0.0;  // worst over the legs
};
std::vector<SignLegDrive> legDriveDuties(const ElectricCylinderParams& drive, const WorstCaseResult& result);
// <sign>_leg_motor_peak_torque_N_m, _leg_motor_peak_torque_leg (1-based),
// _leg_motor_peak_torque_time_s, _leg_motor_rms_torque_N_m,
// _leg_motor_peak_speed_rpm, _leg_drive_torque_margin, _leg_drive_speed_margin.
void legDriveMetrics(const std::vector<SignLegDrive>& duties, nlohmann::json& metrics, nlohmann::json& units);
// "; leg drives: negative 84.1 N m (leg 3) of their 100.8 N m, 1790 rpm of 2190 rpm" for the sign
// with the least torque margin ("above" where a margin is negative); "" without duties.
std::string legDriveVerdict(const ElectricCylinderParams& drive, const std::vector<SignLegDrive>& duties);

// One row per screening solve (WorstCaseOptions::screening_starts): start
// (1-based), sign, peak_instant_s, value_at_instant_<u> (the value at t* it
// reached, feasible or not), iterations, wall_time_s, continued (one of the
// starts solved to the end). Empty without screening.
nlohmann::json worstCaseScreeningTable(const WorstCaseResult& result);

// {"positive": [ActiveLimit objects of the sign's best run], ...}.
nlohmann::json worstCaseActiveLimits(const WorstCaseResult& result);

// The runs table as CSV, one row per run in the column order above.
void writeWorstCaseRunsCsv(const WorstCaseResult& result, const std::filesystem::path& path);

// Every Ipopt iteration of every run: sign, start, iteration, objective_<u>,
// primal_infeasibility, dual_infeasibility, barrier, step.
void writeWorstCaseHistoryCsv(const WorstCaseResult& result, const std::filesystem::path& path);

// A load case for a finite-element analysis: the load case (name, cut, frame,
// point, component, unit, note, description), gravity in the base frame, the
// value at rest and, per sign, the peak value and time, the whole wrench at
// the peak, the point's acceleration, the angular acceleration and gravity in
// the load frame at the peak. Only for a load-case objective.
nlohmann::json loadCaseDocument(const WorstCaseObjective& objective, const WorstCaseResult& result);

// The same load case at one sign's peak as an Abaqus/CalculiX include of
// concentrated loads on the structure that supports the cut (the platform
// under the turntable, the turntable under the roll axis): the reaction of the
// carried body, minus the wrench, in the load frame's axes. Forces go on the
// node set LOAD_POINT (dofs 1-3; the model puts that node at the load point)
// and moments on LOAD_ROTATION (dofs 1-3: the ROT NODE of a CalculiX *RIGID
// BODY whose REF NODE is LOAD_POINT; in Abaqus dofs 4-6 of the reference
// point); the peak's time, the wrench and the part's accelerations are in the
// comment lines. Empty if the sign found no feasible motion.
std::string loadCaseInclude(const WorstCaseObjective& objective, const WorstCaseResult& result, int sign);

// Flat metrics with unit-suffixed keys and their units: the static estimate,
// per sign the peak, its time, the ratio to the static estimate, the spread
// over the starts and Ipopt's status of the best run, where the platform is
// at the peak (offset from home per coordinate, the Jacobian's condition
// number), and totals over runs.
void worstCaseMetrics(const Model& model, const WorstCaseResult& result, nlohmann::json& metrics,
                      nlohmann::json& units);

// Motor-side duty of the objective's axis (axis-torque objectives only; empty
// otherwise) for each sign's best motion (engine/dynamics/motor_duty.hpp).
struct SignDuty {
  int sign = 1;
  MotorDuty duty;
};
std::vector<SignDuty> worstCaseMotorDuties(const Model& model, const MotorInputs& inputs,
                                           const WorstCaseObjective& objective, const WorstCaseResult& result);

// Flat metrics of the duties: per sign <sign>_motor_peak_torque_N_m,
// _motor_rms_torque_N_m, _motor_peak_speed_rpm, _motor_mean_speed_rpm and,
// with a motor in the project, _motor_intermittent_margin,
// _motor_continuous_margin, _motor_speed_margin (_motor_brake_margin when
// held); motor (its name) and motor_pass over the signs.
void motorDutyMetrics(const std::vector<SignDuty>& duties, nlohmann::json& metrics, nlohmann::json& units);
// One row per sign: the figures above and the verdict.
nlohmann::json motorDutyTable(const std::vector<SignDuty>& duties);

// Each sign's best motion followed in the Bullet simulation with all eight
// motors (engine/jobs/worst_case_simulation.hpp); none for a load case.
struct SignSimulation {
  int sign = 1;
  WorstCaseSimulation simulation;
};
std::vector<SignSimulation> worstCaseSimulations(const Model& model, const MotorInputs& inputs,
                                                 const WorstCaseObjective& objective, const WorstCaseResult& result,
                                                 const Vec3& gravity);
// <sign>_simulated_status, _peak_N_m, _peak_difference, _rms_difference,
// _largest_difference, _saturated_samples, _max_axis_error_rad.
void simulationMetrics(const std::vector<SignSimulation>& simulations, nlohmann::json& metrics, nlohmann::json& units);
// One object per sign: status, message, the delivered and inverse-dynamics
// peaks and their times, the differences, following errors, saturated steps,
// the largest leg command and the loop drift.
nlohmann::json simulationTable(const std::vector<SignSimulation>& simulations);
// "; simulated with all motors: <sign> peak ... N m (+x.x % of the inverse
// dynamics)[, actuators at their limit in n of m steps]" for the sign
// furthest from the inverse dynamics; "" without simulations.
std::string simulationVerdict(const std::vector<SignSimulation>& simulations);

// One line: "axis7: +2345 N m at 2.48 s, -2290 N m at 2.51 s; static estimate
// 1523 N m (x1.54); 3 starts per sign all converged", or what failed.
std::string worstCaseSummary(const WorstCaseResult& result);

}  // namespace stewart
