#pragma once
// The GUI workbench, independent of where its frames go: the application
// state, every panel's own state, the viewport camera and the per-frame
// order. A backend (window_gui.cpp: GLFW; headless_gui.cpp: OSMesa) owns the
// GL context and the ImGui platform input, and calls per frame:
//
//   ImGui::NewFrame(); app.drawUi(); ImGui::Render();
//   app.update(dt);            // queued commands, jobs, timeline, autosave
//   app.renderViewport();      // the scene into the viewport texture
//   renderImGuiDrawData();     // the UI, showing this frame's viewport
//
// so an edit made in a frame is visible in that same frame.

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "app/gui/viewport.hpp"
#include "app/workbench/app_state.hpp"
#include "panels/panel_states.hpp"

namespace stewart::gui {

struct GuiOptions {
  std::filesystem::path project;    // opened at start; empty = an untitled project (or the newest autosave offered)
  std::filesystem::path state_dir;  // empty = workbench::stateDirectory()
  bool offer_recovery = true;
  int viewport_msaa = 4;  // samples of the viewport's framebuffer (0 or 1 = none)
  // The application's clock in seconds, for the log's times and the frames per
  // second in the status bar; empty = wall time. Scripted runs pass their
  // script time, so what they draw does not depend on the machine's speed.
  std::function<double()> clock;
};

class GuiApp {
 public:
  explicit GuiApp(const GuiOptions& options);
  ~GuiApp();

  // Once a GL context is current and its functions are loaded.
  void initGraphics(const render::GlApi& gl);

  void drawUi();
  void update(double dt_s);
  void renderViewport();

  workbench::AppState& state() { return *state_; }
  panels::PanelStates& panelStates() { return panels_; }
  OrbitCamera& camera() { return camera_; }
  ViewportTarget* viewportTarget() { return viewport_.get(); }
  // Where the viewport image was drawn in the last frame (screen pixels).
  struct Rect {
    float x = 0, y = 0, w = 0, h = 0;
  };
  Rect viewportRect() const { return viewport_rect_; }
  // Window title: "Stewart Workbench - dlr_8dof.json *" (the star: unsaved changes).
  std::string title() const;
  // The user asked to close the window: prompts when there are unsaved changes.
  void requestQuit();
  bool shouldQuit() const { return state_->quit_requested; }
  double framesPerSecond() const { return fps_; }
  long frameCount() const { return frames_; }

  // Sets the camera to a preset ("front", "side", "top", "isometric") of the current model.
  void setCameraPreset(const std::string& name);

 private:
  void drawMenuBar();
  void drawViewportWindow(float x, float y, float w, float h);
  void drawPanelsWindow(float x, float y, float w, float h);
  void drawStatusBar(float y, float w, float h);
  void drawPrompts();
  void handleShortcuts();
  void showProjectPanel(bool focus_open, bool focus_save_as);
  void requestNewProject();
  Scene currentScene() const;
  std::string viewportKey() const;
  void saveRequestedViewportImage();  // the Render panel's request, on the GL thread

  int viewport_msaa_ = 4;
  std::unique_ptr<workbench::AppState> state_;
  panels::PanelStates panels_;
  OrbitCamera camera_;
  std::optional<std::filesystem::path> framed_path_;  // the camera is framed once per opened project
  std::unique_ptr<ViewportTarget> viewport_;
  Rect viewport_rect_;
  std::string viewport_key_;  // of the picture in the viewport texture
  bool camera_dragging_ = false;
  int viewport_w_ = 640, viewport_h_ = 480;
  double fps_ = 0.0;
  int fps_frames_ = 0;
  double fps_since_ = 0.0;         // s, by clock_
  std::function<double()> clock_;  // GuiOptions::clock, or the wall clock
  long frames_ = 0;
};

}  // namespace stewart::gui
