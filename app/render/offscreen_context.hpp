#pragma once
// A headless OpenGL 3.3 (or later) core-profile context from OSMesa (Mesa's
// llvmpipe software rasteriser), current on the calling thread. Rendering goes
// into framebuffer objects; the context's own buffer is a small owned
// placeholder. llvmpipe's thread count comes from the environment variable
// LP_NUM_THREADS (default: one per core).
//
// This header does not include GL or OSMesa headers.

#include <string>
#include <vector>

namespace stewart::render {

class OffscreenContext {
 public:
  // Creates the context (RGBA, 24-bit depth, 3.3 core) and makes it current.
  // Throws std::runtime_error with a clear message on failure.
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  // Makes this context current on the calling thread; throws std::runtime_error.
  void makeCurrent();

  // OSMesaGetProcAddress as a getproc for loadGlFunctions (gl_api.hpp).
  static void* getProcAddress(const char* name);

  // "4.5 (Core Profile) Mesa 22.3.6" and the like; valid once current.
  std::string glVersion() const { return version_; }

 private:
  void* context_ = nullptr;  // OSMesaContext
  std::vector<unsigned char> buffer_;
  std::string version_;
};

}  // namespace stewart::render
