#pragma once
// The runner of the `render` job kind (engine/jobs/job_spec.hpp RenderJobSpec):
// builds the job's trajectory, renders it with renderTrajectory and reports
// frames, sizes and timings as metrics. The engine cannot run render jobs
// itself (it has no renderer); programs that link stewart_media register this.

#include "engine/jobs/run.hpp"
#include "engine/scene/scene_builder.hpp"

namespace stewart::media {

// registerJobRunner("render", ...) with the runner below.
void registerRenderJobRunner();

void runRenderJob(const Project& project, const JobSpec& job, const std::filesystem::path& out_dir,
                  const ProgressFn& progress, JobOutcome& outcome);

}  // namespace stewart::media
