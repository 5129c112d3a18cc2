#include "app/workbench/session_files.hpp"

#include <cstdlib>
#include <functional>
#include <system_error>

#include "engine/jobs/run.hpp"
#include "engine/project/project.hpp"

namespace stewart::workbench {

namespace fs = std::filesystem;

fs::path stateDirectory() {
  if (const char* dir = std::getenv("STEWART_GUI_STATE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_STATE_HOME"); xdg && *xdg) return fs::path(xdg) / "stewart";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".local/state/stewart";
  return fs::temp_directory_path() / "stewart-gui-state";
}

namespace {
// The session's own files are a convenience: a missing or damaged one (even
// one replaced by a device or a huge file) reads as absent.
std::optional<nlohmann::json> readJsonQuietly(const fs::path& file) {
  try {
    return readJsonFile(file);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

fs::path absoluteOf(const fs::path& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  return ec ? path : abs.lexically_normal();
}
}  // namespace

RecentFiles::RecentFiles(fs::path file) : file_(std::move(file)) {
  if (auto json = readJsonQuietly(file_); json && json->is_array())
    for (const auto& item : *json)
      if (item.is_string() && paths_.size() < kMax) paths_.emplace_back(item.get<std::string>());
}

void RecentFiles::add(const fs::path& path) {
  const fs::path abs = absoluteOf(path);
  std::erase(paths_, abs);
  paths_.insert(paths_.begin(), abs);
  if (paths_.size() > kMax) paths_.resize(kMax);
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : paths_) list.push_back(p.string());
  std::error_code ec;
  fs::create_directories(file_.parent_path(), ec);
  try {
    writeJsonFileAtomically(list, file_);
  } catch (const std::exception&) {
    // The recent list is a convenience: failing to save it never stops the user.
  }
}

AutosaveStore::AutosaveStore(fs::path directory) : directory_(std::move(directory)) {}

fs::path AutosaveStore::fileFor(const fs::path& project_path) const {
  if (project_path.empty()) return directory_ / "untitled.json";
  const std::string abs = absoluteOf(project_path).string();
  char key[17];
  std::snprintf(key, sizeof key, "%016zx", std::hash<std::string>{}(abs));
  return directory_ / (absoluteOf(project_path).stem().string() + "-" + key + ".json");
}

std::optional<std::string> AutosaveStore::write(const fs::path& project_path, const nlohmann::json& document) const {
  std::error_code ec;
  fs::create_directories(directory_, ec);
  const nlohmann::json record = {{"project_path", project_path.empty() ? "" : absoluteOf(project_path).string()},
                                 {"saved_utc", utcTimestampNow()},
                                 {"document", document}};
  try {
    writeJsonFileAtomically(record, fileFor(project_path));
  } catch (const std::exception& e) {
    return std::string("autosave failed: ") + e.what();
  }
  return std::nullopt;
}

void AutosaveStore::remove(const fs::path& project_path) const {
  std::error_code ec;
  fs::remove(fileFor(project_path), ec);
}

namespace {
std::optional<Autosave> readAutosave(const fs::path& file) {
  auto json = readJsonQuietly(file);
  if (!json || !json->is_object() || !json->contains("document") || !(*json)["document"].is_object())
    return std::nullopt;
  Autosave a;
  a.file = file;
  a.project_path = json->value("project_path", std::string());
  a.saved_utc = json->value("saved_utc", std::string());
  a.document = (*json)["document"];
  return a;
}
}  // namespace

std::optional<Autosave> AutosaveStore::find(const fs::path& project_path) const {
  return readAutosave(fileFor(project_path));
}

std::optional<Autosave> AutosaveStore::newest() const {
  std::error_code ec;
  std::optional<fs::path> best;
  fs::file_time_type best_time{};
  for (const auto& entry : fs::directory_iterator(directory_, ec)) {
    if (entry.path().extension() != ".json") continue;
    const auto t = entry.last_write_time(ec);
    if (!ec && (!best || t > best_time)) {
      best = entry.path();
      best_time = t;
    }
  }
  return best ? readAutosave(*best) : std::nullopt;
}

}  // namespace stewart::workbench
