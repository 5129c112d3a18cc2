// `stewart`: the command-line front end of Stewart Workbench. Subcommands are
// registered from one file each; this file parses, dispatches and maps errors
// to exit codes (0 ok, 1 a job failed or FK did not converge, 2 bad usage or input).
// An allocation failure is exit 1 with a message naming the command and the
// memory limit; any other exception that gets here is an internal error (a bug).

#include <cstdio>
#include <exception>
#include <new>

#include "app/cli/cli_common.hpp"
#include "app/media/render_job.hpp"
#include "engine/core/error.hpp"
#include "engine/core/out_of_memory.hpp"
#include "engine/core/output_file.hpp"

namespace {

int runCli(int argc, char** argv) {
  using namespace stewart::cli;
  stewart::media::registerRenderJobRunner();
  CLI::App app{
      "Stewart Workbench: design and simulate Stewart-type parallel platforms.\n"
      "Poses are x y z [m] roll pitch yaw [rad], R = Rz(yaw) Ry(pitch) Rx(roll), platform frame relative "
      "to the base frame.",
      "stewart"};
  app.set_version_flag("--version", STEWART_VERSION, "Print the version and exit");
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 a job failed or FK did not converge, 2 bad usage or bad input.\n"
      "Run `stewart SUBCOMMAND --help` for the options of a subcommand.");

  const std::vector<Command> commands = {addValidateCommand(app),   addDescribeCommand(app),  addIkCommand(app),
                                         addFkCommand(app),         addWorkspaceCommand(app), addEnvelopeCommand(app),
                                         addTrajectoryCommand(app), addSimulateCommand(app),  addRenderCommand(app),
                                         addRunCommand(app),        addOptimizeCommand(app),  addGuiCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version come through here with exit code 0.
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  for (const Command& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run();
    } catch (const std::bad_alloc&) {
      // A resource failure of the command, not a bug: exit 1 like a failed job.
      std::fprintf(stderr, "error: %s\n",
                   stewart::outOfMemoryMessage("`stewart " + command.app->get_name() + "`").c_str());
      return kExitFailed;
    }
  }
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  // Ctrl-C or kill during a write leaves no temporary file behind.
  stewart::installTemporaryFileCleanupOnSignals();
  try {
    return runCli(argc, argv);
  } catch (const stewart::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return stewart::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return stewart::cli::kExitFailed;
  }
}
