#pragma once
// Widgets the panels share, and the registry of named widgets that scripted
// GUI runs click and type into (app/gui/script.hpp). Every widget drawn
// through these helpers records its screen rectangle under
// "<panel>/<name>": the panel's scope (PanelScope) and the widget's label up
// to "##" (or the explicit name given), e.g. "Simulation/Run" or
// "Geometry/platform.geometry.base_radius".

#include <imgui.h>

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

struct WidgetRect {
  ImVec2 min, max;
  bool visible = true;  // its centre is inside its window's visible region (not scrolled away or clipped)
  int count = 1;        // widgets that registered this name in the frame (> 1: a script cannot tell them apart)
  ImVec2 centre() const { return {(min.x + max.x) * 0.5f, (min.y + max.y) * 0.5f}; }
};

class WidgetRegistry {
 public:
  // Starts a frame: what the last frame recorded becomes what find() reads.
  void beginFrame();
  void record(const std::string& name, ImVec2 min, ImVec2 max, bool visible = true);
  // Scrolls the widget of that name into view when it is next drawn (scripts click only what is visible).
  void requestScrollTo(const std::string& name) { scroll_to_ = name; }
  bool takeScrollRequest(const std::string& name);
  // The widget of that name as drawn in the last complete frame.
  std::optional<WidgetRect> find(const std::string& name) const;
  std::vector<std::string> names() const;                                // last complete frame, sorted
  std::optional<WidgetRect> findCurrent(const std::string& name) const;  // recorded so far this frame

 private:
  std::map<std::string, WidgetRect> current_, last_;
  std::string scroll_to_;
};

// The one registry of the GUI (one GUI per process).
WidgetRegistry& widgetRegistry();

// Names widgets drawn while it lives "<scope>/...".
class PanelScope {
 public:
  explicit PanelScope(const char* scope);
  ~PanelScope();
  PanelScope(const PanelScope&) = delete;
  PanelScope& operator=(const PanelScope&) = delete;
};
std::string currentScope();

// Records the last ImGui item under "<scope>/<name>".
void trackItem(const std::string& name);
// The registry name of a label: its text before "##", or the text after "##" when there is none before.
std::string nameOfLabel(const char* label);

// ImGui widgets that also track themselves under nameOfLabel(label).
bool button(const char* label, ImVec2 size = {0, 0});
bool checkbox(const char* label, bool* value);
bool radioButton(const char* label, bool active);
bool combo(const char* label, int* current, const std::vector<std::string>& items);
bool inputDouble(const char* label, double* value, const char* format = "%.6g");
bool inputInt(const char* label, int* value);
bool inputText(const char* label, std::string* text);
bool sliderDouble(const char* label, double* value, double min, double max, const char* format = "%.3f");
bool beginTabItem(const char* label);

// Help marker "(?)" with a tooltip.
void helpMarker(const char* text);

// A number stored in the project document at `pointer`, edited in place: a
// change queues a document edit (one undo step per field while typing). The
// field is tracked under `name` (default: the pointer's dotted form). The
// unit is shown after the field. For keys ending in "_deg" the value is in
// degrees as stored. Returns true when the value changed this frame.
bool documentNumber(workbench::AppState& state, const char* label, const std::string& pointer, const char* unit,
                    const std::string& name = {});
// The same for one component of a number array ("/platform/home/position", index 2).
bool documentArrayNumber(workbench::AppState& state, const char* label, const std::string& pointer, int index,
                         const char* unit, const std::string& name = {});
// "/platform/geometry/base_radius" -> "platform.geometry.base_radius".
std::string dottedPath(const std::string& pointer);

// A project file's "note" string, wrapped and dimmed.
void drawNote(const nlohmann::json& note);
bool endsWith(const std::string& text, const std::string& suffix);
inline constexpr double kDegPerRad = 57.29577951308232;

// Colours shared by the panels.
inline constexpr ImU32 kErrorColour = IM_COL32(200, 40, 40, 255);
inline constexpr ImU32 kWarningColour = IM_COL32(200, 130, 0, 255);
inline constexpr ImU32 kOkColour = IM_COL32(30, 140, 60, 255);
inline ImVec4 toVec4(ImU32 c) {
  return ImGui::ColorConvertU32ToFloat4(c);
}

}  // namespace stewart::panels
