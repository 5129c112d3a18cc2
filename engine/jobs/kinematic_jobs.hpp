#pragma once
// Internal to the job runner (engine/jobs/run.cpp): the ik, workspace and trajectory jobs.

#include <filesystem>

#include "engine/jobs/run.hpp"

namespace stewart {

struct JobContext {
  const Project& project;
  const JobSpec& job;
  const std::filesystem::path& out_dir;
  const ProgressFn& progress;

  void report(double fraction) const {
    if (progress) progress(job.name, fraction);
  }
  // Path of an output file in out_dir; throws InputError if it is one of the
  // project's inputs or not a regular file (checkOutputPath), so a run can
  // never overwrite what it reads, and std::logic_error if the job did not
  // plan that name (plannedOutputFiles), so the load-time collision check
  // covers everything a job writes.
  std::filesystem::path outputFile(const std::string& file_name) const;
  // The project's trajectory `name`, or nullptr after marking the outcome
  // "skipped" when its optional source file is absent ("if_missing": "skip").
  const TrajectorySpec* trajectoryToRun(const std::string& name, JobOutcome& outcome) const;
};

// IK over the job's poses: <job>_ik.csv and pose/limit/velocity metrics.
void runIkJob(const JobContext& context, const IkJobSpec& spec, JobOutcome& outcome);

// Position or orientation workspace: <job>_workspace.csv and volume/box/limit metrics.
void runWorkspaceJob(const JobContext& context, const WorkspaceJobSpec& spec, JobOutcome& outcome);
// `<job>_envelope.csv`, the envelope as flat metrics and as tables.envelope.
void runEnvelopeJob(const JobContext& context, const EnvelopeJobSpec& spec, JobOutcome& outcome);

// Builds, checks and writes one trajectory: <job>_trajectory.csv and range/limit metrics.
// Status "skipped" when its optional source file is absent.
void runTrajectoryJob(const JobContext& context, const TrajectoryJobSpec& spec, JobOutcome& outcome);

}  // namespace stewart
