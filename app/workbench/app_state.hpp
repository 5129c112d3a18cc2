#pragma once
// Everything the GUI application owns that is not a widget's own state: the
// document with its history, the log, background jobs, the results of runs
// started from the panels, the motions the timeline can play and the queued
// commands. No ImGui, no GL: the same state is driven by tests directly.
//
// Panels never change the state mid-frame: they call queue() (or the
// helpers built on it) and the application applies every queued command at
// one point per frame, after all panels have drawn (applyQueued).

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/workbench/background_job.hpp"
#include "app/workbench/comparison.hpp"
#include "app/workbench/document.hpp"
#include "app/workbench/log.hpp"
#include "app/workbench/motion.hpp"
#include "app/workbench/session_files.hpp"
#include "engine/kinematics/workspace.hpp"
#include "engine/optimization/worst_case.hpp"
#include "engine/simulation/simulate.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart::workbench {

// A trajectory built from the project (Trajectory panel), with its limit check.
struct TrajectoryRun {
  std::string name;
  long revision = 0;  // document revision it was built from
  BuiltTrajectory built;
  TrajectoryAnalysis analysis;
};

// The reachable positions at the home orientation (Geometry panel).
struct WorkspaceRun {
  long revision = 0;
  WorkspaceResult result;
};

// A simulation started from the Simulation panel.
struct SimulationRun {
  std::string trajectory;
  long revision = 0;
  SimulationResult result;
};

// A worst-case optimisation started from the Optimisation panel.
struct OptimisationRun {
  std::string objective;  // "axis7", "load:NAME"
  long revision = 0;
  WorstCaseResult result;
};

// A second design (or a variant of this one) for the Compare panel and the
// ghost in the viewport.
struct ComparisonDesign {
  std::string label;  // file name or "variant"
  std::shared_ptr<const Project> project;
  std::optional<ComparisonTable> table;  // the last comparison run
};

// Deferred action behind a "discard unsaved changes?" prompt.
struct PendingDiscard {
  std::string what;  // "open organ_breathing.json", "quit", "new project"
  std::function<void(struct AppState&)> action;
};

struct AppState {
  AppState();  // state folder: stateDirectory()
  explicit AppState(const std::filesystem::path& state_dir);

  ProjectDocument document;
  Log log;
  BackgroundJobs jobs;
  RecentFiles recent;
  AutosaveStore autosaves;

  std::map<std::string, TrajectoryRun> trajectory_runs;  // by trajectory name
  std::optional<WorkspaceRun> workspace;
  std::optional<SimulationRun> simulation;
  std::optional<OptimisationRun> optimisation;
  std::optional<ComparisonDesign> comparison;

  std::vector<Motion> motions;  // what the timeline can play
  int selected_motion = -1;
  long motions_revision = 0;  // incremented whenever a motion is added or replaced
  Timeline timeline;

  // A recovery offer found at start-up or on open (the GUI shows a prompt).
  std::optional<Autosave> recovery_offer;
  // A discard prompt waiting for the user's answer.
  std::optional<PendingDiscard> pending_discard;
  bool quit_requested = false;  // set once the user confirmed quitting

  // The last save that failed, shown by the Project panel until a save
  // succeeds or another document is opened. `read_only`: the file is
  // read-only; the panel offers to replace it anyway (save(true)) or Save As.
  struct SaveFailure {
    std::filesystem::path path;
    std::string message;
    bool read_only = false;
  };
  std::optional<SaveFailure> save_failure;
  // The document's file exists and is read-only (checked on open and save).
  bool document_read_only = false;

  // --- commands (applied by applyQueued, once per frame) ---
  using Command = std::function<void(AppState&)>;
  void queue(std::string label, Command command);
  // Sets a document value (JSON pointer); consecutive sets of one pointer merge into one undo step.
  void queueSetValue(const std::string& pointer, nlohmann::json value);
  void queueUndo();
  void queueRedo();
  // Runs every queued command in order; a command that throws logs its error.
  void applyQueued();
  std::size_t queuedCount() const { return queue_.size(); }

  // --- project actions (run inside commands; they log what they did) ---
  void newProject();
  // Opens a project; an unreadable file is logged and the current document kept.
  // Offers its autosave if one is newer than the last save.
  bool openProject(const std::filesystem::path& path);
  // false if it failed (logged, and save_failure set) or the project has no
  // path yet. A read-only file is refused unless overwrite_read_only.
  bool save(bool overwrite_read_only = false);
  bool saveAs(const std::filesystem::path& path, bool overwrite_read_only = false);
  // Runs `action` now if the document is clean, else asks first (pending_discard).
  void requestDiscarding(const std::string& what, std::function<void(AppState&)> action);
  // Replaces the document with the offered autosave (dirty, path kept).
  void acceptRecovery();
  void declineRecovery();
  // Writes the autosave when the document is dirty and changed since the last
  // autosave, at most every `interval`. Returns true if it wrote.
  bool autosaveIfDue(std::chrono::steady_clock::duration interval = std::chrono::seconds(5));
  // The user discarded the changes (quit without saving): no recovery next time.
  void discardAutosave();

  // --- motions ---
  // Adds or replaces the motion of that name and selects it (timeline at its start).
  void showMotion(Motion motion);
  const Motion* selectedMotion() const;
  // The scene state of the viewport now: the selected motion at the timeline's time, or home.
  SceneState currentSceneState() const;

 private:
  std::vector<std::pair<std::string, Command>> queue_;
  long autosaved_revision_ = 0;
  std::chrono::steady_clock::time_point last_autosave_{};
  void resetDerived();  // results of another document are dropped
  void saveFailed(const std::filesystem::path& path, const std::exception& error);
};

// Motions from results.
Motion trajectoryMotion(const TrajectoryRun& run);
Motion simulationMotion(const SimulationRun& run);
// sign_index into result.signs; the motion of that sign's best run.
Motion optimisationMotion(const Model& model, const OptimisationRun& run, int sign_index);

}  // namespace stewart::workbench
