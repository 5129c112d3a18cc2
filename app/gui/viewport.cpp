#include "app/gui/viewport.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "app/render/scene_renderer.hpp"

namespace stewart::gui {

OrbitCamera OrbitCamera::fromCamera(const Camera& camera) {
  OrbitCamera orbit;
  const Vec3 offset = camera.eye - camera.target;
  orbit.target = camera.target;
  orbit.distance = std::max(offset.norm(), 1e-3);
  orbit.yaw = std::atan2(offset.y(), offset.x());
  orbit.pitch = std::asin(std::clamp(offset.z() / orbit.distance, -1.0, 1.0));
  orbit.fov_y = camera.fov_y;
  orbit.name = camera.name;
  return orbit;
}

Camera OrbitCamera::toCamera() const {
  Camera camera;
  camera.target = target;
  const double c = std::cos(pitch);
  camera.eye = target + distance * Vec3(c * std::cos(yaw), c * std::sin(yaw), std::sin(pitch));
  // Looking straight down (the top preset) needs an up vector off the view axis.
  camera.up = std::abs(std::sin(pitch)) > 0.999 ? Vec3(-std::cos(yaw), -std::sin(yaw), 0.0) : Vec3::UnitZ();
  camera.fov_y = fov_y;
  camera.near_clip = std::max(1e-3, distance * 0.01);
  camera.far_clip = distance * 100.0;
  camera.name = name;
  return camera;
}

void OrbitCamera::orbit(double dx_px, double dy_px) {
  constexpr double kRadPerPixel = 0.008;
  yaw -= dx_px * kRadPerPixel;
  pitch = std::clamp(pitch + dy_px * kRadPerPixel, -1.55, 1.55);
  name = "custom";
}

void OrbitCamera::pan(double dx_px, double dy_px, double viewport_height_px) {
  const Camera camera = toCamera();
  const Vec3 forward = (camera.target - camera.eye).normalized();
  const Vec3 right = forward.cross(camera.up).normalized();
  const Vec3 up = right.cross(forward);
  // Metres per pixel at the target's depth.
  const double scale = 2.0 * distance * std::tan(fov_y / 2.0) / std::max(1.0, viewport_height_px);
  target += (-dx_px * right + dy_px * up) * scale;
  name = "custom";
}

void OrbitCamera::zoom(double wheel_steps) {
  distance = std::clamp(distance * std::pow(0.88, wheel_steps), 1e-3, 1e4);
  name = "custom";
}

ViewportTarget::ViewportTarget(const render::GlApi& gl, int msaa_samples)
    : gl_(gl), renderer_(std::make_unique<render::SceneRenderer>(gl)) {
  GLint max_samples = 0;
  gl_.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(msaa_samples, 0, static_cast<int>(max_samples));
  if (samples_ <= 1) samples_ = 0;
}

ViewportTarget::~ViewportTarget() {
  release();
}

void ViewportTarget::release() {
  for (unsigned* fbo : {&msaa_fbo_, &resolve_fbo_})
    if (*fbo) gl_.DeleteFramebuffers(1, fbo), *fbo = 0;
  for (unsigned* rb : {&msaa_colour_, &msaa_depth_, &resolve_depth_})
    if (*rb) gl_.DeleteRenderbuffers(1, rb), *rb = 0;
  if (texture_) gl_.DeleteTextures(1, &texture_), texture_ = 0;
}

void ViewportTarget::resize(int width, int height) {
  release();
  width_ = width;
  height_ = height;
  gl_.GenTextures(1, &texture_);
  gl_.BindTexture(GL_TEXTURE_2D, texture_);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl_.GenFramebuffers(1, &resolve_fbo_);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  // A depth buffer of its own: frames drawn without multisampling go straight into the texture.
  gl_.GenRenderbuffers(1, &resolve_depth_);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, resolve_depth_);
  gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, resolve_depth_);
  if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("viewport: the resolve framebuffer is incomplete");
  if (samples_ > 0) {
    gl_.GenFramebuffers(1, &msaa_fbo_);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    gl_.GenRenderbuffers(1, &msaa_colour_);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, msaa_colour_);
    gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour_);
    gl_.GenRenderbuffers(1, &msaa_depth_);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
    gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width, height);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("viewport: the multisampled framebuffer is incomplete");
  }
}

void ViewportTarget::render(const Scene& scene, int width, int height, bool multisample) {
  width = std::clamp(width, 16, 8192);
  height = std::clamp(height, 16, 8192);
  GLint previous = 0;
  gl_.GetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
  if (width != width_ || height != height_ || !texture_) resize(width, height);
  const bool msaa = multisample && samples_ > 0;
  gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa ? msaa_fbo_ : resolve_fbo_);
  renderer_->draw(scene, width_, height_);
  last_multisampled_ = msaa;
  if (msaa) {
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  gl_.BindFramebuffer(GL_FRAMEBUFFER, static_cast<unsigned>(previous));
  ++frames_;
}

render::Image ViewportTarget::read() {
  if (!texture_) return render::Image(width_, height_);
  GLint previous = 0;
  gl_.GetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
  render::Image image = render::readPixelsTopDown(gl_, width_, height_);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, static_cast<unsigned>(previous));
  return image;
}

}  // namespace stewart::gui
