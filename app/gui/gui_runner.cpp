#include "app/gui/gui_runner.hpp"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <thread>

#include "app/gui/imgui_gl_backend.hpp"
#include "app/gui/script.hpp"
#include "app/render/gl_api.hpp"
#include "app/render/image.hpp"
#include "app/render/offscreen_context.hpp"
#include "app/window/window_context.hpp"
#include "engine/core/error.hpp"
#include "panels/widgets.hpp"

namespace stewart::gui {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kScriptFrameTime = 1.0 / 60.0;
// Script waits: at most one frame per interval while jobs run, and the
// default time without job progress after which a wait fails.
constexpr double kWaitFrameInterval = 0.2;
constexpr double kDefaultStallLimit = 120.0;

// A script step failed: the message names the line; the exit code says why.
struct ScriptFailure {
  std::string message;
  int exit_code;
};

// Where frames go: the backend owns the context and presents frames.
class Backend {
 public:
  virtual ~Backend() = default;
  virtual void beginFrame() = 0;  // platform new-frame (window input, display size)
  virtual void present() = 0;     // after the draw data is rendered
  virtual render::Image readScreen() = 0;
  virtual bool closeRequested() = 0;
  virtual void setTitle(const std::string&) {}
  // Binds the framebuffer the UI is drawn into and clears it.
  virtual void bindScreen() = 0;
  virtual const render::GlApi& gl() const = 0;
};

void mapKeys(ImGuiIO& io) {
  // GLFW key codes, as imgui_impl_glfw maps them: scripts and shortcuts use one set.
  io.KeyMap[ImGuiKey_Tab] = GLFW_KEY_TAB;
  io.KeyMap[ImGuiKey_LeftArrow] = GLFW_KEY_LEFT;
  io.KeyMap[ImGuiKey_RightArrow] = GLFW_KEY_RIGHT;
  io.KeyMap[ImGuiKey_UpArrow] = GLFW_KEY_UP;
  io.KeyMap[ImGuiKey_DownArrow] = GLFW_KEY_DOWN;
  io.KeyMap[ImGuiKey_PageUp] = GLFW_KEY_PAGE_UP;
  io.KeyMap[ImGuiKey_PageDown] = GLFW_KEY_PAGE_DOWN;
  io.KeyMap[ImGuiKey_Home] = GLFW_KEY_HOME;
  io.KeyMap[ImGuiKey_End] = GLFW_KEY_END;
  io.KeyMap[ImGuiKey_Insert] = GLFW_KEY_INSERT;
  io.KeyMap[ImGuiKey_Delete] = GLFW_KEY_DELETE;
  io.KeyMap[ImGuiKey_Backspace] = GLFW_KEY_BACKSPACE;
  io.KeyMap[ImGuiKey_Space] = GLFW_KEY_SPACE;
  io.KeyMap[ImGuiKey_Enter] = GLFW_KEY_ENTER;
  io.KeyMap[ImGuiKey_Escape] = GLFW_KEY_ESCAPE;
  io.KeyMap[ImGuiKey_KeyPadEnter] = GLFW_KEY_KP_ENTER;
  io.KeyMap[ImGuiKey_A] = GLFW_KEY_A;
  io.KeyMap[ImGuiKey_C] = GLFW_KEY_C;
  io.KeyMap[ImGuiKey_V] = GLFW_KEY_V;
  io.KeyMap[ImGuiKey_X] = GLFW_KEY_X;
  io.KeyMap[ImGuiKey_Y] = GLFW_KEY_Y;
  io.KeyMap[ImGuiKey_Z] = GLFW_KEY_Z;
}

render::Image readBoundFramebuffer(const render::GlApi& gl, int width, int height) {
  render::Image image = render::readPixelsTopDown(gl, width, height);
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;  // the UI is opaque
  return image;
}

class HeadlessBackend : public Backend {
 public:
  HeadlessBackend(int width, int height) : width_(width), height_(height) {
    std::string missing;
    if (!render::loadGlFunctions(gl_, &render::OffscreenContext::getProcAddress, &missing))
      throw std::runtime_error("OSMesa context: " + missing);
    gl_.GenFramebuffers(1, &fbo_);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.GenRenderbuffers(1, &colour_);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, colour_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("headless GUI: the framebuffer is incomplete");
    initImGuiOpenGl(&render::OffscreenContext::getProcAddress);
    mapKeys(ImGui::GetIO());
  }
  ~HeadlessBackend() override {
    shutdownImGuiOpenGl();
    gl_.DeleteFramebuffers(1, &fbo_);
    gl_.DeleteRenderbuffers(1, &colour_);
  }
  void beginFrame() override {
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = {static_cast<float>(width_), static_cast<float>(height_)};
    io.DeltaTime = static_cast<float>(kScriptFrameTime);
    imGuiOpenGlNewFrame();
  }
  void bindScreen() override {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.Viewport(0, 0, width_, height_);
    gl_.ClearColor(0.1f, 0.1f, 0.12f, 1.0f);
    gl_.Clear(GL_COLOR_BUFFER_BIT);
  }
  void present() override {}
  render::Image readScreen() override {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
    return readBoundFramebuffer(gl_, width_, height_);
  }
  bool closeRequested() override { return false; }
  const render::GlApi& gl() const override { return gl_; }

 private:
  render::OffscreenContext context_;  // created first: current while the rest is built
  render::GlApi gl_;
  int width_, height_;
  unsigned fbo_ = 0, colour_ = 0;
};

class WindowBackend : public Backend {
 public:
  WindowBackend(int width, int height, bool scripted, bool unthrottled)
      : window_(width, height, "Stewart Workbench", true, 0), scripted_(scripted) {
    std::string missing;
    if (!render::loadGlFunctions(gl_, &window::WindowContext::getProcAddress, &missing))
      throw std::runtime_error("GLFW context: " + missing);
    glfwSwapInterval(unthrottled ? 0 : 1);
    // A script drives the input itself; otherwise GLFW's callbacks feed ImGui.
    ImGui_ImplGlfw_InitForOpenGL(window_.handle(), !scripted_);
    initImGuiOpenGl(&window::WindowContext::getProcAddress);
    if (scripted_) mapKeys(ImGui::GetIO());
  }
  ~WindowBackend() override {
    shutdownImGuiOpenGl();
    ImGui_ImplGlfw_Shutdown();
  }
  void beginFrame() override {
    window_.pollEvents();
    const double dt = scripted_ ? kScriptFrameTime : 0.0;
    ImGuiIO& io = ImGui::GetIO();
    const ImVec2 mouse = io.MousePos;
    bool down[5];
    std::copy(std::begin(io.MouseDown), std::end(io.MouseDown), down);
    ImGui_ImplGlfw_NewFrame();  // display size, time step, (unscripted) mouse
    if (scripted_) {
      io.MousePos = mouse;  // the script's mouse, not the real pointer's
      std::copy(std::begin(down), std::end(down), io.MouseDown);
      io.DeltaTime = static_cast<float>(dt);
    }
    imGuiOpenGlNewFrame();
  }
  void bindScreen() override {
    const auto [w, h] = window_.framebufferSize();
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl_.Viewport(0, 0, w, h);
    gl_.ClearColor(0.1f, 0.1f, 0.12f, 1.0f);
    gl_.Clear(GL_COLOR_BUFFER_BIT);
  }
  void present() override { window_.swapBuffers(); }
  render::Image readScreen() override {
    const auto [w, h] = window_.framebufferSize();
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl_.ReadBuffer(GL_BACK);
    return readBoundFramebuffer(gl_, w, h);
  }
  bool closeRequested() override {
    if (!window_.shouldClose()) return false;
    glfwSetWindowShouldClose(window_.handle(), GLFW_FALSE);  // the app decides (unsaved changes)
    return true;
  }
  void setTitle(const std::string& title) override {
    if (title != title_) glfwSetWindowTitle(window_.handle(), (title_ = title).c_str());
  }
  const render::GlApi& gl() const override { return gl_; }

 private:
  window::WindowContext window_;
  render::GlApi gl_;
  bool scripted_;
  std::string title_;
};

void printFpsReport(const std::vector<double>& frame_times, bool headless, const std::string& what = {}) {
  // A whole run skips its two start-up frames; a measured stretch counts every frame.
  const std::size_t skip = what.empty() ? 2 : 0;
  if (frame_times.size() < skip + 1) return;
  std::vector<double> sorted(frame_times.begin() + skip, frame_times.end());
  std::sort(sorted.begin(), sorted.end());
  double total = 0;
  for (double t : sorted) total += t;
  const double mean = total / sorted.size();
  std::printf(
      "fps report (%s%s%s): %zu frames, mean frame %.2f ms (%.1f fps), median %.2f ms, 95th percentile %.2f ms\n",
      headless ? "headless OSMesa" : "window", what.empty() ? "" : ", ", what.c_str(), sorted.size(), mean * 1e3,
      1.0 / mean, sorted[sorted.size() / 2] * 1e3, sorted[sorted.size() * 95 / 100] * 1e3);
}

// Scripted input: what the next frame sees.
struct InputFrame {
  std::optional<ImVec2> mouse;
  bool buttons[3] = {false, false, false};
  float wheel = 0.0f;
  std::vector<int> keys;  // held during the frame
  bool ctrl = false, shift = false, alt = false;
  std::string characters;
};

class Driver {
 public:
  Driver(Backend& backend, GuiApp& app, const GuiRunOptions& options, std::shared_ptr<std::atomic<long>> frames_drawn)
      : backend_(backend), app_(app), options_(options), frames_drawn_(std::move(frames_drawn)) {}

  // One frame: input, UI, update, viewport, present. Returns the frame time.
  double frame(const InputFrame* input) {
    const auto start = Clock::now();
    backend_.beginFrame();
    ImGuiIO& io = ImGui::GetIO();
    if (input) applyInput(io, *input);
    ImGui::NewFrame();
    app_.drawUi();
    ImGui::Render();
    const double dt = input || options_.headless || !options_.script.empty() ? kScriptFrameTime : io.DeltaTime;
    app_.update(dt);
    app_.renderViewport();
    backend_.bindScreen();
    renderImGuiDrawData();
    backend_.setTitle(app_.title());
    last_frame_ = Clock::now();
    frame_times_.push_back(std::chrono::duration<double>(last_frame_ - start).count());
    ++*frames_drawn_;
    if (wants_screenshot_) {
      final_image_ = backend_.readScreen();
      wants_screenshot_ = false;
    }
    backend_.present();
    return frame_times_.back();
  }

  void runScript(const Script& script) {
    for (const ScriptCommand& command : script.commands) {
      where_ = script.source + ":" + std::to_string(command.line);
      if (command.name == "quit") return;
      execute(command);
    }
  }

  void runInteractive() {
    while (!app_.shouldQuit()) {
      if (backend_.closeRequested()) app_.requestQuit();
      frame(nullptr);
      if (options_.max_frames > 0 && app_.frameCount() >= options_.max_frames) break;
    }
  }

  render::Image screenshot() {
    wants_screenshot_ = true;
    frame(held_.get());
    return final_image_;
  }

  const std::vector<double>& frameTimes() const { return frame_times_; }

 private:
  void applyInput(ImGuiIO& io, const InputFrame& in) {
    if (in.mouse) io.MousePos = *in.mouse;
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = in.buttons[b];
    io.MouseWheel = in.wheel;
    std::fill(std::begin(io.KeysDown), std::end(io.KeysDown), false);
    for (int key : in.keys) io.KeysDown[key] = true;
    io.KeyCtrl = in.ctrl;
    io.KeyShift = in.shift;
    io.KeyAlt = in.alt;
    for (unsigned char c : in.characters) io.AddInputCharacter(c);
  }

  [[noreturn]] void fail(const std::string& message, int code = 1) {
    throw ScriptFailure{where_ + ": " + message, code};
  }

  ImVec2 point(const std::vector<std::string>& args, std::size_t first) {
    if (args.size() > first + 1) {
      try {
        return {std::stof(args[first]), std::stof(args[first + 1])};
      } catch (const std::exception&) {
        fail("expected pixel coordinates X Y, got \"" + args[first] + " " + args[first + 1] + "\"", 2);
      }
    }
    const std::string& name = args[first];
    // The widget may appear only after a frame (a tab just selected): try a few frames.
    for (int attempt = 0; attempt < 6; ++attempt) {
      if (auto rect = panels::widgetRegistry().find(name)) {
        if (rect->count > 1)
          fail(std::to_string(rect->count) + " widgets are named \"" + name + "\": click one by its pixel position", 2);
        if (rect->visible) {
          if (std::getenv("STEWART_GUI_TRACE"))
            std::printf("%s: %s at %.0f %.0f\n", where_.c_str(), name.c_str(), rect->centre().x, rect->centre().y);
          return rect->centre();
        }
        panels::widgetRegistry().requestScrollTo(name);  // scrolled away: bring it into view first
      }
      frame(held_.get());
    }
    std::string similar;
    for (const auto& n : panels::widgetRegistry().names())
      if (n.find(name.substr(0, name.find('/'))) == 0) similar += "\n  " + n;
    fail("no widget named \"" + name + "\" in the last frame" +
             (similar.empty() ? std::string(" (run `widgets` to list them)") : "; widgets of that panel:" + similar),
         2);
  }

  void hold(InputFrame next, int frames = 1) {
    held_ = std::make_unique<InputFrame>(std::move(next));
    for (int i = 0; i < frames; ++i) frame(held_.get());
  }

  InputFrame mouseAt(ImVec2 p) {
    InputFrame in;
    in.mouse = p;
    return in;
  }

  void click(ImVec2 p, int clicks = 1) {
    // Arrive with a small move: ImGui ignores hovering until the mouse moves
    // (keyboard navigation) and decides it from the previous frame.
    hold(mouseAt({p.x - 2.0f, p.y - 1.0f}));
    hold(mouseAt(p));
    for (int i = 0; i < clicks; ++i) {
      InputFrame down = mouseAt(p);
      down.buttons[0] = true;
      hold(down);
      hold(mouseAt(p));
    }
    // A button acts on release and its command applies after that frame's UI: one more frame
    // draws (and registers) the widgets as they are after the click.
    frame(held_.get());
  }

  void chord(const std::string& text) {
    InputFrame in = held_ ? *held_ : InputFrame{};
    in.buttons[0] = in.buttons[1] = in.buttons[2] = false;
    in.wheel = 0;
    in.characters.clear();
    std::string rest = text;
    std::transform(rest.begin(), rest.end(), rest.begin(), [](unsigned char c) { return std::tolower(c); });
    static const std::map<std::string, int> named = {
        {"enter", GLFW_KEY_ENTER}, {"return", GLFW_KEY_ENTER},        {"escape", GLFW_KEY_ESCAPE},
        {"tab", GLFW_KEY_TAB},     {"backspace", GLFW_KEY_BACKSPACE}, {"delete", GLFW_KEY_DELETE},
        {"left", GLFW_KEY_LEFT},   {"right", GLFW_KEY_RIGHT},         {"up", GLFW_KEY_UP},
        {"down", GLFW_KEY_DOWN},   {"home", GLFW_KEY_HOME},           {"end", GLFW_KEY_END},
        {"space", GLFW_KEY_SPACE},
    };
    std::size_t start = 0;
    int key = -1;
    while (start <= rest.size()) {
      const std::size_t plus = rest.find('+', start);
      const std::string part = rest.substr(start, plus == std::string::npos ? std::string::npos : plus - start);
      if (part == "ctrl")
        in.ctrl = true;
      else if (part == "shift")
        in.shift = true;
      else if (part == "alt")
        in.alt = true;
      else if (auto it = named.find(part); it != named.end())
        key = it->second;
      else if (part.size() == 1 && std::isalnum(static_cast<unsigned char>(part[0])))
        key = std::toupper(part[0]);
      else
        fail("unknown key \"" + part + "\" in \"" + text + "\"", 2);
      if (plus == std::string::npos) break;
      start = plus + 1;
    }
    if (key < 0) fail("no key in \"" + text + "\"", 2);
    in.keys = {key};
    hold(in);
    in.keys.clear();
    in.ctrl = in.shift = in.alt = false;
    hold(in);
  }

  void typeText(const std::string& text) {
    InputFrame in = held_ ? *held_ : InputFrame{};
    in.characters = text;
    hold(in);
    in.characters.clear();
    hold(in);
  }

  bool parseBool(const std::string& s) {
    if (s == "true") return true;
    if (s == "false") return false;
    fail("expected true or false, got \"" + s + "\"", 2);
  }

  double parseNumber(const std::string& s) {
    try {
      std::size_t used = 0;
      const double v = std::stod(s, &used);
      if (used == s.size()) return v;
    } catch (const std::exception&) {
    }
    fail("expected a number, got \"" + s + "\"", 2);
  }

  // Progress of every job (fraction and status line), to tell a slow job from a stalled one.
  static std::string progressSignature(const std::vector<workbench::JobInfo>& jobs) {
    std::string signature;
    for (const auto& job : jobs)
      signature += std::to_string(job.id) + ":" + std::to_string(job.progress) + ":" + job.status + "\n";
    return signature;
  }

  static std::string describeJobs(const std::vector<workbench::JobInfo>& jobs) {
    std::string text;
    for (const auto& job : jobs) {
      if (!text.empty()) text += ", ";
      text += job.name + " at " + std::to_string(static_cast<int>(job.progress * 100)) + " %" +
              (job.status.empty() ? "" : " (" + job.status + ")");
    }
    return text.empty() ? "none" : text;
  }

  // Runs frames until `done()` holds. A progress watchdog, not a deadline: it
  // fails only when no job's progress or status changed for stall_limit_s, so
  // a slow job on a busy machine still finishes. While waiting it draws at
  // most one frame per kWaitFrameInterval (the GUI must not take the CPU from
  // the job it waits for), and one at once when a job has finished (its
  // result is applied in that frame).
  template <class Done>
  void waitWhileJobsProgress(double stall_limit_s, const std::string& what, Done done) {
    const auto stall_limit = std::chrono::duration<double>(stall_limit_s);
    const auto frame_interval = std::chrono::duration<double>(kWaitFrameInterval);
    auto last_progress = Clock::now(), last_frame = Clock::now();
    std::string signature = progressSignature(app_.state().jobs.running());
    while (!done()) {
      const std::vector<workbench::JobInfo> jobs = app_.state().jobs.running();
      const bool any_finished = std::any_of(jobs.begin(), jobs.end(), [](const auto& j) { return j.finished; });
      const auto now = Clock::now();
      if (std::string current = progressSignature(jobs); current != signature) {
        signature = std::move(current);
        last_progress = now;
      } else if (now - last_progress > stall_limit) {
        fail(what + ": no background job progressed for " + std::to_string(static_cast<int>(stall_limit_s)) +
             " s (jobs: " + describeJobs(jobs) + ")");
      }
      if (any_finished || now - last_frame >= frame_interval) {
        frame(held_.get());
        last_frame = Clock::now();
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }

  void waitJobs(double stall_limit_s) {
    // A job started by the last click is queued and started during that frame's update.
    frame(held_.get());
    waitWhileJobsProgress(stall_limit_s, "wait_jobs", [&] { return !app_.state().jobs.anyRunning(); });
    frame(held_.get());  // the finished job's result is drawn
  }

  // Until every running job has reported at least `fraction` of its
  // progress, so a following Cancel meets a job that runs (a fixed `wait`
  // assumed the job would neither finish nor still be starting by then).
  void waitProgress(double fraction, double stall_limit_s) {
    if (!(fraction >= 0.0 && fraction <= 1.0))
      fail("wait_progress: the fraction must be between 0 and 1, got " + std::to_string(fraction), 2);
    frame(held_.get());
    waitWhileJobsProgress(stall_limit_s, "wait_progress", [&] {
      const auto jobs = app_.state().jobs.running();
      if (jobs.empty()) fail("wait_progress: no background job is running (did the last click start one?)");
      for (const auto& job : jobs)
        if (job.finished)
          fail("wait_progress: " + job.name + " finished before " + std::to_string(static_cast<int>(fraction * 100)) +
               " % of its progress was seen");
      return std::all_of(jobs.begin(), jobs.end(), [&](const auto& j) { return j.progress >= fraction; });
    });
    frame(held_.get());  // the progress is drawn
  }

  void execute(const ScriptCommand& c) {
    const auto& a = c.args;
    auto& state = app_.state();
    if (c.name == "frames") {
      const int n = static_cast<int>(parseNumber(a[0]));
      for (int i = 0; i < n; ++i) frame(held_.get());
    } else if (c.name == "move") {
      const ImVec2 p = point(a, 0);
      hold(mouseAt({p.x - 2.0f, p.y - 1.0f}));
      hold(mouseAt(p));
    } else if (c.name == "click") {
      click(point(a, 0));
    } else if (c.name == "double_click") {
      click(point(a, 0), 2);
    } else if (c.name == "drag") {
      const ImVec2 from = point(a, 0), to = point(a, 2);
      const int button = a.size() > 4 ? (a[4] == "right" ? 1 : a[4] == "middle" ? 2 : 0) : 0;
      hold(mouseAt(from));
      for (int step = 0; step <= 8; ++step) {
        InputFrame in = mouseAt({from.x + (to.x - from.x) * step / 8.0f, from.y + (to.y - from.y) * step / 8.0f});
        in.buttons[button] = true;
        hold(in);
      }
      hold(mouseAt(to));
    } else if (c.name == "scroll") {
      const ImVec2 p = a.size() == 3 ? point(a, 0) : point({a[0]}, 0);
      InputFrame in = mouseAt(p);
      hold(in);
      in.wheel = static_cast<float>(parseNumber(a.back()));
      hold(in);
      in.wheel = 0;
      hold(in);
    } else if (c.name == "key") {
      chord(a[0]);
    } else if (c.name == "type") {
      typeText(a[0]);
    } else if (c.name == "set") {
      click(point({a[0]}, 0));
      chord("ctrl+a");
      typeText(a[1]);
      chord("enter");
      frame(held_.get());
    } else if (c.name == "tab") {
      click(point({"tabs/" + a[0]}, 0));
    } else if (c.name == "wait_jobs") {
      const double stall_limit = a.empty() ? kDefaultStallLimit : parseNumber(a[0]);
      if (!(stall_limit > 0.0)) fail("wait_jobs: the limit must be a positive number of seconds", 2);
      waitJobs(stall_limit);
    } else if (c.name == "wait_progress") {
      waitProgress(parseNumber(a[0]), a.size() > 1 ? parseNumber(a[1]) : kDefaultStallLimit);
    } else if (c.name == "wait") {
      const auto until = Clock::now() + std::chrono::duration<double>(parseNumber(a[0]));
      while (Clock::now() < until) frame(held_.get());
    } else if (c.name == "screenshot") {
      const bool viewport_only = a.size() > 1 && a[1] == "viewport";
      if (a.size() > 1 && !viewport_only) fail("screenshot takes FILE [viewport], got \"" + a[1] + "\"", 2);
      render::Image image = screenshot();
      if (viewport_only && app_.viewportTarget()) image = app_.viewportTarget()->read();
      render::writePng(image, a[0]);
      std::printf("screenshot %s (%dx%d)\n", a[0].c_str(), image.width, image.height);
    } else if (c.name == "expect_dirty") {
      if (state.document.dirty() != parseBool(a[0]))
        fail(std::string("expected the document ") + (parseBool(a[0]) ? "dirty" : "clean") + ", it is " +
             (state.document.dirty() ? "dirty" : "clean"));
    } else if (c.name == "expect_value") {
      expectValue(a);
    } else if (c.name == "expect_log") {
      if (!state.log.contains(a[0])) fail("no log line contains \"" + a[0] + "\"");
    } else if (c.name == "expect_no_errors") {
      if (const int n = state.log.count(workbench::LogLevel::Error); n > 0) {
        std::string last;
        for (const auto& e : state.log.entries())
          if (e.level == workbench::LogLevel::Error) last = e.text;
        fail("the log has " + std::to_string(n) + " errors; the last: " + last);
      }
    } else if (c.name == "expect_motion") {
      bool found = false;
      for (const auto& m : state.motions) found = found || m.name == a[0];
      if (!found) fail("the timeline has no motion \"" + a[0] + "\"");
    } else if (c.name == "expect_viewport_differs" || c.name == "expect_viewport_matches") {
      compareViewport(c);
    } else if (c.name == "measure_fps") {
      const std::size_t first = frame_times_.size();
      const int n = static_cast<int>(parseNumber(a[0]));
      for (int i = 0; i < n; ++i) frame(held_.get());
      printFpsReport({frame_times_.begin() + first, frame_times_.end()}, options_.headless, where_);
      if (const ImDrawData* data = ImGui::GetDrawData())
        std::printf("  last frame: %d vertices, %d indices in %d draw lists\n", data->TotalVtxCount,
                    data->TotalIdxCount, data->CmdListsCount);
    } else if (c.name == "widgets") {
      for (const auto& name : panels::widgetRegistry().names()) std::printf("%s\n", name.c_str());
    }
  }

  void expectValue(const std::vector<std::string>& a) {
    const auto& doc = app_.state().document.json();
    nlohmann::json::json_pointer where;
    try {
      where = nlohmann::json::json_pointer(a[0]);
    } catch (const std::exception& e) {
      fail("\"" + a[0] + "\" is not a JSON pointer: " + e.what(), 2);
    }
    if (!doc.contains(where)) fail("the document has no " + a[0]);
    const auto& value = doc.at(where);
    if (value.is_number()) {
      const double expected = parseNumber(a[1]);
      const double tolerance = a.size() > 2 ? parseNumber(a[2]) : 1e-12 * std::max(1.0, std::abs(expected));
      if (std::abs(value.get<double>() - expected) > tolerance)
        fail(a[0] + " is " + value.dump() + ", expected " + a[1] + " within " + std::to_string(tolerance));
    } else if (value.dump() != a[1] && !(value.is_string() && value.get<std::string>() == a[1])) {
      fail(a[0] + " is " + value.dump() + ", expected " + a[1]);
    }
  }

  void compareViewport(const ScriptCommand& c) {
    if (!app_.viewportTarget()) fail("no viewport", 2);
    // The picture of the last frame, without drawing another: an edit must show in the frame that applied it.
    const render::Image now = app_.viewportTarget()->read();
    const render::Image before = render::readPng(c.args[0]);
    const auto diff = render::compareImages(now, before, 8);
    const bool matches_wanted = c.name == "expect_viewport_matches";
    const double tolerance = matches_wanted && c.args.size() > 1 ? parseNumber(c.args[1]) : 0.001;
    std::printf("%s %s: %.4f %% of the pixels differ\n", c.name.c_str(), c.args[0].c_str(),
                diff.fraction_differing * 100.0);
    if (matches_wanted && diff.fraction_differing > tolerance)
      fail("the viewport differs from " + c.args[0] + " in " + std::to_string(diff.fraction_differing * 100.0) +
           " % of its pixels (allowed " + std::to_string(tolerance * 100.0) + " %)");
    if (!matches_wanted && diff.fraction_differing <= 0.001)
      fail("the viewport still matches " + c.args[0] + " (" + std::to_string(diff.fraction_differing * 100.0) +
           " % of the pixels differ)");
  }

  Backend& backend_;
  GuiApp& app_;
  const GuiRunOptions& options_;
  std::unique_ptr<InputFrame> held_;
  std::string where_;
  Clock::time_point last_frame_;
  std::vector<double> frame_times_;
  std::shared_ptr<std::atomic<long>> frames_drawn_;  // the script clock of the log
  bool wants_screenshot_ = false;
  render::Image final_image_;
};

}  // namespace

int runGui(const GuiRunOptions& options) {
  std::optional<Script> script;
  if (!options.script.empty()) script = readScript(options.script);  // InputError before any window opens
  if (options.width < 320 || options.height < 240 || options.width > 8192 || options.height > 8192)
    throw InputError("--size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                     ": expected between 320x240 and 8192x8192");

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to remember
  io.ConfigFlags |= ImGuiConfigFlags_NavEnableKeyboard;
  ImGui::StyleColorsLight();
  ImGui::GetStyle().FrameRounding = 2.0f;

  int code = 0;
  {
    // The backend outlives the app: the app's viewport frees GL objects in the backend's context.
    std::unique_ptr<Backend> backend;
    try {
      if (options.headless)
        backend = std::make_unique<HeadlessBackend>(options.width, options.height);
      else
        backend = std::make_unique<WindowBackend>(options.width, options.height, script.has_value(),
                                                  options.fps_report || options.max_frames > 0);
    } catch (const std::exception& e) {
      ImGui::DestroyContext();
      throw InputError(std::string("cannot start the GUI: ") + e.what() +
                       (options.headless ? "" : " (no display? try --headless, or xvfb-run -a stewart gui ...)"));
    }
    // Scripted and headless runs keep script time (frames x 1/60 s) for the
    // log and the status bar's frame rate, so what they draw does not depend
    // on how fast the machine is.
    GuiOptions app_options = options.app;
    const auto frames_drawn = std::make_shared<std::atomic<long>>(0);
    if (script || options.headless)
      app_options.clock = [frames_drawn] { return static_cast<double>(frames_drawn->load()) * kScriptFrameTime; };
    GuiApp app(app_options);
    app.initGraphics(backend->gl());
    Driver driver(*backend, app, options, frames_drawn);
    try {
      // A few frames first: windows that size themselves are hidden on their
      // first frame and tab bars lay out their tabs over the first two.
      for (int i = 0; i < 4; ++i) driver.frame(nullptr);
      if (script)
        driver.runScript(*script);
      else if (options.headless)
        for (long i = 0; i < (options.max_frames > 0 ? options.max_frames : 3); ++i) driver.frame(nullptr);
      else
        driver.runInteractive();
      if (!options.screenshot.empty()) {
        const render::Image image = driver.screenshot();
        render::writePng(image, options.screenshot);
        std::printf("screenshot %s (%dx%d)\n", options.screenshot.string().c_str(), image.width, image.height);
      }
    } catch (const ScriptFailure& failure) {
      std::fprintf(stderr, "stewart gui: %s\n", failure.message.c_str());
      code = failure.exit_code;
    }
    if (options.fps_report) printFpsReport(driver.frameTimes(), options.headless);
    // A scripted or headless run is not a working session: it leaves no recovery file behind.
    if (options.headless || script) app.state().discardAutosave();
    app.state().jobs.cancelAll();
    app.state().jobs.waitAll();
  }
  ImGui::DestroyContext();
  return code;
}

}  // namespace stewart::gui
