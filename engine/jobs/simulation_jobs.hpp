#pragma once
// Internal to the job runner (engine/jobs/run.cpp): the simulate and
// lift_study jobs.

#include "engine/jobs/kinematic_jobs.hpp"

namespace stewart {

// Simulates one trajectory: <job>_simulation.csv, tracking/effort metrics,
// figures. Status "failed" if the simulation diverges (the message says when
// and why), "skipped" when the trajectory's optional source is absent.
void runSimulateJob(const JobContext& context, const SimulateJobSpec& spec, JobOutcome& outcome);

// Paper 002's study: every listed lift_test trajectory simulated (loaded tests
// with the test payload), <job>_tables.csv with Tables 2-7, one CSV per run,
// "tables" in results.json, the speed/torque/power figures per test.
void runLiftStudyJob(const JobContext& context, const LiftStudyJobSpec& spec, JobOutcome& outcome);

}  // namespace stewart

namespace stewart {

// PID tuning of one actuator: relay + Ziegler-Nichols, ISE optimisation, and
// every gain set (starting, compared, tuned) evaluated side by side:
// <job>_gains.csv, "tables" in results.json, step/frequency/cost figures.
void runTuneJob(const JobContext& context, const TuneJobSpec& spec, JobOutcome& outcome);

}  // namespace stewart
