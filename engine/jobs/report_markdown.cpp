#include "engine/jobs/report_markdown.hpp"

#include <sstream>

namespace stewart {
namespace {

bool isPng(const std::string& file) {
  return file.size() > 4 && file.compare(file.size() - 4, 4, ".png") == 0;
}

// Markdown table cells must not contain '|' or newlines.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}

std::string valueText(const nlohmann::json& v) {
  if (v.is_number_float()) {
    std::ostringstream s;
    s.precision(6);
    s << v.get<double>();
    return s.str();
  }
  return v.is_string() ? v.get<std::string>() : v.dump();
}

void writeJob(const JobOutcome& job, std::ostringstream& md) {
  md << "## " << job.name << " (" << job.kind << "): " << job.status << "\n\n";
  if (!job.message.empty()) md << job.message << "\n\n";
  if (!job.metrics.empty()) {
    md << "| metric | value | unit |\n|---|---|---|\n";
    for (const auto& [key, value] : job.metrics.items()) {
      const std::string unit = job.units.contains(key) ? job.units[key].get<std::string>() : "";
      md << "| " << cell(key) << " | " << cell(valueText(value)) << " | " << cell(unit) << " |\n";
    }
    md << "\n";
  }
  for (const std::string& file : job.files)
    if (isPng(file)) md << "![" << file << "](" << file << ")\n\n";
  bool any_other = false;
  for (const std::string& file : job.files) any_other = any_other || !isPng(file);
  if (any_other) {
    md << "Files:";
    for (const std::string& file : job.files)
      if (!isPng(file)) md << " [" << file << "](" << file << ")";
    md << "\n\n";
  }
}

// Rows of the planned jobs that have not finished yet.
void writeUnfinished(const ProjectRun& run, std::ostringstream& md) {
  bool first = true;
  for (const PlannedJob& planned : run.planned) {
    bool done = false;
    for (const JobOutcome& job : run.jobs) done = done || job.name == planned.name;
    if (done) continue;
    md << "| " << cell(planned.name) << " | " << planned.kind << " | " << (first ? "running" : "pending") << " | |\n";
    first = false;
  }
}

void writeStale(const ProjectRun& run, std::ostringstream& md) {
  if (run.stale_files.empty()) return;
  md << "## Files from an earlier run\n\nNot written by this run, kept as they were:\n\n";
  md << "| file | job | run started |\n|---|---|---|\n";
  for (const StaleFile& f : run.stale_files)
    md << "| [" << cell(f.file) << "](" << f.file << ") | " << cell(f.job) << " | " << cell(f.run_started_utc)
       << " |\n";
  md << "\n";
}

// One row per sign of every load-case job: the wrench at the peak, ready for
// a finite-element analysis (the include file beside it).
void writeLoadCases(const ProjectRun& run, std::ostringstream& md) {
  bool any = false;
  for (const JobOutcome& job : run.jobs) {
    if (!job.tables.is_object() || !job.tables.contains("load_case")) continue;
    const nlohmann::json& lc = job.tables["load_case"];
    const nlohmann::json& load = lc["load_case"];
    if (!any) {
      md << "## Load cases\n\nThe wrench through each cut on the body it carries at the worst instant, in the load "
            "frame, moments about the point; the FE include applies its reaction to the supporting structure.\n\n"
            "| load case | cut, frame, point [m] | sign | value | t [s] | fx, fy, fz [N] | mx, my, mz [N m] | FE "
            "include |\n|---|---|---|---|---|---|---|---|\n";
      any = true;
    }
    for (const auto& [sign, entry] : lc["signs"].items()) {
      if (!entry.contains("wrench")) continue;
      const nlohmann::json& w = entry["wrench"];
      const std::string value_key = "peak_" + std::string(load["unit"] == "N" ? "N" : "N_m");
      md << "| " << cell(load["name"].get<std::string>()) << " | " << cell(load["cut"].get<std::string>()) << ", "
         << cell(load["frame"].get<std::string>()) << ", " << cell(load["point_m"].dump()) << " | " << sign << " | "
         << valueText(entry.value(value_key, nlohmann::json())) << " " << cell(load["unit"].get<std::string>()) << " | "
         << valueText(entry["peak_time_s"]) << " | " << valueText(w["fx_N"]) << ", " << valueText(w["fy_N"]) << ", "
         << valueText(w["fz_N"]) << " | " << valueText(w["mx_N_m"]) << ", " << valueText(w["my_N_m"]) << ", "
         << valueText(w["mz_N_m"]) << " | ";
      if (entry.contains("fe_include")) {
        const std::string file = entry["fe_include"].get<std::string>();
        md << "[" << cell(file) << "](" << file << ")";
      }
      md << " |\n";
    }
  }
  if (any) md << "\n";
}

}  // namespace

std::string runReportMarkdown(const ProjectRun& run) {
  std::ostringstream md;
  md << "# " << run.project_name << "\n\n";
  md << "Project file `" << run.project_file.string() << "`, run " << run.started_utc << " with stewart "
     << STEWART_VERSION << ": **" << run.status() << "**";
  if (!run.overrides.empty()) {
    md << ", overrides:";
    for (const std::string& o : run.overrides) md << " `" << o << "`";
  }
  md << ".\n\n";
  md << "| job | kind | status | time [s] |\n|---|---|---|---|\n";
  for (const JobOutcome& job : run.jobs)
    md << "| " << cell(job.name) << " | " << job.kind << " | " << job.status << " | " << valueText(job.wall_time_s)
       << " |\n";
  if (!run.finished) writeUnfinished(run, md);
  md << "\n";
  if (!run.finished)
    md << "The run is still going, or it was interrupted if no stewart process (pid " << run.pid
       << ") is working on it.\n\n";
  writeLoadCases(run, md);
  for (const JobOutcome& job : run.jobs) writeJob(job, md);
  writeStale(run, md);
  return md.str();
}

}  // namespace stewart
