#include "app/window/window_renderer.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include "app/render/gl_api.hpp"
#include "app/render/scene_renderer.hpp"
#include "app/window/window_context.hpp"

namespace stewart::window {

WindowSceneView::WindowSceneView(WindowContext& window) : window_(window), gl_(std::make_unique<render::GlApi>()) {
  window_.makeCurrent();
  std::string missing;
  if (!render::loadGlFunctions(*gl_, &WindowContext::getProcAddress, &missing)) {
    throw std::runtime_error("GLFW window context (" + window_.glVersion() + "): " + missing);
  }
  const render::GlApi& gl = *gl_;
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  GLint samples = 0;
  gl.GetIntegerv(GL_SAMPLES, &samples);
  samples_ = samples > 1 ? samples : 0;
  render::checkGlError(gl, "querying the window's framebuffer");
  scene_renderer_ = std::make_unique<render::SceneRenderer>(gl);
}

WindowSceneView::~WindowSceneView() {
  try {
    window_.makeCurrent();
  } catch (...) {
    (void)scene_renderer_.release();  // its GL objects die with the context
    return;
  }
  scene_renderer_.reset();
}

void WindowSceneView::draw(const Scene& scene) {
  window_.makeCurrent();
  const render::GlApi& gl = *gl_;
  const auto [width, height] = window_.framebufferSize();
  width_ = width;
  height_ = height;
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl.DrawBuffer(GL_BACK);
  if (width <= 0 || height <= 0) return;  // minimised
  scene_renderer_->draw(scene, width, height);
  render::checkGlError(gl, "WindowSceneView::draw");
}

void WindowSceneView::setMultisample(bool enabled) {
  window_.makeCurrent();
  if (enabled) {
    gl_->Enable(GL_MULTISAMPLE);
  } else {
    gl_->Disable(GL_MULTISAMPLE);
  }
  render::checkGlError(*gl_, "WindowSceneView::setMultisample");
}

render::Image WindowSceneView::readBack() {
  window_.makeCurrent();
  const render::GlApi& gl = *gl_;
  if (width_ <= 0 || height_ <= 0) return render::Image();
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl.ReadBuffer(GL_BACK);
  gl.Finish();
  render::Image bottom_up(width_, height_);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.rgba.data());
  render::checkGlError(gl, "WindowSceneView::readBack");

  render::Image image(width_, height_);
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(image.rgba.data() + static_cast<std::size_t>(y) * row,
                bottom_up.rgba.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
  }
  return image;
}

}  // namespace stewart::window
