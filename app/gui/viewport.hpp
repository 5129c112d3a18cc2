#pragma once
// The 3D viewport: an orbit camera (orbit, pan, zoom about a target, the
// scene builder's presets as starting points) and the render target the
// scene is drawn into with the one SceneRenderer, as a texture ImGui shows.

#include <memory>
#include <string>

#include "app/render/gl_api.hpp"
#include "app/render/image.hpp"
#include "engine/model/model.hpp"
#include "engine/scene/scene.hpp"

namespace stewart::render {
class SceneRenderer;
}

namespace stewart::gui {

// Spherical coordinates about a target, z up.
struct OrbitCamera {
  Vec3 target = Vec3::Zero();
  double yaw = -2.356;    // rad: azimuth of the eye seen from the target (0 = along +x)
  double pitch = 0.5;     // rad: elevation of the eye
  double distance = 5.0;  // m
  double fov_y = 0.7;     // rad
  std::string name = "isometric";

  static OrbitCamera fromCamera(const Camera& camera);
  Camera toCamera() const;
  // Mouse drag in pixels: orbit (yaw, pitch), pan (target in the view plane,
  // scaled so the point under the mouse follows it), zoom (wheel steps).
  void orbit(double dx_px, double dy_px);
  void pan(double dx_px, double dy_px, double viewport_height_px);
  void zoom(double wheel_steps);
};

// Colour texture (resolved from a 4x multisampled framebuffer) of the viewport.
class ViewportTarget {
 public:
  ViewportTarget(const render::GlApi& gl, int msaa_samples = 4);
  ~ViewportTarget();
  ViewportTarget(const ViewportTarget&) = delete;
  ViewportTarget& operator=(const ViewportTarget&) = delete;

  // Draws the scene at that size (re-creating the buffers when it changes)
  // and restores the framebuffer that was bound before. multisample = false
  // draws without MSAA (about 1.5x faster on llvmpipe: frames of a motion
  // playing or a camera moving; the still picture is drawn multisampled).
  void render(const Scene& scene, int width, int height, bool multisample = true);
  bool lastFrameMultisampled() const { return last_multisampled_; }
  unsigned texture() const { return texture_; }
  int width() const { return width_; }
  int height() const { return height_; }
  long framesRendered() const { return frames_; }
  // The last rendered frame (tests, screenshots of the viewport alone), top-down RGBA8.
  render::Image read();

 private:
  void resize(int width, int height);
  void release();
  const render::GlApi& gl_;
  std::unique_ptr<render::SceneRenderer> renderer_;
  int samples_ = 4;
  int width_ = 0, height_ = 0;
  unsigned msaa_fbo_ = 0, msaa_colour_ = 0, msaa_depth_ = 0;
  unsigned resolve_fbo_ = 0, resolve_depth_ = 0, texture_ = 0;
  bool last_multisampled_ = false;
  long frames_ = 0;
};

}  // namespace stewart::gui
