#pragma once
// Headless frames of a Scene: an OSMesa context, a SceneRenderer and a
// multisampled framebuffer resolved into RGBA8 images (top-down rows).
//
//   OffscreenRenderer renderer(1280, 720);      // 4x MSAA
//   Image frame = renderer.render(scene);
//   writePng(frame, "frame.png");

#include <memory>

#include "app/render/image.hpp"
#include "engine/core/resource_limits.hpp"
#include "engine/plot/chart.hpp"
#include "engine/scene/scene.hpp"

namespace stewart::render {

class OffscreenContext;
class SceneRenderer;
class ChartRenderer;
struct GlApi;

class OffscreenRenderer {
 public:
  static constexpr int kMinSize = kMinFrameSide;
  static constexpr int kMaxSize = kMaxFrameSide;

  // Throws stewart::InputError for a size outside kMinSize..kMaxSize, a frame
  // larger than framePixels(msaa_samples) accepts (engine/core/resource_limits.hpp)
  // or one above the GL limits, std::runtime_error if the context or framebuffer cannot be
  // made. msaa_samples <= 1 renders without multisampling; larger values are
  // clamped to GL_MAX_SAMPLES.
  OffscreenRenderer(int width, int height, int msaa_samples = 4);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Makes the renderer's context current and draws one frame.
  Image render(const Scene& scene);
  // Makes the context current and draws a chart (ChartRenderer, created on
  // first use) into the same framebuffers.
  Image renderChart(const Chart& chart);

  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }  // 0 = no multisampling
  std::string glVersion() const;

 private:
  int width_, height_, samples_ = 0;
  std::unique_ptr<OffscreenContext> context_;
  std::unique_ptr<GlApi> gl_;
  std::unique_ptr<SceneRenderer> scene_renderer_;
  std::unique_ptr<ChartRenderer> chart_renderer_;
  Image readFrame();  // resolves the MSAA framebuffer and reads it top-down
  unsigned msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0;
  unsigned resolve_fbo_ = 0, resolve_color_ = 0, resolve_depth_ = 0;
};

}  // namespace stewart::render
