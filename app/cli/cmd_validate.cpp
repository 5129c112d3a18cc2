// `stewart validate PROJECT...`: load and check each project file.

#include <fmt/format.h>

#include <memory>

#include "app/cli/cli_common.hpp"
#include "engine/core/error.hpp"

namespace stewart::cli {
namespace {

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
      fmt::print("ok {}: {}, {} legs, {} jobs\n", file, familyName(project.model.family), project.model.legCount(),
                 project.jobs.size());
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
