#include "app/workbench/document.hpp"

#include <utility>

#include "engine/core/error.hpp"

namespace stewart::workbench {

ProjectDocument::ProjectDocument(nlohmann::json document) : document_(std::move(document)) {}

ProjectDocument ProjectDocument::open(const std::filesystem::path& path) {
  ProjectDocument doc(readJsonFile(path));
  doc.path_ = path;
  doc.compile();
  return doc;
}

std::string ProjectDocument::displayName() const {
  return path_.empty() ? std::string("untitled") : path_.filename().string();
}

void ProjectDocument::edit(const std::string& label, const std::function<void(nlohmann::json&)>& change,
                           const std::string& merge_key) {
  nlohmann::json changed = document_;
  change(changed);
  if (changed == document_) return;
  const bool merge = !merge_key.empty() && merge_key == merge_key_ && !undo_.empty();
  if (!merge) {
    undo_.push_back({std::move(document_), label, revision_});
    if (undo_.size() > kMaxUndo) undo_.erase(undo_.begin());
  }
  redo_.clear();
  document_ = std::move(changed);
  merge_key_ = merge_key;
  revision_ = next_revision_++;
  compile();
}

void ProjectDocument::setValue(const std::string& pointer, const nlohmann::json& value, const std::string& label) {
  const nlohmann::json::json_pointer where(pointer);
  edit(
      label.empty() ? "set " + pointer : label, [&](nlohmann::json& d) { d[where] = value; }, pointer);
}

void ProjectDocument::undo() {
  if (undo_.empty()) return;
  redo_.push_back({std::move(document_), undo_.back().label, revision_});
  document_ = std::move(undo_.back().document);
  revision_ = undo_.back().revision;
  undo_.pop_back();
  merge_key_.clear();
  compile();
}

void ProjectDocument::redo() {
  if (redo_.empty()) return;
  undo_.push_back({std::move(document_), redo_.back().label, revision_});
  document_ = std::move(redo_.back().document);
  revision_ = redo_.back().revision;
  redo_.pop_back();
  merge_key_.clear();
  compile();
}

void ProjectDocument::save(bool overwrite_read_only) {
  if (path_.empty()) throw InputError("the project has no file yet: use Save As");
  saveProjectAtomically(document_, path_, {.overwrite_read_only = overwrite_read_only});
  saved_revision_ = revision_;
}

void ProjectDocument::saveAs(const std::filesystem::path& path, bool overwrite_read_only) {
  saveProjectAtomically(document_, path, {.overwrite_read_only = overwrite_read_only});
  path_ = path;
  saved_revision_ = revision_;
  compile();  // relative file paths now resolve against the new folder
}

void ProjectDocument::compile() {
  const std::string source = path_.empty() ? std::string("untitled") : path_.string();
  const std::filesystem::path base_dir = path_.empty() ? std::filesystem::current_path() : path_.parent_path();
  try {
    auto project = std::make_shared<Project>(parseProject(document_, source, base_dir));
    project->path = path_;
    project_ = std::move(project);
    validation_error_.clear();
    compiled_revision_ = revision_;
  } catch (const std::exception& error) {
    validation_error_ = error.what();
  }
}

nlohmann::json newProjectDocument() {
  return nlohmann::json::parse(R"({
    "format_version": 1,
    "name": "untitled hexapod",
    "description": "A 6-UPS hexapod made with File > New: edit its geometry in the Geometry panel.",
    "platform": {
      "family": "hexapod",
      "geometry": {"base_radius": 0.5, "platform_radius": 0.3, "base_pair_angle_deg": 20.0,
                   "platform_pair_angle_deg": 20.0, "base_joint_height": 0.0, "platform_joint_height": 0.0},
      "home": {"position": [0.0, 0.0, 0.6], "orientation_deg": [0.0, 0.0, 0.0]},
      "actuators": {"min": 0.5, "max": 0.8, "max_velocity": 0.3, "max_acceleration": 3.0, "max_force": 2000.0},
      "joints": {"lower_cone_max_deg": 40.0, "upper_cone_max_deg": 40.0},
      "masses": {"platform": {"mass": 20.0, "com": [0.0, 0.0, 0.02], "inertia": [0.5, 0.5, 0.9]},
                 "cylinder": {"mass": 1.5, "com_distance": 0.15, "inertia": 0.01},
                 "piston": {"mass": 0.8, "com_distance": 0.15, "inertia": 0.005}}
    },
    "jobs": []
  })");
}

}  // namespace stewart::workbench
