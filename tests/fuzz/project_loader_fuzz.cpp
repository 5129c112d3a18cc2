// Fuzz target of the project loader: bytes -> JSON (parseJsonDocument: its
// nesting and size limits are what is under test, so nothing is cut off here)
// -> parseProject, plus the canonical serialisation round trip and overrides.
// Every input must either load or be rejected with an InputError.
//
//   build-fuzz/tests/fuzz_project_loader -max_total_time=30 CORPUS_DIR

#include <nlohmann/json.hpp>
#include <string>

#include "engine/project/json_document.hpp"
#include "engine/project/project.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace stewart::fuzz {

namespace {

void parseIgnoringInputErrors(const nlohmann::json& document) {
  try {
    const Project project = parseProject(document, "fuzz.json", "/nonexistent-dir");
    (void)serializeProject(project.document);
  } catch (const InputError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
}

// The canonical text of any parsed document parses back (no InputError: the
// parser accepted what it came from) and serialises to the same bytes.
void checkCanonicalText(const nlohmann::json& document) {
  const std::string text = serializeProject(document);
  if (serializeProject(parseJsonDocument(text, "canonical.json")) != text)
    throw FuzzFinding("the canonical text of a document does not serialise back to itself");
}

}  // namespace

void projectLoader(Input data) {
  nlohmann::json document;
  try {
    document = parseJsonDocument(asText(data), "fuzz.json");
  } catch (const InputError&) {
    return;
  }
  parseIgnoringInputErrors(document);
  checkCanonicalText(document);
  // Overrides: a JSON pointer and a dotted path, each followed by a full parse.
  for (const char* assignment :
       {"/name=\"fuzzed\"", "/platform/home/position=[0, 0, 1.9]", "platform.actuators.max=2.5", "jobs.0.name=first"}) {
    nlohmann::json copy = document;
    try {
      applyOverride(copy, assignment);
    } catch (const InputError&) {
      continue;
    }
    parseIgnoringInputErrors(copy);
  }
}

}  // namespace stewart::fuzz
