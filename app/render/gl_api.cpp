#include "app/render/gl_api.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "app/render/image.hpp"

namespace stewart::render {

bool loadGlFunctions(GlApi& gl, GlGetProc getproc, std::string* missing) {
  if (getproc == nullptr) {
    if (missing != nullptr) *missing = "no getproc function given";
    return false;
  }
  bool ok = true;
#define STEWART_GL_LOAD_MEMBER(type, name)                                             \
  gl.name = reinterpret_cast<type>(getproc("gl" #name));                               \
  if (gl.name == nullptr && ok) {                                                      \
    ok = false;                                                                        \
    if (missing != nullptr) *missing = "OpenGL function gl" #name " is not available"; \
  }
  STEWART_GL_FUNCTIONS(STEWART_GL_LOAD_MEMBER)
#undef STEWART_GL_LOAD_MEMBER
  return ok;
}

namespace {
const char* glErrorName(GLenum error) {
  switch (error) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "unknown";
  }
}
}  // namespace

void checkGlError(const GlApi& gl, const char* what) {
  GLenum first = gl.GetError();
  if (first == GL_NO_ERROR) return;
  for (int i = 0; i < 32 && gl.GetError() != GL_NO_ERROR; ++i) {
  }
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(first));
  throw std::runtime_error(std::string(what) + ": GL error " + code + " (" + glErrorName(first) + ")");
}

Image readPixelsTopDown(const GlApi& gl, int width, int height) {
  gl.Finish();
  Image bottom_up(width, height);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.rgba.data());
  Image image(width, height);
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height; ++y)
    std::memcpy(image.rgba.data() + static_cast<std::size_t>(y) * row,
                bottom_up.rgba.data() + static_cast<std::size_t>(height - 1 - y) * row, row);
  return image;
}

}  // namespace stewart::render
