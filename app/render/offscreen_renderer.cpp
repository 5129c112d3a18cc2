#include "app/render/offscreen_renderer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "app/render/chart_renderer.hpp"
#include "app/render/gl_api.hpp"
#include "app/render/offscreen_context.hpp"
#include "app/render/scene_renderer.hpp"
#include "engine/core/error.hpp"

namespace stewart::render {

namespace {

std::string sizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// Colour RGBA8 + depth24 renderbuffers attached to a new framebuffer.
void makeFramebuffer(const GlApi& gl, int width, int height, int samples, unsigned& fbo, unsigned& color,
                     unsigned& depth) {
  gl.GenFramebuffers(1, &fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl.GenRenderbuffers(1, &color);
  gl.BindRenderbuffer(GL_RENDERBUFFER, color);
  if (samples > 0) {
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
  } else {
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  }
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  gl.GenRenderbuffers(1, &depth);
  gl.BindRenderbuffer(GL_RENDERBUFFER, depth);
  if (samples > 0) {
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
  } else {
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  }
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("offscreen framebuffer " + sizeText(width, height) + " with " + std::to_string(samples) +
                             " samples is incomplete (status " + std::to_string(status) + ")");
  }
  checkGlError(gl, "creating the offscreen framebuffer");
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(int width, int height, int msaa_samples) : width_(width), height_(height) {
  requireFrameSize(width, height, msaa_samples, "image size");
  context_ = std::make_unique<OffscreenContext>();
  gl_ = std::make_unique<GlApi>();
  std::string missing;
  if (!loadGlFunctions(*gl_, &OffscreenContext::getProcAddress, &missing)) {
    throw std::runtime_error("OSMesa context (" + context_->glVersion() + "): " + missing);
  }
  const GlApi& gl = *gl_;
  GLint max_renderbuffer = 0, max_samples = 0;
  gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
  gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (width > max_renderbuffer || height > max_renderbuffer) {
    throw InputError("image size: got " + sizeText(width, height) + ", but this OpenGL allows at most " +
                     std::to_string(max_renderbuffer) + " per side");
  }
  samples_ = msaa_samples <= 1 ? 0 : std::min(msaa_samples, static_cast<int>(max_samples));
  if (samples_ == 1) samples_ = 0;

  scene_renderer_ = std::make_unique<SceneRenderer>(gl);
  makeFramebuffer(gl, width, height, 0, resolve_fbo_, resolve_color_, resolve_depth_);
  if (samples_ > 0) makeFramebuffer(gl, width, height, samples_, msaa_fbo_, msaa_color_, msaa_depth_);
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
}

OffscreenRenderer::~OffscreenRenderer() {
  if (!context_) return;
  try {
    context_->makeCurrent();
  } catch (...) {
    return;  // GL objects die with the context
  }
  scene_renderer_.reset();
  chart_renderer_.reset();
  if (gl_ && gl_->DeleteFramebuffers != nullptr) {
    const GlApi& gl = *gl_;
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    for (unsigned* fbo : {&msaa_fbo_, &resolve_fbo_}) {
      if (*fbo != 0) gl.DeleteFramebuffers(1, fbo);
    }
    for (unsigned* rb : {&msaa_color_, &msaa_depth_, &resolve_color_, &resolve_depth_}) {
      if (*rb != 0) gl.DeleteRenderbuffers(1, rb);
    }
  }
}

std::string OffscreenRenderer::glVersion() const {
  return context_->glVersion();
}

Image OffscreenRenderer::render(const Scene& scene) {
  context_->makeCurrent();
  const GlApi& gl = *gl_;
  const unsigned draw_fbo = samples_ > 0 ? msaa_fbo_ : resolve_fbo_;
  gl.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
  scene_renderer_->draw(scene, width_, height_);
  return readFrame();
}

Image OffscreenRenderer::renderChart(const Chart& chart) {
  context_->makeCurrent();
  const GlApi& gl = *gl_;
  if (!chart_renderer_) chart_renderer_ = std::make_unique<ChartRenderer>(gl);
  gl.BindFramebuffer(GL_FRAMEBUFFER, samples_ > 0 ? msaa_fbo_ : resolve_fbo_);
  chart_renderer_->draw(chart, width_, height_);
  return readFrame();
}

Image OffscreenRenderer::readFrame() {
  const GlApi& gl = *gl_;
  if (samples_ > 0) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    gl.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  Image image = readPixelsTopDown(gl, width_, height_);
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGlError(gl, "OffscreenRenderer::render");
  return image;
}

}  // namespace stewart::render
