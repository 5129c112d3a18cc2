#include "engine/jobs/run_record.hpp"

#include <unistd.h>

#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include "engine/jobs/job_outputs.hpp"
#include "engine/jobs/report_markdown.hpp"

namespace stewart {

namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t kMaxResultsBytes = 64u << 20;  // ours are far smaller; a bigger file is not ours

// A file name an earlier results.json may list: relative, inside the folder, not a run's own file.
bool isListableName(const nlohmann::json& name) {
  if (!name.is_string() || name.get<std::string>().empty()) return false;
  const fs::path path(name.get<std::string>());
  if (path.is_absolute()) return false;
  for (const fs::path& part : path)
    if (part == "..") return false;
  for (const std::string& reserved : reservedOutputNames())
    if (path == reserved) return false;
  return true;
}

std::string text(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

void addFiles(const nlohmann::json& names, const std::string& job, const std::string& started, EarlierRun& earlier) {
  if (!names.is_array()) return;
  for (const nlohmann::json& name : names)
    if (isListableName(name)) earlier.files.push_back({name.get<std::string>(), job, started});
}

std::optional<nlohmann::json> readSmallJson(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) > kMaxResultsBytes || ec) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  nlohmann::json doc = nlohmann::json::parse(content.str(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) return std::nullopt;
  return doc;
}

}  // namespace

EarlierRun readEarlierRun(const fs::path& results_json) {
  EarlierRun earlier;
  const std::optional<nlohmann::json> doc = readSmallJson(results_json);
  if (!doc || !(doc->contains("jobs") || doc->contains("projects"))) return earlier;
  earlier.present = true;
  earlier.started_utc = text(*doc, "started_utc");
  earlier.status = text(*doc, "status");
  if (const auto pid = doc->find("pid"); pid != doc->end() && pid->is_number_integer()) earlier.pid = pid->get<long>();
  if (const auto jobs = doc->find("jobs"); jobs != doc->end() && jobs->is_array())
    for (const nlohmann::json& job : *jobs) {
      if (!job.is_object()) continue;
      // A finished job lists what it wrote; an unfinished one what it was going to write.
      addFiles(job.value("files", nlohmann::json()), text(job, "name"), earlier.started_utc, earlier);
      addFiles(job.value("planned_files", nlohmann::json()), text(job, "name"), earlier.started_utc, earlier);
    }
  if (const auto projects = doc->find("projects"); projects != doc->end() && projects->is_array())
    for (const nlohmann::json& project : *projects)
      if (project.is_object() && isListableName(project.value("folder", nlohmann::json())))
        earlier.files.push_back({text(project, "folder"), "", earlier.started_utc});
  if (const auto stale = doc->find("stale_files"); stale != doc->end() && stale->is_array())
    for (const nlohmann::json& entry : *stale)
      if (entry.is_object() && isListableName(entry.value("file", nlohmann::json())))
        earlier.files.push_back({text(entry, "file"), text(entry, "job"), text(entry, "run_started_utc")});
  return earlier;
}

std::vector<StaleFile> staleFiles(const EarlierRun& earlier, const std::vector<std::string>& written,
                                  const fs::path& folder) {
  std::set<std::string> seen(written.begin(), written.end());
  std::vector<StaleFile> stale;
  for (const StaleFile& file : earlier.files) {
    std::error_code ec;
    if (!seen.insert(file.file).second || !fs::exists(fs::symlink_status(folder / file.file, ec))) continue;
    stale.push_back(file);
  }
  return stale;
}

nlohmann::json previousRunJson(const EarlierRun& earlier) {
  if (!earlier.present) return nullptr;
  nlohmann::json previous{{"started_utc", earlier.started_utc},
                          {"status", earlier.status == "running" ? std::string("interrupted") : earlier.status}};
  if (earlier.pid > 0) previous["pid"] = earlier.pid;
  return previous;
}

std::string interruptedNote(const EarlierRun& earlier, const fs::path& folder) {
  if (!earlier.present || earlier.status != "running") return {};
  std::string note = "note: the earlier run into '" + folder.string() + "'";
  if (earlier.pid > 0) note += " (pid " + std::to_string(earlier.pid) + ")";
  note += " started " + (earlier.started_utc.empty() ? std::string("at an unknown time") : earlier.started_utc) +
          " was interrupted before it finished; files it wrote that this run does not rewrite are listed as "
          "stale_files";
  return note;
}

std::string staleNote(const std::vector<StaleFile>& stale, const fs::path& results_json) {
  if (stale.empty()) return {};
  std::string names;
  for (std::size_t k = 0; k < stale.size() && k < 5; ++k) names += (k ? ", " : "") + stale[k].file;
  if (stale.size() > 5) names += ", ...";
  return "note: " + std::to_string(stale.size()) + " file" + (stale.size() == 1 ? "" : "s") +
         " from an earlier run that this run did not write " + (stale.size() == 1 ? "is" : "are") +
         " listed as stale_files in " + results_json.string() + " (kept, not deleted): " + names;
}

RunRecorder::RunRecorder(fs::path out_dir, ProjectRun run) : out_dir_(std::move(out_dir)), run_(std::move(run)) {
  earlier_ = readEarlierRun(out_dir_ / "results.json");
  run_.finished = false;
  run_.pid = ::getpid();
  run_.previous_run = previousRunJson(earlier_);
  write();
}

void RunRecorder::jobFinished(const JobOutcome& outcome) {
  run_.jobs.push_back(outcome);
  write();
}

void RunRecorder::finish() {
  run_.finished = true;
  run_.finished_utc = utcTimestampNow();
  write();
}

void RunRecorder::write() {
  std::vector<std::string> written;
  for (const JobOutcome& job : run_.jobs) written.insert(written.end(), job.files.begin(), job.files.end());
  run_.stale_files = staleFiles(earlier_, written, out_dir_);
  writeJsonFileAtomically(resultsDocument(run_), out_dir_ / "results.json");
  writeTextFileAtomically(runReportMarkdown(run_), out_dir_ / "report.md");
}

}  // namespace stewart
