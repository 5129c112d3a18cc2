// The backend source of the imgui package is compiled into this translation
// unit (path from CMake), with the bundled gl3w loader implemented here.
#define IMGL3W_IMPL
#include <backends/imgui_impl_opengl3_loader.h>
#include <imgui.h>
#define IMGUI_IMPL_OPENGL_LOADER_CUSTOM
#include STEWART_IMGUI_OPENGL3_BACKEND

#include <stdexcept>

#include "app/gui/imgui_gl_backend.hpp"

namespace stewart::gui {

void initImGuiOpenGl(GetProcFn getproc) {
  if (imgl3wInit2(reinterpret_cast<GL3WGetProcAddressProc>(getproc)) != 0)
    throw std::runtime_error("ImGui OpenGL loader: cannot load the GL functions (is a 3.3 core context current?)");
  if (!ImGui_ImplOpenGL3_Init("#version 330 core"))
    throw std::runtime_error("ImGui OpenGL3 backend: initialisation failed");
}

void shutdownImGuiOpenGl() {
  ImGui_ImplOpenGL3_Shutdown();
}
void imGuiOpenGlNewFrame() {
  ImGui_ImplOpenGL3_NewFrame();
}
void renderImGuiDrawData() {
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace stewart::gui
