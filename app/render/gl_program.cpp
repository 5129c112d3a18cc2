#include "app/render/gl_program.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace stewart::render {

namespace {

unsigned compileShader(const GlApi& gl, GLenum type, const char* source, const char* name) {
  GLuint shader = gl.CreateShader(type);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    gl.GetShaderInfoLog(shader, length, nullptr, log.data());
    gl.DeleteShader(shader);
    throw std::runtime_error(std::string("compiling shader ") + name + " failed: " + log.c_str());
  }
  return shader;
}

}  // namespace

unsigned linkProgram(const GlApi& gl, const char* vertex, const char* fragment, const char* name) {
  const GLuint vs = compileShader(gl, GL_VERTEX_SHADER, vertex, name);
  GLuint fs = 0;
  try {
    fs = compileShader(gl, GL_FRAGMENT_SHADER, fragment, name);
  } catch (...) {
    gl.DeleteShader(vs);
    throw;
  }
  GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = GL_FALSE;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl.GetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    gl.GetProgramInfoLog(program, length, nullptr, log.data());
    gl.DeleteProgram(program);
    throw std::runtime_error(std::string("linking shader program ") + name + " failed: " + log.c_str());
  }
  return program;
}

}  // namespace stewart::render
