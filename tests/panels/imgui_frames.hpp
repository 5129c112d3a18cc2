#pragma once
// Dear ImGui frames without GL for the panel tests: a context with a built
// font atlas, one full-display host window per frame with the panel's widgets
// named "<scope>/...", and clicks at named widgets (hover, press, release).

#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <functional>
#include <string>

#include "panels/widgets.hpp"

namespace stewart::panels {

class ImGuiFrames {
 public:
  // display: tall by default, so everything a panel draws is laid out (and registered).
  explicit ImGuiFrames(ImVec2 display = {700, 2400}) : context_(ImGui::CreateContext()) {
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = display;
    io.DeltaTime = 1.0f / 60.0f;
    io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;  // long plots exceed 64k vertices
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  }
  ~ImGuiFrames() { ImGui::DestroyContext(context_); }
  ImGuiFrames(const ImGuiFrames&) = delete;
  ImGuiFrames& operator=(const ImGuiFrames&) = delete;

  // One frame: `draw` inside the host window, under PanelScope(scope).
  void frame(const char* scope, const std::function<void()>& draw) {
    widgetRegistry().beginFrame();
    ImGui::NewFrame();
    ImGui::SetNextWindowPos({0, 0});
    ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
    ImGui::Begin("host", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    {
      PanelScope panel_scope(scope);
      draw();
    }
    ImGui::End();
    ImGui::Render();
  }

  // Clicks the widget of that name as drawn in the last frame (whole pixels:
  // ImGui 1.86 rounds the mouse position down). Fails the test if there is none.
  void click(const char* scope, const std::string& name, const std::function<void()>& draw) {
    const auto rect = widgetRegistry().find(name);
    ASSERT_TRUE(rect) << name;
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = {std::floor(rect->centre().x), std::floor(rect->centre().y)};
    frame(scope, draw);
    io.MouseDown[0] = true;
    frame(scope, draw);
    io.MouseDown[0] = false;
    frame(scope, draw);
  }

 private:
  ImGuiContext* context_;
};

}  // namespace stewart::panels
