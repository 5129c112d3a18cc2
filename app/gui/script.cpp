#include "app/gui/script.hpp"

#include <map>
#include <sstream>
#include <utility>

#include "engine/core/error.hpp"
#include "engine/core/input_file.hpp"

namespace stewart::gui {

namespace {

// Allowed argument counts of each command.
const std::map<std::string, std::pair<int, int>>& arity() {
  static const std::map<std::string, std::pair<int, int>> table = {
      {"frames", {1, 1}},
      {"move", {1, 2}},
      {"click", {1, 2}},
      {"double_click", {1, 2}},
      {"drag", {4, 5}},
      {"scroll", {2, 3}},
      {"key", {1, 1}},
      {"type", {1, 1}},
      {"set", {2, 2}},
      {"tab", {1, 1}},
      {"wait_jobs", {0, 1}},
      {"wait_progress", {1, 2}},
      {"wait", {1, 1}},
      {"screenshot", {1, 2}},
      {"expect_dirty", {1, 1}},
      {"expect_value", {2, 3}},
      {"expect_log", {1, 1}},
      {"expect_no_errors", {0, 0}},
      {"expect_motion", {1, 1}},
      {"expect_viewport_differs", {1, 1}},
      {"expect_viewport_matches", {1, 2}},
      {"widgets", {0, 0}},
      {"quit", {0, 0}},
      {"measure_fps", {1, 1}},
  };
  return table;
}

std::vector<std::string> splitArguments(const std::string& line, const std::string& where) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size() || line[i] == '#') break;
    std::string token;
    if (line[i] == '"') {
      const std::size_t end = line.find('"', i + 1);
      if (end == std::string::npos) throw InputError(where + ": unterminated quote");
      token = line.substr(i + 1, end - i - 1);
      i = end + 1;
    } else {
      while (i < line.size() && line[i] != ' ' && line[i] != '\t') token += line[i++];
    }
    out.push_back(std::move(token));
  }
  return out;
}

}  // namespace

Script parseScript(const std::string& text, const std::string& source) {
  Script script;
  script.source = source;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = source + ":" + std::to_string(number);
    auto words = splitArguments(line, where);
    if (words.empty()) continue;
    ScriptCommand command{number, words.front(), {words.begin() + 1, words.end()}};
    const auto it = arity().find(command.name);
    if (it == arity().end()) {
      std::string names;
      for (const auto& [name, range] : arity()) names += (names.empty() ? "" : ", ") + name;
      throw InputError(where + ": unknown command \"" + command.name + "\"; expected one of " + names);
    }
    const int count = static_cast<int>(command.args.size());
    if (count < it->second.first || count > it->second.second)
      throw InputError(where + ": \"" + command.name + "\" takes " + std::to_string(it->second.first) +
                       (it->second.first == it->second.second ? "" : " to " + std::to_string(it->second.second)) +
                       " arguments, got " + std::to_string(count));
    script.commands.push_back(std::move(command));
  }
  return script;
}

Script readScript(const std::filesystem::path& path) {
  return parseScript(readInputFile(path, "GUI script", kMaxDocumentFileBytes), path.string());
}

}  // namespace stewart::gui
