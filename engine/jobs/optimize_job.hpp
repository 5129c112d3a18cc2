#pragma once
// Internal to the job runner (engine/jobs/run.cpp): the optimize job.

#include "engine/jobs/kinematic_jobs.hpp"

namespace stewart {

// Paper 000's worst case (engine/optimization/worst_case.hpp) for one serial
// axis's torque or one load case: <job>_<sign>_trajectory.csv per sign with a
// result, <job>_runs.csv, <job>_history.csv, for a load case
// <job>_load_case.json; metrics beside the static estimate, "tables" (runs
// and active limits) in results.json, the value/motion/history/starts figures.
// Status "failed" unless every sign's best run converged to a feasible point.
void runOptimizeJob(const JobContext& context, const OptimizeJobSpec& spec, JobOutcome& outcome);

}  // namespace stewart
