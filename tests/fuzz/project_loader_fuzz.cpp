// libFuzzer target for the project loader: bytes -> JSON -> parseProject, plus
// applyOverride and serializeProject on whatever parsed. Bad input must end in
// stewart::InputError; any other exception (a std::logic_error from
// checkModelConsistency is a validation gap), a sanitizer report or a broken
// serialisation round trip is a finding.
//
//   build-fuzz/tests/fuzz_project_loader -max_total_time=60 CORPUS_DIR

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/project/project.hpp"

namespace {

// nlohmann's dump and destructor recurse per nesting level, so a deep "[[[[..."
// overflows the stack inside the JSON library rather than in our code. Project
// files nest a handful of levels; deeper inputs are not interesting.
constexpr int kMaxNesting = 64;

bool nestingWithin(const std::uint8_t* data, std::size_t size, int max_depth) {
  int depth = 0;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return false;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

void parseIgnoringInputErrors(const nlohmann::json& document) {
  try {
    const stewart::Project project = stewart::parseProject(document, "fuzz", "/nonexistent-dir");
    // A project that loaded must serialise, and its canonical text must be stable.
    (void)stewart::serializeProject(project.document);
  } catch (const stewart::InputError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (!nestingWithin(data, size, kMaxNesting)) return -1;  // keep out of the corpus
  const nlohmann::json document = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded()) return -1;

  parseIgnoringInputErrors(document);

  // Canonical text: parsing it back and serialising again gives the same bytes.
  const std::string text = stewart::serializeProject(document);
  const nlohmann::json reparsed = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (reparsed.is_discarded() || stewart::serializeProject(reparsed) != text) std::abort();

  // Overrides: a JSON pointer and a dotted path, each followed by a full parse.
  for (const char* assignment :
       {"/name=\"fuzzed\"", "/platform/home/position=[0, 0, 1.9]", "platform.actuators.max=2.5", "jobs.0.name=first"}) {
    nlohmann::json copy = document;
    try {
      stewart::applyOverride(copy, assignment);
    } catch (const stewart::InputError&) {
      continue;
    }
    parseIgnoringInputErrors(copy);
  }
  return 0;
}
