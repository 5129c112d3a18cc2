#include "panels/widgets.hpp"

#include <imgui_stdlib.h>

#include <algorithm>
#include <cstring>

#include "app/workbench/app_state.hpp"

namespace stewart::panels {

void WidgetRegistry::beginFrame() {
  last_ = std::move(current_);
  current_.clear();
}

void WidgetRegistry::record(const std::string& name, ImVec2 min, ImVec2 max, bool visible) {
  const auto it = current_.find(name);
  const int count = it == current_.end() ? 1 : it->second.count + 1;
  current_[name] = {min, max, visible, count};
}

bool WidgetRegistry::takeScrollRequest(const std::string& name) {
  if (scroll_to_.empty() || scroll_to_ != name) return false;
  scroll_to_.clear();
  return true;
}

std::optional<WidgetRect> WidgetRegistry::findCurrent(const std::string& name) const {
  if (auto it = current_.find(name); it != current_.end()) return it->second;
  return std::nullopt;
}

std::optional<WidgetRect> WidgetRegistry::find(const std::string& name) const {
  if (auto it = last_.find(name); it != last_.end()) return it->second;
  return std::nullopt;
}

std::vector<std::string> WidgetRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, rect] : last_) out.push_back(name);
  return out;
}

WidgetRegistry& widgetRegistry() {
  static WidgetRegistry registry;
  return registry;
}

namespace {
std::vector<std::string>& scopes() {
  static std::vector<std::string> stack;
  return stack;
}
}  // namespace

PanelScope::PanelScope(const char* scope) {
  scopes().emplace_back(scope);
}
PanelScope::~PanelScope() {
  scopes().pop_back();
}
std::string currentScope() {
  return scopes().empty() ? std::string() : scopes().back();
}

namespace {
void recordLastItem(const std::string& name, float frame_width) {
  const std::string scope = currentScope();
  const std::string full = scope.empty() ? name : scope + "/" + name;
  if (widgetRegistry().takeScrollRequest(full)) ImGui::SetScrollHereY(0.5f);
  ImVec2 min = ImGui::GetItemRectMin(), max = ImGui::GetItemRectMax();
  if (frame_width > 0.0f) max.x = std::min(max.x, min.x + frame_width);
  // Clickable: the centre (where a script clicks) inside the clip rectangle of the window.
  const ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 clip_min = draw->GetClipRectMin(), clip_max = draw->GetClipRectMax();
  const ImVec2 centre{(min.x + max.x) * 0.5f, (min.y + max.y) * 0.5f};
  const bool visible = ImGui::IsItemVisible() && centre.x >= clip_min.x && centre.x <= clip_max.x &&
                       centre.y >= clip_min.y && centre.y <= clip_max.y;
  widgetRegistry().record(full, min, max, visible);
}
}  // namespace

void trackItem(const std::string& name) {
  recordLastItem(name, 0.0f);
}

namespace {
// Records the last item's frame only (its first `frame_width` pixels): a
// click at the centre of a labelled field must land in the field, not on its label.
void trackFrame(const std::string& name, float frame_width) {
  recordLastItem(name, frame_width);
}
}  // namespace

std::string nameOfLabel(const char* label) {
  const char* hashes = std::strstr(label, "##");
  if (!hashes) return label;
  if (hashes == label) return std::string(hashes + 2);
  return std::string(label, hashes);
}

bool button(const char* label, ImVec2 size) {
  const bool pressed = ImGui::Button(label, size);
  trackItem(nameOfLabel(label));
  return pressed;
}

bool checkbox(const char* label, bool* value) {
  const bool changed = ImGui::Checkbox(label, value);
  trackItem(nameOfLabel(label));
  return changed;
}

bool radioButton(const char* label, bool active) {
  const bool pressed = ImGui::RadioButton(label, active);
  trackItem(nameOfLabel(label));
  return pressed;
}

bool combo(const char* label, int* current, const std::vector<std::string>& items) {
  const float frame_width = ImGui::CalcItemWidth();
  bool changed = false;
  const char* preview = (*current >= 0 && *current < static_cast<int>(items.size())) ? items[*current].c_str() : "";
  const bool open = ImGui::BeginCombo(label, preview);
  trackFrame(nameOfLabel(label), frame_width);  // the combo itself, before its popup's items
  if (open) {
    for (int i = 0; i < static_cast<int>(items.size()); ++i) {
      if (ImGui::Selectable(items[i].c_str(), i == *current)) {
        *current = i;
        changed = true;
      }
      trackItem(nameOfLabel(label) + "/" + items[i]);
    }
    ImGui::EndCombo();
  }
  return changed;
}

bool inputDouble(const char* label, double* value, const char* format) {
  const float frame_width = ImGui::CalcItemWidth();
  const bool changed = ImGui::InputDouble(label, value, 0.0, 0.0, format);
  trackFrame(nameOfLabel(label), frame_width);
  return changed;
}

bool inputInt(const char* label, int* value) {
  const float frame_width = ImGui::CalcItemWidth();
  const bool changed = ImGui::InputInt(label, value, 0, 0);  // no +/- buttons: the field is the frame
  trackFrame(nameOfLabel(label), frame_width);
  return changed;
}

bool inputText(const char* label, std::string* text) {
  const float frame_width = ImGui::CalcItemWidth();
  const bool changed = ImGui::InputText(label, text);
  trackFrame(nameOfLabel(label), frame_width);
  return changed;
}

bool sliderDouble(const char* label, double* value, double min, double max, const char* format) {
  const float frame_width = ImGui::CalcItemWidth();
  const bool changed = ImGui::SliderScalar(label, ImGuiDataType_Double, value, &min, &max, format);
  trackFrame(nameOfLabel(label), frame_width);
  return changed;
}

bool beginTabItem(const char* label) {
  const bool open = ImGui::BeginTabItem(label);
  trackItem("tab " + nameOfLabel(label));
  return open;
}

void helpMarker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

void drawNote(const nlohmann::json& note) {
  if (!note.is_string()) return;
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled("%s", note.get<std::string>().c_str());
  ImGui::PopTextWrapPos();
}

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string dottedPath(const std::string& pointer) {
  std::string out = pointer.starts_with("/") ? pointer.substr(1) : pointer;
  std::replace(out.begin(), out.end(), '/', '.');
  return out;
}

namespace {
bool numberField(workbench::AppState& state, const char* label, const std::string& pointer,
                 const nlohmann::json::json_pointer& where, const char* unit, const std::string& name) {
  const nlohmann::json& doc = state.document.json();
  const bool present = doc.contains(where) && doc.at(where).is_number();
  // Whole numbers (an order, a seed, a branch) stay whole: the parser rejects 4.0 where it wants 4.
  const bool integer = present && doc.at(where).is_number_integer();
  ImGui::PushID(pointer.c_str());
  const float frame_width = ImGui::GetFontSize() * 8.0f;
  ImGui::SetNextItemWidth(frame_width);
  bool changed = false;
  nlohmann::json new_value;
  if (integer) {
    int value = doc.at(where).get<int>();
    changed = ImGui::InputInt(label, &value, 0, 0);
    new_value = value;
  } else {
    double value = present ? doc.at(where).get<double>() : 0.0;
    changed = ImGui::InputDouble(label, &value, 0.0, 0.0, "%.6g");
    new_value = value;
  }
  trackFrame(name.empty() ? dottedPath(pointer) : name, frame_width);
  const bool deactivated = ImGui::IsItemDeactivated();
  ImGui::PopID();
  if (unit && *unit) {
    ImGui::SameLine();
    ImGui::TextDisabled("%s", unit);
  }
  if (changed) state.queueSetValue(pointer, std::move(new_value));
  if (deactivated) state.queue("end edit", [](workbench::AppState& s) { s.document.endMerge(); });
  return changed;
}
}  // namespace

bool documentNumber(workbench::AppState& state, const char* label, const std::string& pointer, const char* unit,
                    const std::string& name) {
  return numberField(state, label, pointer, nlohmann::json::json_pointer(pointer), unit, name);
}

bool documentArrayNumber(workbench::AppState& state, const char* label, const std::string& pointer, int index,
                         const char* unit, const std::string& name) {
  const std::string element = pointer + "/" + std::to_string(index);
  return numberField(state, label, element, nlohmann::json::json_pointer(element), unit, name);
}

}  // namespace stewart::panels
