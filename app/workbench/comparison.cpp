#include "app/workbench/comparison.hpp"

#include <algorithm>
#include <cmath>

#include "app/workbench/background_job.hpp"
#include "engine/core/error.hpp"

namespace stewart::workbench {

namespace fs = std::filesystem;

std::optional<double> ComparisonRow::difference() const {
  if (!a || !b) return std::nullopt;
  return *b - *a;
}

std::optional<double> ComparisonRow::relative() const {
  if (!a || !b || *a == 0.0) return std::nullopt;
  return (*b - *a) / std::abs(*a);
}

bool isKeyFigure(const std::string& key) {
  static const char* const exact[] = {"volume_m3",
                                      "peak_effort_N",
                                      "peak_effort_N_m",
                                      "peak_power_W",
                                      "max_rms_error_m",
                                      "max_rms_error_rad",
                                      "max_loop_drift_m",
                                      "peak_actuator_velocity_m_per_s",
                                      "peak_actuator_acceleration_m_per_s2"};
  for (const char* k : exact)
    if (key == k) return true;
  // Worst-case optimisation: the peak of each sign and the static estimate.
  return key.starts_with("positive_peak_") || key.starts_with("negative_peak_") || key.starts_with("static_estimate_");
}

namespace {
std::optional<double> numberOf(const nlohmann::json& metrics, const std::string& key) {
  if (!metrics.contains(key) || !metrics[key].is_number()) return std::nullopt;
  const double v = metrics[key].get<double>();
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}
}  // namespace

std::vector<ComparisonRow> compareOutcomes(const JobOutcome& a, const JobOutcome& b) {
  std::vector<std::string> keys;
  for (const auto* outcome : {&a, &b})
    for (const auto& [key, value] : outcome->metrics.items())
      if (value.is_number() && !value.is_boolean() && std::find(keys.begin(), keys.end(), key) == keys.end())
        keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  std::vector<ComparisonRow> rows;
  for (const auto& key : keys) {
    ComparisonRow row;
    row.job = a.name.empty() ? b.name : a.name;
    row.key = key;
    const nlohmann::json& units = a.units.contains(key) ? a.units : b.units;
    if (units.contains(key) && units[key].is_string()) row.unit = units[key].get<std::string>();
    row.a = numberOf(a.metrics, key);
    row.b = numberOf(b.metrics, key);
    row.key_figure = isKeyFigure(key);
    rows.push_back(std::move(row));
  }
  return rows;
}

ComparisonTable compareDesigns(const Project& a, const std::string& a_label, const Project& b,
                               const std::string& b_label, const std::vector<std::string>& job_names,
                               const fs::path& work_dir, JobControl* control) {
  ComparisonTable table;
  table.a_label = a_label;
  table.b_label = b_label;
  for (const char* side : {"a", "b"}) fs::create_directories(work_dir / side);
  const auto jobs_a = selectJobs(a, job_names);
  int done = 0;
  for (const JobSpec* job_a : jobs_a) {
    if (control && control->cancelled()) {
      table.messages.push_back("cancelled before " + job_a->name);
      break;
    }
    if (job_a->kind == "render") throw InputError("job '" + job_a->name + "': render jobs have no figures to compare");
    const auto it = std::find_if(b.jobs.begin(), b.jobs.end(), [&](const JobSpec& j) { return j.name == job_a->name; });
    const auto progress = [&](const std::string&, double f) {
      if (control) control->setProgress((done + f) / (2.0 * jobs_a.size()));
    };
    const JobOutcome outcome_a = runJob(a, *job_a, work_dir / "a", progress);
    ++done;
    if (it == b.jobs.end()) {
      table.messages.push_back(b_label + " has no job '" + job_a->name + "'");
      ++done;
      for (auto& row : compareOutcomes(outcome_a, JobOutcome{})) table.rows.push_back(std::move(row));
      continue;
    }
    const JobOutcome outcome_b = runJob(b, *it, work_dir / "b", progress);
    ++done;
    for (const auto* o : {&outcome_a, &outcome_b})
      if (!o->ok())
        table.messages.push_back(o->name + " (" + (o == &outcome_a ? a_label : b_label) + "): " + o->message);
    for (auto& row : compareOutcomes(outcome_a, outcome_b)) table.rows.push_back(std::move(row));
  }
  std::stable_sort(table.rows.begin(), table.rows.end(),
                   [](const ComparisonRow& x, const ComparisonRow& y) { return x.key_figure && !y.key_figure; });
  return table;
}

}  // namespace stewart::workbench
