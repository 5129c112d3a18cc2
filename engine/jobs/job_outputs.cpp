#include "engine/jobs/job_outputs.hpp"

#include <map>
#include <set>

#include "engine/core/error.hpp"
#include "engine/core/folder_lock.hpp"
#include "engine/jobs/run.hpp"

namespace stewart {
namespace {

const TrajectorySpec* findByName(const std::vector<TrajectorySpec>& trajectories, const std::string& name) {
  for (const TrajectorySpec& t : trajectories)
    if (t.name == name) return &t;
  return nullptr;
}

void addAll(std::vector<std::string>& files, const std::string& stem, std::initializer_list<const char*> suffixes) {
  for (const char* suffix : suffixes) files.push_back(stem + suffix);
}

std::vector<std::string> simulateFiles(const std::string& stem, const Model& model) {
  std::vector<std::string> files{stem + "_simulation.csv"};
  addAll(files, stem, {"_tracking_error.png", "_efforts.png"});
  if (model.lift_drive) addAll(files, stem, {"_motor_speed.png", "_motor_torque.png"});
  addAll(files, stem,
         {"_power.png", "_pose_position.png", "_pose_orientation.png", "_joint_positions.png", "_joint_rates.png"});
  return files;
}

std::vector<std::string> liftStudyFiles(const std::string& stem, const LiftStudyJobSpec& spec,
                                        const std::vector<TrajectorySpec>& trajectories) {
  std::vector<std::string> files{stem + "_tables.csv"};
  std::set<int> tests;
  for (const std::string& name : spec.trajectories) {
    files.push_back(stem + "_" + fileStemForJob(name) + ".csv");
    if (const TrajectorySpec* t = findByName(trajectories, name))
      if (const auto* lift = std::get_if<LiftProfileSourceSpec>(&t->source)) tests.insert(lift->paper002_test);
  }
  for (int test : tests)
    for (const char* quantity : {"speed", "torque", "power"})
      files.push_back(stem + "_test" + std::to_string(test) + "_" + quantity + ".png");
  return files;
}

std::vector<std::string> optimizeFiles(const std::string& stem, const OptimizeJobSpec& spec) {
  const auto word = [](int sign) { return std::string(sign < 0 ? "negative" : "positive"); };
  std::vector<std::string> files;
  for (int sign : spec.options.signs) files.push_back(stem + "_" + word(sign) + "_trajectory.csv");
  addAll(files, stem, {"_runs.csv", "_history.csv"});
  if (spec.resolved.kind == WorstCaseObjective::Kind::Load) {
    files.push_back(stem + "_load_case.json");
    for (int sign : spec.options.signs) files.push_back(stem + "_" + word(sign) + "_load_case.inp");
  }
  files.push_back(stem + "_value.png");
  for (int sign : spec.options.signs)
    for (const char* d : {"_position.png", "_velocity.png", "_acceleration.png"})
      files.push_back(stem + "_motion_" + word(sign) + d);
  addAll(files, stem, {"_history.png", "_starts.png"});
  if (spec.resolved.kind == WorstCaseObjective::Kind::AxisTorque) files.push_back(stem + "_motor.png");
  if (spec.leg_drive) files.push_back(stem + "_leg_motor.png");
  return files;
}

// The field a conflict is reported at: a render job's "file" if it names one, else the job's name.
std::string fieldOf(const JobSpec& job, const std::string& job_pointer) {
  if (const auto* render = std::get_if<RenderJobSpec>(&job.spec);
      render && render->file != fileStemForJob(job.name) + ".mp4")
    return job_pointer + "/file";
  return job_pointer + "/name";
}

}  // namespace

std::vector<std::string> plannedOutputFiles(const JobSpec& job, const Model& model,
                                            const std::vector<TrajectorySpec>& trajectories) {
  const std::string stem = fileStemForJob(job.name);
  if (std::holds_alternative<IkJobSpec>(job.spec)) return {stem + "_ik.csv"};
  if (std::holds_alternative<WorkspaceJobSpec>(job.spec)) return {stem + "_workspace.csv"};
  if (std::holds_alternative<EnvelopeJobSpec>(job.spec)) return {stem + "_envelope.csv"};
  if (std::holds_alternative<TrajectoryJobSpec>(job.spec)) {
    std::vector<std::string> files{stem + "_trajectory.csv"};
    addAll(files, stem,
           {"_actuator_positions.png", "_actuator_velocities.png", "_actuator_accelerations.png",
            "_platform_position.png", "_platform_orientation.png"});
    return files;
  }
  if (const auto* render = std::get_if<RenderJobSpec>(&job.spec)) return {render->file};
  if (std::holds_alternative<SimulateJobSpec>(job.spec)) return simulateFiles(stem, model);
  if (const auto* study = std::get_if<LiftStudyJobSpec>(&job.spec)) return liftStudyFiles(stem, *study, trajectories);
  if (const auto* tune = std::get_if<TuneJobSpec>(&job.spec)) {
    std::vector<std::string> files{stem + "_gains.csv", stem + "_step_response.png", stem + "_frequency_response.png"};
    if (tune->optimise) files.push_back(stem + "_optimisation.png");
    return files;
  }
  if (const auto* optimize = std::get_if<OptimizeJobSpec>(&job.spec)) return optimizeFiles(stem, *optimize);
  return {};
}

const std::vector<std::string>& reservedOutputNames() {
  static const std::vector<std::string> names{"results.json", "report.md", FolderLock::kFileName};
  return names;
}

void checkOutputNames(const std::vector<JobSpec>& jobs, const Model& model,
                      const std::vector<TrajectorySpec>& trajectories, const std::string& source,
                      const std::string& jobs_pointer) {
  const std::set<std::string> reserved(reservedOutputNames().begin(), reservedOutputNames().end());
  std::map<std::string, std::size_t> writer;  // file name -> index of the first job writing it
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const JobSpec& job = jobs[i];
    const std::string job_pointer = jobs_pointer + "/" + std::to_string(i);
    const std::string at = source + ": " + fieldOf(job, job_pointer);
    for (const std::string& file : plannedOutputFiles(job, model, trajectories)) {
      const std::string writes = "job '" + job.name + "' writes '" + file + "'";
      if (reserved.count(file))
        throw InputError(at + ": " + writes + ", a name the run writes itself (results.json, report.md and " +
                         FolderLock::kFileName + " are reserved); expected another file name");
      const auto [it, inserted] = writer.emplace(file, i);
      if (inserted) continue;
      const std::size_t other = it->second;
      if (other == i)
        throw InputError(source + ": " + job_pointer + "/trajectories: " + writes +
                         " twice (two of its files are named after its trajectories); expected trajectory names "
                         "that give different file names (characters other than letters, digits, '.', '_' and '-' "
                         "become '_')");
      throw InputError(at + ": " + writes + ", which job '" + jobs[other].name + "' (" +
                       fieldOf(jobs[other], jobs_pointer + "/" + std::to_string(other)) +
                       ") also writes; expected job names (and render files) that give different output files");
    }
  }
}

}  // namespace stewart
