#pragma once
// An on-screen OpenGL 3.3 (or later) core-profile, forward-compatible context:
// a GLFW window, the second context backend beside OffscreenContext
// (app/render/offscreen_context.hpp). The window's default framebuffer asks
// for 4x MSAA, 24-bit depth and double buffering.
//
//   WindowContext window(1280, 720, "Stewart Workbench");
//   while (!window.shouldClose()) { ...draw...; window.swapBuffers(); window.pollEvents(); }
//
// GLFW is initialised once per process, with the first WindowContext, and
// terminated at exit (not with the last window: that disconnected from the X
// server between windows). Use from the main thread only (a GLFW rule). This
// header does not include GLFW or GL headers.

#include <string>
#include <utility>

struct GLFWwindow;

namespace stewart::window {

class WindowContext {
 public:
  // Creates the window and its context and makes the context current.
  // `visible` = false creates a hidden window (its back buffer may be
  // undefined on some window systems; tests use visible windows).
  // Throws std::runtime_error with a clear message when there is no display,
  // glfwInit fails or no 3.3 core context can be created.
  // `samples` is the default framebuffer's MSAA (the GUI draws its 3D view
  // into a multisampled texture of its own and asks for none here).
  WindowContext(int width, int height, const std::string& title, bool visible = true, int samples = 4);
  ~WindowContext();
  WindowContext(const WindowContext&) = delete;
  WindowContext& operator=(const WindowContext&) = delete;

  // Makes this context current on the calling thread. Releases the current
  // GLFW context first, so switching back from an OSMesa context works.
  void makeCurrent();

  // glfwGetProcAddress as a getproc for render::loadGlFunctions; needs a
  // current GLFW context.
  static void* getProcAddress(const char* name);

  GLFWwindow* handle() { return window_; }
  bool shouldClose() const;
  void swapBuffers();
  void pollEvents();
  // Size of the default framebuffer in pixels (may differ from the window's
  // size in screen coordinates on high-DPI displays).
  std::pair<int, int> framebufferSize() const;
  // "4.5 (Core Profile) Mesa 22.3.6" and the like.
  std::string glVersion() const { return version_; }

 private:
  GLFWwindow* window_ = nullptr;
  std::string version_;
};

}  // namespace stewart::window
