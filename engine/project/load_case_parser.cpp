#include "engine/project/load_case_parser.hpp"

#include <array>
#include <limits>
#include <map>
#include <string>
#include <string_view>

namespace stewart::project_detail {

namespace {

// The field name the engine's id parsers put in their messages: the file and
// the JSON pointer, as every other message of the project parser.
std::string fieldName(const Location& at) {
  return at.source + ": " + at.where();
}

LoadCase parseLoadCase(ObjectReader& r, const Model& model) {
  LoadCase load;
  const std::string cut = r.string("cut");
  load.cut_axis = serialAxisIndex(model, cut, fieldName(r.at("cut")));
  const std::string frame = r.string("frame", serialAxisId(load.cut_axis));
  load.frame = loadFrameIndex(model, frame, fieldName(r.at("frame")));
  load.point = r.vec3("point", Vec3::Zero(), anyNumber("m"));
  static constexpr std::array<std::string_view, 6> kComponents{"fx", "fy", "fz", "mx", "my", "mz"};
  load.component = loadComponentIndex(r.choice("component", kComponents));
  load.note = r.string("note", "");
  return load;
}

}  // namespace

std::vector<LoadCase> parseLoadCases(const json& load_cases, const Location& at, const Model& model) {
  requireArray(load_cases, at, 0, std::numeric_limits<std::size_t>::max(),
               "load case objects {\"name\", \"cut\", \"component\", ...}");
  if (!load_cases.empty() && model.serial_axes.empty())
    fail(at, "the platform has no serial axes, so there is no cut to take a load case at", load_cases,
         "no load_cases (they need a platform with serial axes)");
  std::vector<LoadCase> result;
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < load_cases.size(); ++i) {
    ObjectReader r(load_cases[i], at.child(i));
    const std::string name = readUniqueName(r, at, i, names, "load case");
    LoadCase load = parseLoadCase(r, model);
    load.name = name;
    r.finish();
    result.push_back(std::move(load));
  }
  return result;
}

}  // namespace stewart::project_detail
