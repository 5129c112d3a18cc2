#pragma once
// Project files: JSON with a format version, loaded -> validated -> compiled
// into a Model plus job specifications. Every error names the file, the JSON
// pointer of the field, the value and what was expected (InputError).
// The format is documented in docs/PROJECT_FORMAT.md.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/jobs/job_spec.hpp"
#include "engine/model/model.hpp"
#include "engine/optimization/load_case.hpp"
#include "engine/scene/scene.hpp"
#include "engine/trajectory/trajectory_spec.hpp"

namespace stewart {

inline constexpr int kProjectFormatVersion = 1;

struct Project {
  std::filesystem::path path;  // file it was loaded from; empty if parsed from memory
  std::string name;
  std::string description;
  nlohmann::json document;  // the document as validated (overrides applied)
  Model model;
  std::vector<TrajectorySpec> trajectories;
  std::vector<Camera> cameras;       // views defined by the project, beside the presets
  std::vector<LoadCase> load_cases;  // components "optimize" jobs can maximise ("load:NAME")
  std::vector<JobSpec> jobs;
};

// True if `path` names a file the project reads (the project file, an ik
// job's pose table, a trajectory's source file): outputs must never go there.
bool isProjectInput(const Project& project, const std::filesystem::path& path);

// The check of every output file of a command or job: InputError naming `what`
// (the option or job) and the path if it is one of the project's inputs or
// exists as anything but a regular file (checkOutputTarget: a folder, device,
// FIFO or socket).
void checkOutputPath(const Project& project, const std::filesystem::path& path, const std::string& what);

// The camera of that name: a preset (cameraPreset) or one of the project's;
// InputError listing both otherwise.
Camera findCamera(const Project& project, const std::string& name);

// The trajectory of that name, or InputError listing the project's trajectories.
const TrajectorySpec& findTrajectory(const Project& project, const std::string& name);

// Reads and parses a JSON file (readInputFile with kMaxDocumentFileBytes, then
// parseJsonDocument): a syntax error or an out-of-range number names the file,
// line and column; a repeated key or nesting deeper than kMaxJsonNesting is an
// InputError too.
nlohmann::json readJsonFile(const std::filesystem::path& path);

// Applies "PATH=VALUE": PATH is a JSON pointer ("/platform/stroke/max") or a
// dotted path ("platform.stroke.max", array indices as numbers); VALUE is JSON
// (a number, true, [1,2,3], "text") or else taken as a string. The parent of
// PATH must exist. Throws InputError naming the assignment.
void applyOverride(nlohmann::json& document, const std::string& assignment);

// Validates and compiles a document. `source` names it in error messages (a
// file path); relative file paths in jobs resolve against `base_dir`.
Project parseProject(const nlohmann::json& document, const std::string& source, const std::filesystem::path& base_dir);

// readJsonFile + applyOverride for each override + parseProject. Whatever goes
// wrong with the file's content, including a nlohmann::json exception or an
// allocation failure while validating, is an InputError naming the file.
Project loadProject(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

// Canonical text of a document: keys sorted, two-space indent, trailing newline,
// numbers in shortest round-trip form. Saving a loaded document twice gives
// byte-identical files.
std::string serializeProject(const nlohmann::json& document);

struct ProjectSaveOptions {
  bool overwrite_read_only = false;  // the user confirmed replacing a read-only file
};

// Writes the canonical text atomically (engine/core/output_file.hpp: a unique
// temporary file beside the target, fsync, rename), so a crash never leaves a
// half-written file. A symbolic link is followed: the file it points to is
// replaced and the link stays a link; the file keeps its permissions. A
// read-only file is refused (InputError "... is read-only ...") unless
// `options` says otherwise. Temporary files of earlier saves whose process is
// gone (a crash) are removed from the folder (once per process).
void saveProjectAtomically(const nlohmann::json& document, const std::filesystem::path& path,
                           const ProjectSaveOptions& options = {});

}  // namespace stewart
