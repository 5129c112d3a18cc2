#pragma once
// Internal to engine/optimization: a WorstCaseRun as bytes, so that a start
// solved in a worker process (engine/core/process_pool.hpp) comes back to the
// parent whole and bit for bit.

#include <string>

#include "engine/optimization/worst_case.hpp"

namespace stewart::optimization_detail {

std::string encodeRun(const WorstCaseRun& run);
WorstCaseRun decodeRun(const std::string& bytes);

}  // namespace stewart::optimization_detail
