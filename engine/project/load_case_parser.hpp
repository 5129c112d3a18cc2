#pragma once
// The "load_cases" array of a project file -> LoadCases (internal to
// engine/project): the force or moment components at chosen points of the
// structure above the hexapod that "optimize" jobs maximise for a
// finite-element analysis (paper 000). Parsed before the jobs, which name
// them as "load:NAME".

#include <vector>

#include "engine/model/model.hpp"
#include "engine/optimization/load_case.hpp"
#include "engine/project/json_reader.hpp"

namespace stewart::project_detail {

// Each entry {"name", "cut": "axis7", "frame": "axis7", "point": [m],
// "component": "mx", "note"}: names unique and non-empty; cut a serial axis
// of the model; frame "platform" or a serial axis (default: the cut's axis);
// point default [0, 0, 0]; component one of fx, fy, fz, mx, my, mz. A model
// without serial axes has no load cases: a non-empty array is an error.
std::vector<LoadCase> parseLoadCases(const json& load_cases, const Location& at, const Model& model);

}  // namespace stewart::project_detail
