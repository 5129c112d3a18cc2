#include "engine/optimization/load_case.hpp"

#include <sstream>

#include "engine/core/error.hpp"

namespace stewart {
namespace {

constexpr const char* kComponentNames[6] = {"fx", "fy", "fz", "mx", "my", "mz"};

std::string axisChoices(const Model& model, bool with_platform) {
  std::string out = with_platform ? "\"platform\"" : "";
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k) {
    if (!out.empty()) out += ", ";
    out += '"';
    out += serialAxisId(static_cast<int>(k));
    out += '"';
  }
  return out.empty() ? "none (the model has no serial axes)" : out;
}

}  // namespace

const char* loadComponentName(int component) {
  return component >= 0 && component < 6 ? kComponentNames[component] : "?";
}

int loadComponentIndex(const std::string& name) {
  for (int c = 0; c < 6; ++c)
    if (name == kComponentNames[c]) return c;
  return -1;
}

const char* loadComponentUnit(int component) {
  return component < 3 ? "N" : "N m";
}

std::string serialAxisId(int axis) {
  std::string id = "axis";
  id += std::to_string(7 + axis);
  return id;
}

std::string loadFrameName(int frame) {
  return frame < 0 ? std::string("platform") : serialAxisId(frame);
}

int serialAxisIndex(const Model& model, const std::string& id, const std::string& field) {
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k)
    if (id == serialAxisId(static_cast<int>(k))) return static_cast<int>(k);
  throw InputError(field + ": \"" + id + "\" is not a serial axis of the model, expected one of " +
                   axisChoices(model, false));
}

int loadFrameIndex(const Model& model, const std::string& id, const std::string& field) {
  if (id == "platform") return -1;
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k)
    if (id == serialAxisId(static_cast<int>(k))) return static_cast<int>(k);
  throw InputError(field + ": \"" + id + "\" is not a frame of the model, expected one of " + axisChoices(model, true));
}

std::string describeLoadCase(const LoadCase& load) {
  std::ostringstream s;
  s << (load.component < 3 ? "force " : "moment ") << "xyz"[load.component % 3] << " at (" << load.point.x() << ", "
    << load.point.y() << ", " << load.point.z() << ") m in " << loadFrameName(load.frame) << " through the "
    << serialAxisId(load.cut_axis) << " bearing";
  return s.str();
}

}  // namespace stewart
