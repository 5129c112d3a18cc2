#pragma once
// Files the GUI keeps between sessions, in its state folder:
//   $STEWART_GUI_STATE_DIR, else $XDG_STATE_HOME/stewart, else ~/.local/state/stewart.
//   recent.json               the last 10 project files opened or saved;
//   autosave/<key>.json       the unsaved document of a project (or of an
//                             untitled one), written every few seconds while it is
//                             dirty and removed when it is saved or discarded. One
//                             still present at start-up means the last session
//                             ended without saving (a crash): it is offered back.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stewart::workbench {

std::filesystem::path stateDirectory();

class RecentFiles {
 public:
  static constexpr std::size_t kMax = 10;
  explicit RecentFiles(std::filesystem::path file);  // loads it; a missing or unreadable file = empty list
  const std::vector<std::filesystem::path>& paths() const { return paths_; }
  // Moves `path` (made absolute) to the front and saves the list atomically.
  void add(const std::filesystem::path& path);

 private:
  std::filesystem::path file_;
  std::vector<std::filesystem::path> paths_;
};

struct Autosave {
  std::filesystem::path file;          // the autosave file itself
  std::filesystem::path project_path;  // the project it belongs to; empty = untitled
  std::string saved_utc;
  nlohmann::json document;
};

class AutosaveStore {
 public:
  explicit AutosaveStore(std::filesystem::path directory);
  // The autosave file of a project path (empty = untitled).
  std::filesystem::path fileFor(const std::filesystem::path& project_path) const;
  // Writes atomically; a failure is returned as a message (autosave must never stop the user).
  std::optional<std::string> write(const std::filesystem::path& project_path, const nlohmann::json& document) const;
  void remove(const std::filesystem::path& project_path) const;
  // The autosave of that project, if there is a readable one.
  std::optional<Autosave> find(const std::filesystem::path& project_path) const;
  // The most recently written autosave of any project (start-up without a project).
  std::optional<Autosave> newest() const;

 private:
  std::filesystem::path directory_;
};

}  // namespace stewart::workbench
