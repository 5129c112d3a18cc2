#pragma once
// Draws an engine Scene into a WindowContext's default framebuffer with the
// same render::SceneRenderer the offscreen path uses: one renderer, two
// context backends (OSMesa offscreen, GLFW window).
//
//   WindowContext window(1280, 720, "Stewart Workbench");
//   WindowSceneView view(window);
//   view.draw(scene); window.swapBuffers();

#include <memory>

#include "app/render/image.hpp"
#include "engine/scene/scene.hpp"

namespace stewart::render {
class SceneRenderer;
struct GlApi;
}  // namespace stewart::render

namespace stewart::window {

class WindowContext;

class WindowSceneView {
 public:
  // Makes the window's context current, loads the GL functions through
  // WindowContext::getProcAddress and builds the SceneRenderer. The window
  // must outlive the view. Throws std::runtime_error.
  explicit WindowSceneView(WindowContext& window);
  ~WindowSceneView();
  WindowSceneView(const WindowSceneView&) = delete;
  WindowSceneView& operator=(const WindowSceneView&) = delete;

  // Makes the context current and draws the scene into the back buffer of the
  // default framebuffer, viewport = the window's framebuffer size. Call
  // WindowContext::swapBuffers to show it.
  void draw(const Scene& scene);

  // The back buffer after draw (before swapBuffers), RGBA8 top-down rows, at
  // the framebuffer size of the last draw. For tests and screenshots.
  render::Image readBack();

  // Samples of the default framebuffer (0 = no multisampling).
  int samples() const { return samples_; }

  // GL_MULTISAMPLE on (the default) or off. Off, a frame matches
  // OffscreenRenderer(w, h, 0) exactly under Xvfb; on, the window system's
  // resolve differs from OffscreenRenderer's blit on edge pixels (about 1% of
  // a busy 320x240 frame beyond a channel tolerance of 24).
  void setMultisample(bool enabled);

 private:
  WindowContext& window_;
  std::unique_ptr<render::GlApi> gl_;
  std::unique_ptr<render::SceneRenderer> scene_renderer_;
  int samples_ = 0;
  int width_ = 0, height_ = 0;  // framebuffer size of the last draw
};

}  // namespace stewart::window
