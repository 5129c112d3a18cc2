#pragma once
// Shader programs for the renderers (scene, chart): compile a vertex and a
// fragment shader and link them, with the driver's log in the error.

#include "app/render/gl_api.hpp"

namespace stewart::render {

// The program object of the linked shaders; `name` labels errors. Throws
// std::runtime_error with the compile or link log (a programming error: the
// shaders are built in).
unsigned linkProgram(const GlApi& gl, const char* vertex, const char* fragment, const char* name);

}  // namespace stewart::render
