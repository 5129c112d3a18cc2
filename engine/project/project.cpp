#include "engine/project/project.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "engine/project/camera_parser.hpp"
#include "engine/project/job_parser.hpp"
#include "engine/project/json_reader.hpp"
#include "engine/project/load_case_parser.hpp"
#include "engine/project/platform_parser.hpp"
#include "engine/project/trajectory_parser.hpp"
#include "engine/scene/scene_builder.hpp"

namespace stewart {

using project_detail::Location;
using project_detail::ObjectReader;

namespace {

// 1-based line and column of the byte at 0-based offset `index` in `text`.
std::pair<std::size_t, std::size_t> lineAndColumn(const std::string& text, std::size_t index) {
  index = std::min(index, text.size());
  const auto begin = text.begin(), at = text.begin() + static_cast<std::ptrdiff_t>(index);
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(begin, at, '\n'));
  const std::size_t line_start = text.rfind('\n', index == 0 ? std::string::npos : index - 1);
  const std::size_t column = line_start == std::string::npos || index == 0 ? index + 1 : index - line_start;
  return {line, column};
}

// nlohmann's message without its "[json.exception...] parse error at line L, column C: " prefix.
std::string parseErrorDetail(const std::string& what) {
  const auto column = what.find("column ");
  const auto colon = column == std::string::npos ? std::string::npos : what.find(": ", column);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

std::string errnoText() {
  return std::strerror(errno);
}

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

// Writes all of `text` to `fd`, retrying short writes.
bool writeAll(int fd, const std::string& text) {
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

namespace {

// nlohmann keeps the last of repeated keys silently; a project file with the
// same key twice is almost always an editing mistake, so it is an error that
// names the key's JSON pointer. A SAX handler around nlohmann's DOM builder
// does the check: the callback parser (json::parse with a callback) scans the
// enclosing array after every object, which makes a long array of objects
// (an ik job's inline poses) quadratic to read.
class DuplicateKeyRejectingParser {
 public:
  using Json = nlohmann::json;

  DuplicateKeyRejectingParser(Json& result, const std::filesystem::path& path) : dom_(result, true), path_(path) {}

  bool null() { return value() && dom_.null(); }
  bool boolean(bool v) { return value() && dom_.boolean(v); }
  bool number_integer(Json::number_integer_t v) { return value() && dom_.number_integer(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return value() && dom_.number_unsigned(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& text) {
    return value() && dom_.number_float(v, text);
  }
  bool string(Json::string_t& v) { return value() && dom_.string(v); }
  bool binary(Json::binary_t& v) { return value() && dom_.binary(v); }
  bool start_object(std::size_t n) {
    value();
    stack_.push_back({true, {}, {}, -1});
    return dom_.start_object(n);
  }
  bool key(Json::string_t& k) {
    Frame& f = stack_.back();
    f.key = k;
    if (!f.keys.insert(f.key).second)
      throw InputError(path_.string() + ": " + pointer() + ": duplicate key \"" + f.key +
                       "\": got it twice in one object, expected each key once");
    return dom_.key(k);
  }
  bool end_object() {
    stack_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) {
    value();
    stack_.push_back({false, {}, {}, -1});
    return dom_.start_array(n);
  }
  bool end_array() {
    stack_.pop_back();
    return dom_.end_array();
  }
  template <class Exception>
  bool parse_error(std::size_t position, const std::string& token, const Exception& e) {
    return dom_.parse_error(position, token, e);
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string, std::less<>> keys;
    std::string key;
    long index = -1;
  };

  // Counts the elements of the enclosing array, for pointers into it.
  bool value() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
    return true;
  }

  std::string pointer() const {
    std::string p;
    for (const Frame& f : stack_) p += "/" + (f.object ? f.key : std::to_string(f.index));
    return p;
  }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  const std::filesystem::path& path_;
  std::vector<Frame> stack_;
};

}  // namespace

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open JSON file: " + errnoText());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path.string() + ": cannot read JSON file: " + errnoText());
  try {
    nlohmann::json document;
    DuplicateKeyRejectingParser parser(document, path);
    nlohmann::json::sax_parse(text, &parser);
    return document;
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte counts the characters read, so the offending one is at e.byte - 1.
    const auto [line, column] = lineAndColumn(text, e.byte == 0 ? 0 : e.byte - 1);
    throw InputError(path.string() + ":" + std::to_string(line) + ":" + std::to_string(column) +
                     ": JSON syntax error: " + parseErrorDetail(e.what()));
  }
}

void applyOverride(nlohmann::json& document, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("override \"" + assignment + "\": expected PATH=VALUE, e.g. platform.actuators.max=2.5");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  // VALUE is JSON if it parses as JSON, else a plain string (so name=My Lift works).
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
  nlohmann::json document = readJsonFile(path);
  for (const std::string& assignment : overrides) applyOverride(document, assignment);
  Project project = parseProject(document, path.string(), path.parent_path());
  project.path = path;
  return project;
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

void saveProjectAtomically(const nlohmann::json& document, const std::filesystem::path& path) {
  const std::string text = serializeProject(document);
  const std::string temp = path.string() + ".tmp-" + std::to_string(::getpid());
  const auto failWith = [&](const std::string& step, bool remove_temp) {
    const std::string reason = errnoText();
    if (remove_temp) ::unlink(temp.c_str());
    throw InputError(path.string() + ": cannot save project: " + step + ": " + reason);
  };
  // Keep the permissions of the file being replaced.
  struct stat original {};
  const mode_t mode = ::stat(path.c_str(), &original) == 0 ? (original.st_mode & 07777) : 0644;
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) failWith("cannot create " + temp, false);
  if (!writeAll(fd, text)) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    failWith("cannot write " + temp, true);
  }
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    failWith("cannot flush " + temp, true);
  }
  if (::close(fd) != 0) failWith("cannot close " + temp, true);
  if (::rename(temp.c_str(), path.c_str()) != 0) failWith("cannot rename " + temp + " over it", true);
  // Make the rename itself durable; failing here loses nothing already written.
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  if (const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace stewart
