#pragma once
// Dear ImGui's OpenGL 3 renderer backend, compiled from the Debian package's
// backend source with its bundled loader initialised through a getproc
// (OSMesaGetProcAddress headless, glfwGetProcAddress in a window): the
// prebuilt backend in libimgui.a dlopens libGL, which fails under OSMesa.

namespace stewart::gui {

using GetProcFn = void* (*)(const char*);

// Needs a current GL context and an ImGui context. Throws std::runtime_error.
void initImGuiOpenGl(GetProcFn getproc);
void shutdownImGuiOpenGl();
void imGuiOpenGlNewFrame();
// Renders ImGui::GetDrawData() into the bound framebuffer.
void renderImGuiDrawData();

}  // namespace stewart::gui
