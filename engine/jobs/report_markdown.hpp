#pragma once
// report.md of a project's run: a short human-readable report beside
// results.json, with every job's status, message, metrics (value and unit) and
// its figures embedded as images, so a batch run yields something to read.

#include <string>

#include "engine/jobs/run.hpp"

namespace stewart {

// The Markdown text. File names are relative to the results folder (where
// report.md is written): PNG files are embedded, other files linked.
std::string runReportMarkdown(const ProjectRun& run);

}  // namespace stewart
