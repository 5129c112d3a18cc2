#pragma once
// Design reviews: two designs (two project files, or the current design and
// a frozen variant of it) run through the same jobs of the project, and
// their metrics side by side with differences. The jobs are the engine's own
// (runJob), so the figures are those `stewart run` reports.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/jobs/run.hpp"
#include "engine/project/project.hpp"

namespace stewart::workbench {

class JobControl;

struct ComparisonRow {
  std::string job;
  std::string key;   // metric key as in results.json ("volume_m3")
  std::string unit;  // "m^3"
  std::optional<double> a, b;
  bool key_figure = false;  // workspace volume, peak effort, worst-case torques, tracking errors

  std::optional<double> difference() const;  // b - a
  std::optional<double> relative() const;    // (b - a) / |a|, when a != 0
};

struct ComparisonTable {
  std::string a_label, b_label;
  long revision = 0;                  // document revision of design A
  std::vector<ComparisonRow> rows;    // key figures first, then by job and key
  std::vector<std::string> messages;  // jobs that failed or are missing from one design
};

// Metric keys that a design review looks at first.
bool isKeyFigure(const std::string& key);

// The numeric metrics of two outcomes of one job, matched by key.
std::vector<ComparisonRow> compareOutcomes(const JobOutcome& a, const JobOutcome& b);

// Runs the named jobs of both designs (a job B lacks is reported, not run)
// in work_dir/a and work_dir/b and tabulates their metrics. Render jobs are
// not comparable and are refused. control (optional) gets progress and can cancel.
ComparisonTable compareDesigns(const Project& a, const std::string& a_label, const Project& b,
                               const std::string& b_label, const std::vector<std::string>& job_names,
                               const std::filesystem::path& work_dir, JobControl* control = nullptr);

}  // namespace stewart::workbench
