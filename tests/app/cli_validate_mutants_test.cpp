// `stewart validate` on 500 mutants of the example projects: every mutant is
// either valid (exit 0) or rejected with a message naming its file (exit 2),
// never a signal, an "internal error" or a message that names no file. The
// mutants come from a fixed seed, so every run checks the same 500 files:
// a key deleted, a value replaced by another type, by 0, -1, 1e308, 1e-308, a
// NaN-like string, a large integer, a huge array, a number beyond a double or
// deep nesting; a key repeated; the text truncated or bytes flipped.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "tests/app/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace stewart::test::cli;
using Pointer = json::json_pointer;
using Rng = std::mt19937_64;  // fully specified by the standard: the same mutants everywhere

constexpr int kMutantCount = 500;
constexpr std::size_t kBatchSize = 50;  // files per `stewart validate` (it checks each and goes on)
constexpr const char* kPlaceholder = "@@MUTATION@@";

std::size_t pick(Rng& rng, std::size_t n) {
  return static_cast<std::size_t>(rng() % n);
}

// An example with its input paths made absolute, so that its mutants, written
// elsewhere, still point at the real recordings and pose tables.
json exampleWithAbsolutePaths(const std::string& name) {
  json doc = json::parse(readFile(project(name)));
  const auto absolute = [](json& value) {
    if (value.is_string()) value = (project("") / value.get<std::string>()).lexically_normal().string();
  };
  if (doc.contains("trajectories"))
    for (json& trajectory : doc["trajectories"])
      if (trajectory.contains("file")) absolute(trajectory["file"]);
  for (json& job : doc["jobs"])
    if (job.contains("poses_file")) absolute(job["poses_file"]);
  return doc;
}

// The pointers of every value below the root.
void collectPointers(const json& value, const Pointer& at, std::vector<Pointer>& out) {
  if (!at.empty()) out.push_back(at);
  if (value.is_object())
    for (const auto& [key, child] : value.items()) collectPointers(child, at / key, out);
  else if (value.is_array())
    for (std::size_t i = 0; i < value.size(); ++i) collectPointers(value[i], at / i, out);
}

struct Mutant {
  std::string description;
  std::string text;
};

// The document's text with the (quoted) placeholder replaced by `raw`
// (text no JSON value holds: 1e400, deep nesting, a repeated key).
std::string textWith(const json& doc, const std::string& quoted_placeholder, const std::string& raw) {
  std::string text = doc.dump(1);
  const std::size_t at = text.find(quoted_placeholder);
  if (at != std::string::npos) text.replace(at, quoted_placeholder.size(), raw);
  return text;
}

json replacementOfAnotherType(const json& old, Rng& rng) {
  const json choices[] = {"text", true, nullptr, json::array(), json::object(), 1, 0.5, json::array({1, 2, 3})};
  json value = choices[pick(rng, std::size(choices))];
  return value.type() == old.type() ? json("text") : value;
}

Mutant deleteValue(json doc, const Pointer& at) {
  json& parent = doc[at.parent_pointer()];
  if (parent.is_object())
    parent.erase(at.back());
  else
    parent.erase(std::stoul(at.back()));
  return {"delete " + at.to_string(), doc.dump(1)};
}

Mutant replaceValue(json doc, const Pointer& at, const json& value) {
  doc[at] = value;
  return {"set " + at.to_string() + " = " + value.dump().substr(0, 40), doc.dump(1)};
}

Mutant replaceByRawText(json doc, const Pointer& at, const std::string& raw, const std::string& what) {
  doc[at] = kPlaceholder;
  return {"set " + at.to_string() + " = " + what, textWith(doc, json(kPlaceholder).dump(), raw)};
}

// Repeats a key of the object at or above `at`.
Mutant duplicateKey(json doc, Pointer at) {
  while (!doc[at].is_object() || doc[at].empty()) at = at.parent_pointer();
  json& object = doc[at];
  const std::string key = object.begin().key();
  object[kPlaceholder] = object.begin().value();
  return {"repeat key " + (at / key).to_string(), textWith(doc, json(kPlaceholder).dump(), json(key).dump())};
}

Mutant truncate(const json& doc, Rng& rng) {
  const std::string text = doc.dump(1);
  const std::size_t length = pick(rng, text.size());
  return {"truncate at byte " + std::to_string(length), text.substr(0, length)};
}

Mutant flipBytes(const json& doc, Rng& rng) {
  std::string text = doc.dump(1);
  const std::size_t flips = 1 + pick(rng, 8);
  std::string description = "flip bits at bytes";
  for (std::size_t i = 0; i < flips; ++i) {
    const std::size_t at = pick(rng, text.size());
    text[at] = static_cast<char>(text[at] ^ (1 << pick(rng, 8)));
    description += ' ';
    description += std::to_string(at);
  }
  return {description, text};
}

Mutant mutate(const json& base, Rng& rng) {
  std::vector<Pointer> pointers;
  collectPointers(base, Pointer(), pointers);
  const Pointer& at = pointers[pick(rng, pointers.size())];
  static const char* const kNanLike[] = {"NaN", "nan", "Infinity", "-inf", "1e400", "", "0x10", " 1"};
  static const json kLargeIntegers[] = {2147483648LL, -2147483649LL, 9223372036854775807LL,
                                        json(18446744073709551615ULL), 1000000000};
  static const std::string kBeyondDouble[] = {"1e400", "-1e309", "1e999999", std::string(400, '9')};
  switch (pick(rng, 14)) {
    case 0:
      return deleteValue(base, at);
    case 1:
      return replaceValue(base, at, replacementOfAnotherType(base[at], rng));
    case 2:
      return replaceValue(base, at, 0);
    case 3:
      return replaceValue(base, at, -1);
    case 4:
      return replaceValue(base, at, 1e308);
    case 5:
      return replaceValue(base, at, 1e-308);
    case 6:
      return replaceValue(base, at, kNanLike[pick(rng, std::size(kNanLike))]);
    case 7:
      return replaceValue(base, at, kLargeIntegers[pick(rng, std::size(kLargeIntegers))]);
    case 8:  // a huge array: of the value if it is a scalar, else of zeros
      return replaceValue(base, at, json(std::vector<json>(20000, base[at].is_structured() ? json(0) : base[at])));
    case 9: {
      const std::string raw = kBeyondDouble[pick(rng, std::size(kBeyondDouble))];
      return replaceByRawText(base, at, raw, raw.substr(0, 12));
    }
    case 10: {
      const std::size_t depth = pick(rng, 2) == 0 ? 300 : 100000;
      return replaceByRawText(base, at, std::string(depth, '[') + std::string(depth, ']'),
                              std::to_string(depth) + " nested arrays");
    }
    case 11:
      return duplicateKey(base, at);
    case 12:
      return truncate(base, rng);
    default:
      return flipBytes(base, rng);
  }
}

std::vector<Mutant> generateMutants() {
  const std::vector<json> bases = {exampleWithAbsolutePaths("dlr_8dof.json"),
                                   exampleWithAbsolutePaths("organ_breathing.json"),
                                   exampleWithAbsolutePaths("stewart_lift.json")};
  Rng rng(14);
  std::vector<Mutant> mutants;
  for (int i = 0; i < kMutantCount; ++i) mutants.push_back(mutate(bases[static_cast<std::size_t>(i) % 3], rng));
  return mutants;
}

// Checks one validate run of `files`: exit 0 or 2, each file either reported
// ok on stdout or named by an error on stderr.
void checkBatch(const CliResult& r, const std::vector<fs::path>& files, const std::vector<Mutant>& mutants,
                std::size_t first) {
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << "exit " << r.exit_code << " (-1: a signal)\n" << r.err;
  EXPECT_THAT(r.err, ::testing::Not(::testing::HasSubstr("internal error")));
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string name = files[i].string();
    const bool ok = r.out.find("ok " + name + ":") != std::string::npos;
    const bool named = r.err.find(name) != std::string::npos;
    EXPECT_TRUE(ok != named) << name << " (" << mutants[first + i].description
                             << "): " << (ok ? "reported ok and named by an error" : "neither ok nor named by an error")
                             << "\n"
                             << r.err;
  }
}

TEST(CliValidate, FiveHundredMutantsOfTheExamplesGiveOnlyExit0Or2AndNameTheirFile) {
  const fs::path dir = scratchDir();
  const std::vector<Mutant> mutants = generateMutants();
  std::vector<fs::path> files;
  for (std::size_t i = 0; i < mutants.size(); ++i) {
    files.push_back(dir / ("mutant_" + std::to_string(i) + ".json"));
    std::ofstream(files.back(), std::ios::binary) << mutants[i].text;
  }
  std::ofstream(dir / "mutations.txt") << [&] {
    std::string list;
    for (std::size_t i = 0; i < mutants.size(); ++i)
      list += files[i].filename().string() + ": " + mutants[i].description + "\n";
    return list;
  }();
  // A mutant that allocates without bound fails at this cap instead of taking the machine's memory.
  const ScopedAddressSpaceLimit limit(rlim_t{4} << 30);
  int valid = 0;
  for (std::size_t first = 0; first < files.size(); first += kBatchSize) {
    const std::vector<fs::path> batch(
        files.begin() + static_cast<std::ptrdiff_t>(first),
        files.begin() + static_cast<std::ptrdiff_t>(std::min(first + kBatchSize, files.size())));
    std::vector<std::string> args = {"validate"};
    for (const fs::path& f : batch) args.push_back(f.string());
    const CliResult r = runCli(args);
    checkBatch(r, batch, mutants, first);
    for (const fs::path& f : batch) valid += r.out.find("ok " + f.string() + ":") != std::string::npos;
  }
  // Most mutants are rejected, some survive (a changed value within its range):
  // both outcomes occur, so the check above saw each.
  EXPECT_GT(valid, 10);
  EXPECT_LT(valid, kMutantCount / 2);
}

}  // namespace
