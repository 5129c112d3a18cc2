#include "app/render/gl_api.hpp"

#include <cstdio>
#include <stdexcept>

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

}  // namespace stewart::render
