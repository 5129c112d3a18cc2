#include "engine/project/project.hpp"

#include <algorithm>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include "engine/core/input_file.hpp"
#include "engine/core/output_file.hpp"
#include "engine/project/camera_parser.hpp"
#include "engine/project/job_parser.hpp"
#include "engine/project/json_document.hpp"
#include "engine/project/json_reader.hpp"
#include "engine/project/load_case_parser.hpp"
#include "engine/project/platform_parser.hpp"
#include "engine/project/trajectory_parser.hpp"
#include "engine/scene/scene_builder.hpp"

namespace stewart {

using project_detail::Location;
using project_detail::ObjectReader;

namespace {

// A dotted path ("platform.actuators.max", "jobs.0.name") or a JSON pointer.
nlohmann::json::json_pointer overridePointer(const std::string& path) {
  if (path.front() == '/') return nlohmann::json::json_pointer(path);
  std::string pointer;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string token = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (token.empty()) throw InputError("empty path component");
    pointer += "/";
    for (char c : token) pointer += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return nlohmann::json::json_pointer(pointer);
}

bool isArrayIndex(const std::string& token, std::size_t size) {
  if (token.empty() || token.size() > 9 || !std::all_of(token.begin(), token.end(), ::isdigit)) return false;
  if (token.size() > 1 && token[0] == '0') return false;
  return std::stoul(token) < size;
}

void applyPointerAssignment(nlohmann::json& document, const std::string& path, const nlohmann::json& value) {
  const auto pointer = overridePointer(path);
  if (pointer.empty()) throw InputError("cannot replace the whole document");
  const auto parent_pointer = pointer.parent_pointer();
  if (!document.contains(parent_pointer))
    throw InputError("the parent " + (parent_pointer.empty() ? std::string("/") : parent_pointer.to_string()) +
                     " does not exist");
  nlohmann::json& parent = document[parent_pointer];
  const std::string& token = pointer.back();
  if (parent.is_object()) {
    parent[token] = value;
  } else if (parent.is_array()) {
    if (!isArrayIndex(token, parent.size()))
      throw InputError("\"" + token + "\" is not an index of the array " + parent_pointer.to_string() + " (size " +
                       std::to_string(parent.size()) + ")");
    parent[std::stoul(token)] = value;
  } else {
    throw InputError("the parent " + parent_pointer.to_string() + " is a " + parent.type_name() +
                     ", not an object or array");
  }
}

}  // namespace

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  return parseJsonDocument(readInputFile(path, "JSON file", kMaxDocumentFileBytes), path.string());
}

void applyOverride(nlohmann::json& document, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("override \"" + assignment + "\": expected PATH=VALUE, e.g. platform.actuators.max=2.5");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  // VALUE is JSON if it parses as JSON, else a plain string (so name=My Lift works).
  if (offsetBeyondNesting(text, kMaxJsonNesting))
    throw InputError("override \"" + assignment.substr(0, eq) + "=...\": the value is nested deeper than " +
                     std::to_string(kMaxJsonNesting) + " levels, expected at most " + std::to_string(kMaxJsonNesting));
  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;
  try {
    applyPointerAssignment(document, path, value);
  } catch (const InputError& e) {
    throw InputError("override \"" + assignment + "\": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError("override \"" + assignment + "\": bad path: " + e.what());
  }
}

Project parseProject(const nlohmann::json& document, const std::string& source, const std::filesystem::path& base_dir) {
  const Location root{source, ""};
  ObjectReader top(document, root);
  const nlohmann::json& version = top.required("format_version", std::to_string(kProjectFormatVersion));
  if (!version.is_number_integer() || version.get<std::int64_t>() != kProjectFormatVersion)
    project_detail::fail(top.at("format_version"), "unsupported format version", version,
                         std::to_string(kProjectFormatVersion));
  Project project;
  project.name = top.string("name");
  if (project.name.empty()) project_detail::fail(top.at("name"), "empty", project.name, "a non-empty project name");
  project.description = top.string("description", "");
  if (const nlohmann::json* notes = top.optional("notes")) {
    project_detail::requireArray(*notes, top.at("notes"), 0, std::numeric_limits<std::size_t>::max(), "strings");
    for (std::size_t i = 0; i < notes->size(); ++i) project_detail::readString((*notes)[i], top.at("notes").child(i));
  }
  project.model =
      project_detail::parsePlatform(top.required("platform", "an object"), top.at("platform"), project.name);
  if (const nlohmann::json* trajectories = top.optional("trajectories"))
    project.trajectories =
        project_detail::parseTrajectories(*trajectories, top.at("trajectories"), project.model, base_dir);
  if (const nlohmann::json* cameras = top.optional("cameras"))
    project.cameras = project_detail::parseCameras(*cameras, top.at("cameras"));
  // Before the jobs: "optimize" jobs name them.
  if (const nlohmann::json* load_cases = top.optional("load_cases"))
    project.load_cases = project_detail::parseLoadCases(*load_cases, top.at("load_cases"), project.model);
  project.jobs =
      project_detail::parseJobs(top.required("jobs", "an array of job objects"), top.at("jobs"), project.model,
                                project.trajectories, project.cameras, project.load_cases, base_dir);
  top.finish();
  project.document = document;
  return project;
}

Project loadProject(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  try {
    nlohmann::json document = readJsonFile(path);
    for (const std::string& assignment : overrides) applyOverride(document, assignment);
    Project project = parseProject(document, path.string(), path.parent_path());
    project.path = path;
    return project;
  } catch (const nlohmann::json::exception& e) {
    // A check missing in a parser (the fuzz harness reports these as findings):
    // still the file's value at fault, so the user gets exit 2 naming the file.
    throw InputError(path.string() + ": invalid project: " + e.what());
  } catch (const std::bad_alloc&) {
    throw InputError(path.string() + ": out of memory while loading the project: a size or count in it is " +
                     "too large for this machine");
  }
}

const TrajectorySpec& findTrajectory(const Project& project, const std::string& name) {
  std::string names;
  for (const TrajectorySpec& t : project.trajectories) {
    if (t.name == name) return t;
    names += (names.empty() ? "" : ", ") + t.name;
  }
  const std::string where = project.path.empty() ? "project '" + project.name + "'" : project.path.string();
  throw InputError(where + ": no trajectory '" + name +
                   "'; its trajectories are: " + (names.empty() ? "(none)" : names));
}

bool isProjectInput(const Project& project, const std::filesystem::path& path) {
  const auto same = [&](const std::filesystem::path& input) {
    std::error_code ec;
    return !input.empty() && std::filesystem::equivalent(path, input, ec) && !ec;
  };
  if (same(project.path)) return true;
  for (const JobSpec& job : project.jobs)
    if (const auto* ik = std::get_if<IkJobSpec>(&job.spec); ik && same(ik->source_file)) return true;
  for (const TrajectorySpec& t : project.trajectories)
    if (same(trajectorySourceFile(t))) return true;
  return false;
}

Camera findCamera(const Project& project, const std::string& name) {
  for (const Camera& c : project.cameras)
    if (c.name == name) return c;
  for (const std::string& preset : cameraPresetNames())
    if (preset == name) return cameraPreset(project.model, name);
  std::string names;
  for (const std::string& preset : cameraPresetNames()) names += (names.empty() ? "" : ", ") + preset;
  for (const Camera& c : project.cameras) names += ", " + c.name;
  throw InputError("camera '" + name + "': not a preset or a camera of the project; expected one of " + names);
}

std::string serializeProject(const nlohmann::json& document) {
  // Invalid UTF-8 (only possible from overrides) is replaced rather than thrown on.
  return document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void checkOutputPath(const Project& project, const std::filesystem::path& path, const std::string& what) {
  if (isProjectInput(project, path)) {
    const std::string file = project.path.empty() ? "project '" + project.name + "'" : project.path.string();
    throw InputError(what + ": '" + path.string() + "' is an input of this run (read by " + file +
                     "); an output never replaces what the run reads: choose another file");
  }
  checkOutputTarget(path, what);
}

void saveProjectAtomically(const nlohmann::json& document, const std::filesystem::path& path,
                           const ProjectSaveOptions& options) {
  AtomicWriteOptions write;
  write.durable = true;
  write.allow_read_only = options.overwrite_read_only;
  write.what = "cannot save project";
  writeTextFileAtomically(serializeProject(document), path, write);
}

}  // namespace stewart
