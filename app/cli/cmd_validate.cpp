// `stewart validate PROJECT...`: load and check each project file.

#include <fmt/format.h>

#include <memory>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"

namespace stewart::cli {
namespace {

// Source files are read only when a trajectory is built; validation checks that
// they exist. An absent optional one is a note, an absent required one an error.
void checkTrajectoryFiles(const Project& project) {
  for (const TrajectorySpec& t : project.trajectories) {
    const std::filesystem::path& source = trajectorySourceFile(t);
    std::error_code ec;
    if (source.empty() || std::filesystem::exists(source, ec)) continue;
    if (!t.skip_if_missing)
      throw InputError(
          fmt::format("{}: trajectory '{}': source file {} not found", project.path.string(), t.name, source.string()));
    fmt::print(stderr, "note: {}: trajectory '{}': source file {} not found; its jobs will be skipped\n",
               project.path.string(), t.name, source.string());
  }
}

struct ValidateOptions {
  std::vector<std::string> projects;
  std::vector<std::string> overrides;
};

// Every file is checked even after a failure, so one call reports them all.
int runValidate(const ValidateOptions& options) {
  int failures = 0;
  for (const std::string& file : options.projects) {
    try {
      const Project project = loadProjectChecked(file, options.overrides);
      checkTrajectoryFiles(project);
      fmt::print("ok {}: {}, {} legs, {} trajectories, {} jobs\n", file, familyName(project.model.family),
                 project.model.legCount(), project.trajectories.size(), project.jobs.size());
    } catch (const InputError& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      ++failures;
    }
  }
  std::fflush(stdout);
  return failures > 0 ? kExitBadInput : kExitOk;
}

}  // namespace

Command addValidateCommand(CLI::App& root) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* app = root.add_subcommand("validate", "Load and validate project files; print one line per valid file");
  app->add_option("projects", options->projects, "Project files (.json)")->required()->type_name("PROJECT");
  addOverrideOption(*app, options->overrides);
  app->footer("Exit codes: 0 all valid, 2 any file invalid (each error on stderr).");
  return {app, [options] { return runValidate(*options); }};
}

}  // namespace stewart::cli
