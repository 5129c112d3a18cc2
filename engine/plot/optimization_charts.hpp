#pragma once
// The figures of a worst-case optimisation (paper 000), as backend-neutral
// charts: the objective over time of each sign's best motion beside the
// static estimate (the paper's Figure 2); per sign the motors' positions,
// velocities and accelerations as fractions of their limits, so legs and
// axes share one scale; Ipopt's objective per iteration of every run; and the
// peak value reached by every start; and the motor's torque against speed
// beside its catalogue curves.

#include <string>
#include <vector>

#include "engine/control/servo_drive.hpp"
#include "engine/dynamics/motor_duty.hpp"
#include "engine/optimization/motor_inputs.hpp"
#include "engine/optimization/worst_case.hpp"
#include "engine/plot/trajectory_charts.hpp"

namespace stewart {

// Files "<file_stem>_value.png", "<file_stem>_motion_<sign>_position.png",
// "..._velocity.png", "..._acceleration.png" per sign with a best run,
// "<file_stem>_history.png" and "<file_stem>_starts.png". `inputs` are the
// motor inputs the result was solved with (ids, limits, which motors move).
std::vector<Figure> worstCaseFigures(const MotorInputs& inputs, const WorstCaseResult& result,
                                     const std::string& file_stem, int max_points_per_series = 3000);

// "<file_stem>_motor.png": the motor's operating points over time, |torque|
// against |speed| in rpm (one trace per entry: its legend name and duty),
// under the axis motor's intermittent (S3) and continuous (S1) curves when
// the project names a motor, with each trace's RMS torque at its mean speed
// as a short horizontal mark.
struct DutyTrace {
  std::string name;
  const MotorDuty* duty;
};
Figure motorDutyFigure(const SerialAxis& axis, const std::vector<DutyTrace>& traces, const std::string& file_stem);

// "<file_stem>_leg_motor.png": for each entry (legend name, duty of one
// leg's cylinder) the motor's |torque| against |speed| over the motion, under
// the drive's peak torque k_t i_max up to its speed limit.
struct CylinderTrace {
  std::string name;
  const CylinderDuty* duty;
};
Figure legDriveFigure(const ElectricCylinderParams& drive, const std::string& drive_name,
                      const std::vector<CylinderTrace>& traces, const std::string& file_stem);

}  // namespace stewart
