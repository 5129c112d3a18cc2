#include "app/gui/gui_app.hpp"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "app/render/image.hpp"
#include "engine/scene/scene_builder.hpp"
#include "panels/widgets.hpp"

namespace stewart::gui {

namespace {
constexpr float kTimelineHeight = 150.0f;
constexpr float kStatusHeight = 26.0f;
constexpr ImGuiWindowFlags kFixedWindow = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                          ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;

// Key indices are GLFW key codes in both backends (the headless backend maps them the same way).
constexpr int kKeyS = 83, kKeyZ = 90, kKeyY = 89, kKeyO = 79, kKeyN = 78;

// Wall-clock seconds since the call.
std::function<double()> wallClock() {
  return [start = std::chrono::steady_clock::now()] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
}
}  // namespace

GuiApp::GuiApp(const GuiOptions& options)
    : viewport_msaa_(options.viewport_msaa),
      state_(options.state_dir.empty() ? std::make_unique<workbench::AppState>()
                                       : std::make_unique<workbench::AppState>(options.state_dir)),
      clock_(options.clock ? options.clock : wallClock()) {
  auto& s = *state_;
  if (options.clock) s.log.setClock(options.clock);
  s.log.info("Stewart Workbench GUI started");
  if (!options.project.empty()) {
    s.openProject(options.project);
  } else if (options.offer_recovery) {
    // A session that ended without saving left its autosave behind: offer it.
    if (auto newest = s.autosaves.newest()) {
      if (!newest->project_path.empty()) s.openProject(newest->project_path);
      s.recovery_offer = std::move(newest);
    }
  }
  if (!options.offer_recovery) s.recovery_offer.reset();
}

GuiApp::~GuiApp() {
  state_->jobs.cancelAll();
  state_->jobs.waitAll();
}

void GuiApp::initGraphics(const render::GlApi& gl) {
  viewport_ = std::make_unique<ViewportTarget>(gl, viewport_msaa_);
}

std::string GuiApp::title() const {
  return "Stewart Workbench - " + state_->document.displayName() + (state_->document.dirty() ? " *" : "");
}

void GuiApp::requestQuit() {
  state_->queue("quit", [](workbench::AppState& s) {
    s.requestDiscarding("quit", [](workbench::AppState& st) {
      st.discardAutosave();
      st.quit_requested = true;
    });
  });
}

void GuiApp::setCameraPreset(const std::string& name) {
  if (auto project = state_->document.project()) camera_ = OrbitCamera::fromCamera(cameraPreset(project->model, name));
}

void GuiApp::showProjectPanel(bool focus_open, bool focus_save_as) {
  panels_.selected_tab = "Project";
  panels_.project.focus_open = focus_open;
  panels_.project.focus_save_as = focus_save_as;
}

void GuiApp::requestNewProject() {
  state_->queue("new", [](workbench::AppState& s) {
    s.requestDiscarding("start a new project", [](workbench::AppState& a) { a.newProject(); });
  });
}

void GuiApp::handleShortcuts() {
  const ImGuiIO& io = ImGui::GetIO();
  // While a text field is being edited, Ctrl+Z and the others belong to the field.
  if (!io.KeyCtrl || io.WantTextInput) return;
  if (ImGui::IsKeyPressed(kKeyZ, false)) io.KeyShift ? state_->queueRedo() : state_->queueUndo();
  if (ImGui::IsKeyPressed(kKeyY, false)) state_->queueRedo();
  if (ImGui::IsKeyPressed(kKeyS, false)) {
    if (state_->document.path().empty() || io.KeyShift)
      showProjectPanel(false, true);
    else
      state_->queue("save", [](workbench::AppState& s) { s.save(); });
  }
  if (ImGui::IsKeyPressed(kKeyO, false)) showProjectPanel(true, false);
  if (ImGui::IsKeyPressed(kKeyN, false)) requestNewProject();
}

void GuiApp::drawMenuBar() {
  auto& s = *state_;
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    panels::trackItem("menu File");
    if (ImGui::MenuItem("New", "Ctrl+N")) requestNewProject();
    panels::trackItem("menu File/New");
    if (ImGui::MenuItem("Open...", "Ctrl+O")) showProjectPanel(true, false);
    if (ImGui::MenuItem("Save", "Ctrl+S", false, !s.document.path().empty()))
      s.queue("save", [](workbench::AppState& st) { st.save(); });
    panels::trackItem("menu File/Save");
    if (ImGui::MenuItem("Save As...", "Ctrl+Shift+S")) showProjectPanel(false, true);
    if (ImGui::BeginMenu("Recent", !s.recent.paths().empty())) {
      for (const auto& path : s.recent.paths())
        if (ImGui::MenuItem(path.string().c_str())) {
          const auto p = path;
          s.queue("open", [p](workbench::AppState& st) {
            st.requestDiscarding("open " + p.filename().string(), [p](workbench::AppState& a) { a.openProject(p); });
          });
        }
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) requestQuit();
    ImGui::EndMenu();
  } else {
    panels::trackItem("menu File");
  }
  if (ImGui::BeginMenu("Edit")) {
    const std::string undo = "Undo " + s.document.undoLabel();
    const std::string redo = "Redo " + s.document.redoLabel();
    if (ImGui::MenuItem(undo.c_str(), "Ctrl+Z", false, s.document.canUndo())) s.queueUndo();
    panels::trackItem("menu Edit/Undo");
    if (ImGui::MenuItem(redo.c_str(), "Ctrl+Y", false, s.document.canRedo())) s.queueRedo();
    panels::trackItem("menu Edit/Redo");
    ImGui::EndMenu();
  } else {
    panels::trackItem("menu Edit");
  }
  if (ImGui::BeginMenu("View")) {
    for (const auto& preset : cameraPresetNames())
      if (ImGui::MenuItem(("Camera: " + preset).c_str())) setCameraPreset(preset);
    ImGui::EndMenu();
  } else {
    panels::trackItem("menu View");
  }
  ImGui::EndMainMenuBar();
}

void GuiApp::drawUi() {
  panels::widgetRegistry().beginFrame();
  panels_.viewport_camera = camera_.toCamera();
  const ImGuiIO& io = ImGui::GetIO();
  handleShortcuts();
  drawMenuBar();
  const float top = ImGui::GetFrameHeight();
  const float width = io.DisplaySize.x, height = io.DisplaySize.y;
  const float left_w = std::floor(width * 0.58f);
  const float body_h = height - top - kStatusHeight;
  drawViewportWindow(0, top, left_w, body_h - kTimelineHeight);
  {
    ImGui::SetNextWindowPos({0, top + body_h - kTimelineHeight});
    ImGui::SetNextWindowSize({left_w, kTimelineHeight});
    ImGui::Begin("Timeline", nullptr, kFixedWindow);
    panels::PanelScope scope("Timeline");
    panels::drawTimelinePanel(*state_, panels_.timeline);
    ImGui::End();
  }
  drawPanelsWindow(left_w, top, width - left_w, body_h);
  drawStatusBar(height - kStatusHeight, width, kStatusHeight);
  drawPrompts();
}

void GuiApp::drawViewportWindow(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos({x, y});
  ImGui::SetNextWindowSize({w, h});
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {4, 4});
  ImGui::Begin("Viewport", nullptr, kFixedWindow);
  ImGui::PopStyleVar();
  panels::PanelScope scope("Viewport");
  for (const auto& preset : cameraPresetNames()) {
    if (panels::button(preset.c_str())) setCameraPreset(preset);
    ImGui::SameLine();
  }
  int colouring = static_cast<int>(panels_.scene_options.colouring);
  ImGui::SetNextItemWidth(110);
  if (panels::combo("colour##colouring", &colouring, {"none", "position", "velocity", "worst"}))
    panels_.scene_options.colouring = static_cast<LimitColouring>(colouring);
  ImGui::SameLine();
  panels::checkbox("frames", &panels_.scene_options.frames);
  ImGui::SameLine();
  panels::checkbox("grid", &panels_.scene_options.ground_grid);
  if (state_->comparison) {
    ImGui::SameLine();
    panels::checkbox("ghost", &panels_.show_ghost);
  }
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  viewport_w_ = std::max(16, static_cast<int>(avail.x));
  viewport_h_ = std::max(16, static_cast<int>(avail.y));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  viewport_rect_ = {origin.x, origin.y, static_cast<float>(viewport_w_), static_cast<float>(viewport_h_)};
  if (viewport_ && viewport_->texture()) {
    // The texture is bottom-up: flip the v coordinates.
    ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(viewport_->texture())),
                 {static_cast<float>(viewport_w_), static_cast<float>(viewport_h_)}, {0, 1}, {1, 0});
  } else {
    ImGui::Dummy({static_cast<float>(viewport_w_), static_cast<float>(viewport_h_)});
  }
  panels::trackItem("image");
  // Orbit (left drag), pan (right or middle drag, or Shift + left), zoom (wheel).
  ImGui::SetCursorScreenPos(origin);
  ImGui::InvisibleButton(
      "##viewport input", {static_cast<float>(viewport_w_), static_cast<float>(viewport_h_)},
      ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
  const ImGuiIO& io = ImGui::GetIO();
  camera_dragging_ = ImGui::IsItemActive();
  if (ImGui::IsItemActive()) {
    const ImVec2 d = io.MouseDelta;
    if (d.x != 0 || d.y != 0) {
      if (ImGui::IsMouseDown(ImGuiMouseButton_Right) || ImGui::IsMouseDown(ImGuiMouseButton_Middle) || io.KeyShift)
        camera_.pan(d.x, d.y, viewport_h_);
      else
        camera_.orbit(d.x, d.y);
    }
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) camera_.zoom(io.MouseWheel);
  if (!state_->document.validationError().empty()) {
    ImGui::SetCursorScreenPos({origin.x + 6, origin.y + 6});
    ImGui::PushStyleColor(ImGuiCol_Text, panels::toVec4(panels::kErrorColour));
    ImGui::PushTextWrapPos(origin.x + viewport_w_ - 6);
    ImGui::TextUnformatted(("Showing the last valid model. " + state_->document.validationError()).c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopStyleColor();
  }
  ImGui::End();
}

void GuiApp::drawPanelsWindow(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos({x, y});
  ImGui::SetNextWindowSize({w, h});
  ImGui::Begin("Panels", nullptr, kFixedWindow);
  panels::PanelScope tabs("tabs");
  if (ImGui::BeginTabBar("panel tabs")) {
    for (const panels::PanelEntry& panel : panels::panelList()) {
      const bool select = panels_.selected_tab == panel.name;
      const bool open = ImGui::BeginTabItem(panel.name, nullptr, select ? ImGuiTabItemFlags_SetSelected : 0);
      panels::trackItem(panel.name);
      if (open) {
        ImGui::BeginChild(panel.name);
        panels::PanelScope scope(panel.name);
        panel.draw(*state_, panels_);
        ImGui::EndChild();
        ImGui::EndTabItem();
      }
    }
    panels_.selected_tab.clear();
    ImGui::EndTabBar();
  }
  ImGui::End();
}

void GuiApp::drawStatusBar(float y, float w, float h) {
  ImGui::SetNextWindowPos({0, y});
  ImGui::SetNextWindowSize({w, h});
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {6, 4});
  ImGui::Begin("Status", nullptr, kFixedWindow | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  ImGui::PopStyleVar();
  const auto& doc = state_->document;
  ImGui::Text("%s%s", doc.displayName().c_str(), doc.dirty() ? " * unsaved changes" : "");
  ImGui::SameLine();
  if (!doc.validationError().empty()) {
    ImGui::TextColored(panels::toVec4(panels::kErrorColour), "| invalid");
    ImGui::SameLine();
  }
  for (const auto& job : state_->jobs.running()) {
    ImGui::Text("| %s %3.0f %%", job.name.c_str(), job.progress * 100.0);
    ImGui::SameLine();
  }
  ImGui::Text("| %.0f fps", fps_);
  ImGui::End();
}

void GuiApp::drawPrompts() {
  auto& s = *state_;
  if (s.pending_discard && !ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    panels::PanelScope scope("Unsaved changes");
    ImGui::Text("%s has unsaved changes.", s.document.displayName().c_str());
    ImGui::Text("Save them before you %s?", s.pending_discard ? s.pending_discard->what.c_str() : "continue");
    const bool can_save = !s.document.path().empty();
    if (can_save && panels::button("Save")) {
      s.queue("save and continue", [](workbench::AppState& st) {
        if (st.pending_discard && st.save()) {
          auto action = std::move(st.pending_discard->action);
          st.pending_discard.reset();
          action(st);
        }
      });
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (panels::button("Discard")) {
      s.queue("discard changes", [](workbench::AppState& st) {
        if (!st.pending_discard) return;
        auto action = std::move(st.pending_discard->action);
        st.pending_discard.reset();
        st.discardAutosave();
        st.log.info("discarded unsaved changes");
        st.document.markSaved();
        action(st);
      });
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (panels::button("Cancel")) {
      s.queue("cancel", [](workbench::AppState& st) { st.pending_discard.reset(); });
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (s.recovery_offer && !s.pending_discard && !ImGui::IsPopupOpen("Recover unsaved changes"))
    ImGui::OpenPopup("Recover unsaved changes");
  if (ImGui::BeginPopupModal("Recover unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    panels::PanelScope scope("Recover");
    if (s.recovery_offer) {
      const auto& offer = *s.recovery_offer;
      ImGui::Text("The last session ended without saving %s.",
                  offer.project_path.empty() ? "an untitled project" : offer.project_path.string().c_str());
      ImGui::Text("Autosaved at %s (%s).", offer.saved_utc.c_str(), offer.file.string().c_str());
    }
    if (panels::button("Recover")) {
      s.queue("recover", [](workbench::AppState& st) { st.acceptRecovery(); });
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (panels::button("Discard")) {
      s.queue("decline recovery", [](workbench::AppState& st) { st.declineRecovery(); });
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void GuiApp::update(double dt_s) {
  auto& s = *state_;
  s.applyQueued();
  s.jobs.poll(s);
  s.applyQueued();  // commands queued by finished jobs
  if (const auto* motion = s.selectedMotion()) s.timeline.advance(*motion, dt_s);
  s.autosaveIfDue();
  // Frame the camera on the first model that compiles (and after opening another project).
  if (s.document.project() && (!framed_path_ || *framed_path_ != s.document.path())) {
    setCameraPreset("isometric");
    framed_path_ = s.document.path();
  }
  ++frames_;
  // Frames per second of the app's clock: wall time, or a scripted run's
  // script time (which steps the timeline by 1/60 s, whatever the real rate).
  const double now = clock_();
  if (fps_frames_++ == 0) fps_since_ = now;
  const double elapsed = now - fps_since_;
  if (elapsed >= 0.5) {
    fps_ = (fps_frames_ - 1) / elapsed;
    fps_frames_ = 0;
  }
}

Scene GuiApp::currentScene() const {
  auto project = state_->document.project();
  if (!project) return Scene{};
  SceneOptions options = panels_.scene_options;
  options.custom_camera = camera_.toCamera();
  Scene scene = buildScene(project->model, state_->currentSceneState(), options);
  if (panels_.show_ghost && state_->comparison && state_->comparison->project) {
    // The second design as a translucent ghost at the same pose.
    const auto& other = state_->comparison->project->model;
    SceneOptions ghost_options;
    ghost_options.colouring = LimitColouring::None;
    ghost_options.frames = ghost_options.ground_grid = ghost_options.path = false;
    SceneState ghost_state = state_->currentSceneState();
    ghost_state.reference_pose.reset();
    ghost_state.path.clear();
    Scene ghost = buildScene(other, ghost_state, ghost_options);
    for (Shape& shape : ghost.shapes) {
      shape.colour = {0.35f, 0.45f, 0.95f, 0.3f};
      shape.label = "ghost " + shape.label;
      scene.shapes.push_back(std::move(shape));
    }
    scene.updateBounds();
  }
  return scene;
}

std::string GuiApp::viewportKey() const {
  // Everything the picture depends on; llvmpipe is too slow to redraw an unchanged scene every frame.
  const auto& s = *state_;
  const Camera c = camera_.toCamera();
  char key[512];
  std::snprintf(key, sizeof key, "%p|%ld|%d|%.9g|%ld|%.9g %.9g %.9g|%.9g %.9g %.9g|%.6g|%d%d%d%d|%p|%dx%d",
                static_cast<const void*>(s.document.project().get()), s.document.compiledRevision(), s.selected_motion,
                s.timeline.time, s.motions_revision, c.eye.x(), c.eye.y(), c.eye.z(), c.target.x(), c.target.y(),
                c.target.z(), c.fov_y, static_cast<int>(panels_.scene_options.colouring), panels_.scene_options.frames,
                panels_.scene_options.ground_grid, panels_.show_ghost,
                static_cast<const void*>(s.comparison ? s.comparison->project.get() : nullptr), viewport_w_,
                viewport_h_);
  return key;
}

void GuiApp::renderViewport() {
  if (!viewport_) return;
  // In motion (playing, or the camera being dragged) frames skip multisampling; the still picture gets it.
  const bool in_motion = state_->timeline.playing || camera_dragging_;
  std::string key = viewportKey() + (in_motion ? "|moving" : "|still");
  if (key == viewport_key_ && viewport_->texture()) return saveRequestedViewportImage();
  viewport_->render(currentScene(), viewport_w_, viewport_h_, !in_motion);
  viewport_key_ = std::move(key);
  saveRequestedViewportImage();
}

void GuiApp::saveRequestedViewportImage() {
  auto& request = panels_.render.viewport_png_request;
  if (request.empty() || !viewport_) return;
  const std::filesystem::path path = request;
  request.clear();
  try {
    if (!path.parent_path().empty()) std::filesystem::create_directories(path.parent_path());
    render::writePng(viewport_->read(), path);
    state_->log.info("saved the viewport to " + path.string());
  } catch (const std::exception& e) {
    state_->log.error("cannot save the viewport: " + std::string(e.what()));
  }
}

}  // namespace stewart::gui
