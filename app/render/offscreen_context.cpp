#include "app/render/offscreen_context.hpp"

// Only OSMesa's header here (it includes GL/gl.h, which must not meet
// GL/glcorearb.h in one translation unit). No gl* function is called directly.
#include <GL/osmesa.h>

#include <stdexcept>

namespace stewart::render {

namespace {
constexpr int kBufferSize = 16;  // the placeholder default framebuffer, pixels
}

OffscreenContext::OffscreenContext() : buffer_(static_cast<std::size_t>(kBufferSize) * kBufferSize * 4) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context == nullptr) {
    throw std::runtime_error(
        "OSMesa: could not create an OpenGL 3.3 core-profile context (RGBA, 24-bit depth); "
        "is libOSMesa (Mesa llvmpipe) installed and new enough?");
  }
  context_ = context;
  try {
    makeCurrent();
  } catch (...) {
    OSMesaDestroyContext(context);
    context_ = nullptr;
    throw;
  }
  using GetStringFn = const unsigned char* (*)(unsigned int);
  auto get_string = reinterpret_cast<GetStringFn>(OSMesaGetProcAddress("glGetString"));
  if (get_string != nullptr) {
    const unsigned char* version = get_string(0x1F02 /* GL_VERSION */);
    if (version != nullptr) version_ = reinterpret_cast<const char*>(version);
  }
}

OffscreenContext::~OffscreenContext() {
  if (context_ == nullptr) return;
  auto context = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() == context) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  OSMesaDestroyContext(context);
}

void OffscreenContext::makeCurrent() {
  auto context = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() == context) return;
  if (!OSMesaMakeCurrent(context, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSize, kBufferSize)) {
    throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed for the offscreen context");
  }
}

void* OffscreenContext::getProcAddress(const char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

}  // namespace stewart::render
