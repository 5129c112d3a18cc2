#pragma once
// The files a job writes into its results folder, computed from the job's
// specification alone, so that a project is checked at load (two jobs writing
// one name, a job writing results.json) and the runner can refuse to write a
// name it did not plan (JobContext::outputFile): the check and what is written
// cannot drift apart.

#include <string>
#include <vector>

#include "engine/jobs/job_spec.hpp"
#include "engine/model/model.hpp"
#include "engine/trajectory/trajectory_spec.hpp"

namespace stewart {

// Every name the job may write (figures included; a job that writes fewer,
// a failed solve or --no-figures, writes a subset), in a stable order.
// Names are plain file names in the results folder; a render job's frames
// folder is its one name.
std::vector<std::string> plannedOutputFiles(const JobSpec& job, const Model& model,
                                            const std::vector<TrajectorySpec>& trajectories);

// Names a run writes itself in a results folder: results.json, report.md and
// the folder lock (engine/core/folder_lock.hpp). No job may write them.
const std::vector<std::string>& reservedOutputNames();

// Throws InputError if two jobs, or one job twice, would write the same name,
// or a job would write a reserved one: "<source>: /jobs/1/name: job 'a_b'
// writes 'a_b_ik.csv', which job 'a/b' (/jobs/0/name) also writes; ...".
// Job i of `jobs` is at <jobs_pointer>/i of the project file.
void checkOutputNames(const std::vector<JobSpec>& jobs, const Model& model,
                      const std::vector<TrajectorySpec>& trajectories, const std::string& source,
                      const std::string& jobs_pointer);

}  // namespace stewart
