#include "app/window/window_context.hpp"

// GLFW_INCLUDE_NONE: GLFW must not pull in GL/gl.h; no gl* symbol is
// referenced directly (functions come through getProcAddress).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <stdexcept>

namespace stewart::window {

namespace {

// GLFW is initialised once per process, with the first window, and
// terminated at exit. Terminating it with the last window closed the display
// connection; an X server started without -noreset resets when its last
// client leaves, and the process's next window (a test binary's next test)
// then failed with "Failed to open display".
bool g_glfw_initialised = false;

std::string lastGlfwError() {
  const char* description = nullptr;
  const int code = glfwGetError(&description);
  if (code == GLFW_NO_ERROR) return "no error reported";
  return description != nullptr ? std::string(description) : "GLFW error " + std::to_string(code);
}

bool haveDisplay() {
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* value = std::getenv(name);
    if (value != nullptr && value[0] != '\0') return true;
  }
  return false;
}

}  // namespace

WindowContext::WindowContext(int width, int height, const std::string& title, bool visible, int samples) {
  if (width <= 0 || height <= 0) {
    throw std::runtime_error("window size: got " + std::to_string(width) + "x" + std::to_string(height) +
                             ", expected positive width and height");
  }
  if (!haveDisplay()) throw std::runtime_error("GLFW: no display: set DISPLAY or run under xvfb-run");
  if (!g_glfw_initialised) {
    if (glfwInit() != GLFW_TRUE) {
      throw std::runtime_error("GLFW: glfwInit failed (" + lastGlfwError() +
                               "); no display? set DISPLAY or run under xvfb-run");
    }
    g_glfw_initialised = true;
    std::atexit([] { glfwTerminate(); });
  }

  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RED_BITS, 8);
  glfwWindowHint(GLFW_GREEN_BITS, 8);
  glfwWindowHint(GLFW_BLUE_BITS, 8);
  glfwWindowHint(GLFW_ALPHA_BITS, 8);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  glfwWindowHint(GLFW_STENCIL_BITS, 8);
  glfwWindowHint(GLFW_SAMPLES, samples);  // 4 = the offscreen renderer's default MSAA
  glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);

  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    const std::string error = lastGlfwError();
    throw std::runtime_error("GLFW: could not create a " + std::to_string(width) + "x" + std::to_string(height) +
                             " window with an OpenGL 3.3 core-profile context: " + error);
  }
  makeCurrent();
  using GetStringFn = const unsigned char* (*)(unsigned int);
  auto get_string = reinterpret_cast<GetStringFn>(glfwGetProcAddress("glGetString"));
  if (get_string != nullptr) {
    const unsigned char* version = get_string(0x1F02 /* GL_VERSION */);
    if (version != nullptr) version_ = reinterpret_cast<const char*>(version);
  }
}

WindowContext::~WindowContext() {
  if (window_ != nullptr) {
    if (glfwGetCurrentContext() == window_) glfwMakeContextCurrent(nullptr);
    glfwDestroyWindow(window_);
  }
}

void WindowContext::makeCurrent() {
  // An OSMesa context made current since GLFW last did so is invisible to
  // GLFW's bookkeeping: release first so the window's context really becomes
  // current again.
  glfwMakeContextCurrent(nullptr);
  glfwMakeContextCurrent(window_);
  if (glfwGetCurrentContext() != window_) {
    throw std::runtime_error("GLFW: could not make the window's context current: " + lastGlfwError());
  }
}

void* WindowContext::getProcAddress(const char* name) {
  return reinterpret_cast<void*>(glfwGetProcAddress(name));
}

bool WindowContext::shouldClose() const {
  return glfwWindowShouldClose(window_) == GLFW_TRUE;
}

void WindowContext::swapBuffers() {
  glfwSwapBuffers(window_);
}

void WindowContext::pollEvents() {
  glfwPollEvents();
}

std::pair<int, int> WindowContext::framebufferSize() const {
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  return {width, height};
}

}  // namespace stewart::window
