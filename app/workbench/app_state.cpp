#include "app/workbench/app_state.hpp"

#include <utility>

#include "engine/core/error.hpp"
#include "engine/core/output_file.hpp"

namespace stewart::workbench {

namespace fs = std::filesystem;

AppState::AppState() : AppState(stateDirectory()) {}

AppState::AppState(const fs::path& state_dir)
    : document(newProjectDocument()), recent(state_dir / "recent.json"), autosaves(state_dir / "autosave") {
  document.compile();
  document.markSaved();
  // What a GUI that crashed (or was killed) while writing left behind.
  removeStaleTemporaryFiles(state_dir);
  removeStaleTemporaryFiles(state_dir / "autosave");
}

void AppState::queue(std::string label, Command command) {
  queue_.emplace_back(std::move(label), std::move(command));
}

void AppState::queueSetValue(const std::string& pointer, nlohmann::json value) {
  queue("set " + pointer, [pointer, value = std::move(value)](AppState& s) {
    const bool was_valid = s.document.validationError().empty();
    s.document.setValue(pointer, value);
    if (!s.document.validationError().empty() && was_valid) s.log.warning(s.document.validationError());
  });
}

void AppState::queueUndo() {
  queue("undo", [](AppState& s) {
    if (!s.document.canUndo()) return;
    s.log.info("undo: " + s.document.undoLabel());
    s.document.undo();
  });
}

void AppState::queueRedo() {
  queue("redo", [](AppState& s) {
    if (!s.document.canRedo()) return;
    s.log.info("redo: " + s.document.redoLabel());
    s.document.redo();
  });
}

void AppState::applyQueued() {
  // Commands may queue more commands (an action behind a prompt): run until empty.
  while (!queue_.empty()) {
    auto batch = std::move(queue_);
    queue_.clear();
    for (auto& [label, command] : batch) {
      try {
        command(*this);
      } catch (const std::exception& e) {
        log.error(label + ": " + e.what());
      }
    }
  }
}

void AppState::resetDerived() {
  jobs.startNewGeneration();
  trajectory_runs.clear();
  workspace.reset();
  simulation.reset();
  optimisation.reset();
  motions.clear();
  ++motions_revision;
  selected_motion = -1;
  timeline = {};
}

void AppState::newProject() {
  resetDerived();
  document = ProjectDocument(newProjectDocument());
  document.compile();
  document.markSaved();
  autosaved_revision_ = document.revision();
  save_failure.reset();
  document_read_only = false;
  log.info("new project");
}

bool AppState::openProject(const fs::path& path) {
  try {
    ProjectDocument opened = ProjectDocument::open(path);
    resetDerived();
    document = std::move(opened);
    autosaved_revision_ = document.revision();
    recent.add(path);
    save_failure.reset();
    removeStaleTemporaryFiles(path.parent_path().empty() ? fs::path(".") : path.parent_path());
    log.info("opened " + path.string());
    document_read_only = isReadOnlyFile(path);
    if (document_read_only)
      log.warning(path.string() +
                  " is read-only: Save will refuse to replace it unless you confirm; Save As writes "
                  "another file");
    if (!document.validationError().empty()) log.warning(document.validationError());
    if (auto autosave = autosaves.find(path); autosave && autosave->document != document.json())
      recovery_offer = std::move(autosave);
    return true;
  } catch (const std::exception& e) {
    log.error("cannot open " + path.string() + ": " + e.what());
    return false;
  }
}

bool AppState::save(bool overwrite_read_only) {
  if (document.path().empty()) {
    log.error("save: the project has no file yet: use Save As");
    return false;
  }
  try {
    document.save(overwrite_read_only);
    autosaves.remove(document.path());
    autosaves.remove({});
    recent.add(document.path());
    save_failure.reset();
    document_read_only = isReadOnlyFile(document.path());
    log.info("saved " + document.path().string());
    return true;
  } catch (const std::exception& e) {
    saveFailed(document.path(), e);
    return false;
  }
}

bool AppState::saveAs(const fs::path& path, bool overwrite_read_only) {
  const fs::path old_path = document.path();
  try {
    document.saveAs(path, overwrite_read_only);
    autosaves.remove(old_path);
    autosaves.remove(path);
    recent.add(path);
    save_failure.reset();
    document_read_only = isReadOnlyFile(path);
    log.info("saved as " + path.string());
    return true;
  } catch (const std::exception& e) {
    saveFailed(path, e);
    return false;
  }
}

void AppState::saveFailed(const fs::path& path, const std::exception& error) {
  save_failure = SaveFailure{path, error.what(), isReadOnlyFile(path)};
  log.error(error.what());
}

void AppState::requestDiscarding(const std::string& what, std::function<void(AppState&)> action) {
  if (!document.dirty()) {
    action(*this);
    return;
  }
  pending_discard = PendingDiscard{what, std::move(action)};
}

void AppState::acceptRecovery() {
  if (!recovery_offer) return;
  const Autosave offer = std::move(*recovery_offer);
  recovery_offer.reset();
  // Recovery is an edit of the opened document, so it can be undone.
  document.edit("recover autosave of " + offer.saved_utc, [&](nlohmann::json& d) { d = offer.document; });
  log.info("recovered unsaved changes from " + offer.saved_utc + " (" + offer.file.string() + ")");
}

void AppState::declineRecovery() {
  if (!recovery_offer) return;
  log.info("recovery declined; removed " + recovery_offer->file.string());
  std::error_code ec;
  fs::remove(recovery_offer->file, ec);
  recovery_offer.reset();
}

bool AppState::autosaveIfDue(std::chrono::steady_clock::duration interval) {
  if (!document.dirty() || document.revision() == autosaved_revision_) return false;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_autosave_ < interval) return false;
  last_autosave_ = now;
  autosaved_revision_ = document.revision();
  if (auto failure = autosaves.write(document.path(), document.json())) {
    log.warning(*failure);
    return false;
  }
  return true;
}

void AppState::discardAutosave() {
  autosaves.remove(document.path());
}

void AppState::showMotion(Motion motion) {
  ++motions_revision;
  for (std::size_t i = 0; i < motions.size(); ++i)
    if (motions[i].name == motion.name) {
      motions[i] = std::move(motion);
      selected_motion = static_cast<int>(i);
      timeline.time = motions[i].startTime();
      return;
    }
  motions.push_back(std::move(motion));
  selected_motion = static_cast<int>(motions.size()) - 1;
  timeline.time = motions.back().startTime();
}

const Motion* AppState::selectedMotion() const {
  if (selected_motion < 0 || selected_motion >= static_cast<int>(motions.size())) return nullptr;
  return &motions[selected_motion];
}

SceneState AppState::currentSceneState() const {
  if (const Motion* motion = selectedMotion(); motion && !motion->empty()) return motion->stateAt(timeline.time);
  SceneState state;
  if (auto project = document.project()) state.pose = project->model.home;
  return state;
}

Motion trajectoryMotion(const TrajectoryRun& run) {
  Motion m;
  m.name = "trajectory " + run.name;
  m.times = run.built.trajectory.times;
  m.poses = run.built.trajectory.poses;
  return m;
}

Motion simulationMotion(const SimulationRun& run) {
  const SimulationResult& r = run.result;
  Motion m;
  m.name = "simulation " + run.trajectory;
  m.times = r.time;
  m.poses = r.actual_pose;
  m.reference_poses = r.commanded_pose;
  if (r.axis_actual.cols() > 0)
    for (int i = 0; i < r.axis_actual.rows(); ++i) {
      std::vector<double> row(r.axis_actual.cols());
      for (int k = 0; k < r.axis_actual.cols(); ++k) row[k] = r.axis_actual(i, k);
      m.axis_angles.push_back(std::move(row));
    }
  for (int i = 0; i < r.actual_velocity.rows(); ++i) {
    std::vector<double> row(r.actual_velocity.cols());
    for (int k = 0; k < r.actual_velocity.cols(); ++k) row[k] = r.actual_velocity(i, k);
    m.actuator_velocities.push_back(std::move(row));
  }
  return m;
}

Motion optimisationMotion(const Model& model, const OptimisationRun& run, int sign_index) {
  const WorstCaseSign& sign = run.result.signs.at(sign_index);
  const MotionSamples& s = sign.motion;
  Motion m;
  m.name = "worst case " + run.objective + (sign.sign > 0 ? " +" : " -");
  m.times = s.time;
  m.poses = s.poses;
  const int legs = model.legCount();
  for (int i = 0; i < s.position.rows(); ++i) {
    std::vector<double> axes;
    for (int k = legs; k < s.position.cols(); ++k) axes.push_back(s.position(i, k));
    m.axis_angles.push_back(std::move(axes));
    std::vector<double> rates;
    for (int k = 0; k < legs && k < s.velocity.cols(); ++k) rates.push_back(s.velocity(i, k));
    m.actuator_velocities.push_back(std::move(rates));
  }
  return m;
}

}  // namespace stewart::workbench
