#pragma once
// The project document the GUI edits: the JSON of a project file (the single
// source of truth), its undo/redo history as whole-document snapshots (JSON is
// cheap: a project is a few kilobytes), the dirty state relative to the last
// save, and the Project compiled from it after every edit.
//
// An edit that makes the document invalid is kept (the user sees the value
// they typed and the validation message naming the field); the compiled
// project stays the last valid one so the viewport never goes blank.

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/project/project.hpp"

namespace stewart::workbench {

class ProjectDocument {
 public:
  // An untitled document made from `document` (not compiled yet: call compile()).
  explicit ProjectDocument(nlohmann::json document = nlohmann::json::object());

  // Reads a project file (InputError for unreadable JSON; an invalid project
  // still opens, with its validation message).
  static ProjectDocument open(const std::filesystem::path& path);

  const nlohmann::json& json() const { return document_; }
  const std::filesystem::path& path() const { return path_; }
  std::string displayName() const;  // file name, or "untitled"

  // Applies `change` to a copy of the document and records the previous
  // document for undo. Consecutive edits with the same non-empty merge_key
  // (typing digits into one field) form one undo step until endMerge().
  // Throws (and changes nothing) if `change` throws.
  void edit(const std::string& label, const std::function<void(nlohmann::json&)>& change,
            const std::string& merge_key = {});
  // Replaces the value at a JSON pointer ("/platform/geometry/base_radius").
  void setValue(const std::string& pointer, const nlohmann::json& value, const std::string& label = {});
  void endMerge() { merge_key_.clear(); }

  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  std::string undoLabel() const { return undo_.empty() ? std::string() : undo_.back().label; }
  std::string redoLabel() const { return redo_.empty() ? std::string() : redo_.back().label; }
  void undo();
  void redo();

  // True when the document differs from what was last saved or opened.
  bool dirty() const { return revision_ != saved_revision_; }
  // Atomic save (saveProjectAtomically: temporary file + fsync + rename; a
  // symbolic link stays a link and its target is replaced; the mode is kept).
  // A read-only file is refused unless `overwrite_read_only`. Save As sets the
  // path. Throws InputError naming the file on failure; the document stays dirty.
  void save(bool overwrite_read_only = false);
  void saveAs(const std::filesystem::path& path, bool overwrite_read_only = false);
  // Marks the current document as the saved one (after recovering from an autosave, it is not).
  void markSaved() { saved_revision_ = revision_; }

  // Compiles the document into a Project. On success the project replaces the
  // last valid one and the error is cleared; on failure the error is set (the
  // InputError's message, naming the field) and the last valid project stays.
  void compile();
  // The last valid compiled project (null if the document never compiled).
  std::shared_ptr<const Project> project() const { return project_; }
  const std::string& validationError() const { return validation_error_; }
  // Incremented whenever the document changes (edit, undo, redo): panels and
  // the viewport compare it to know when to rebuild what they derived.
  long revision() const { return revision_; }
  // Revision of the document the current project() was compiled from.
  long compiledRevision() const { return compiled_revision_; }

 private:
  struct Snapshot {
    nlohmann::json document;
    std::string label;
    long revision;
  };
  nlohmann::json document_;
  std::filesystem::path path_;
  std::vector<Snapshot> undo_, redo_;
  std::string merge_key_;
  long revision_ = 0, saved_revision_ = 0, next_revision_ = 1;
  std::shared_ptr<const Project> project_;
  std::string validation_error_;
  long compiled_revision_ = -1;
  static constexpr std::size_t kMaxUndo = 500;
};

// A minimal valid hexapod document for File > New.
nlohmann::json newProjectDocument();

}  // namespace stewart::workbench
