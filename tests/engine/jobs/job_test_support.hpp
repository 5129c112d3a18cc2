#pragma once
// Helpers shared by the job tests.

#include <stdexcept>
#include <string>

#include "engine/project/project.hpp"

namespace stewart::test {

// The project's job of that name (throws if there is none).
inline const JobSpec& jobNamed(const Project& p, const std::string& name) {
  for (const JobSpec& job : p.jobs)
    if (job.name == name) return job;
  throw std::runtime_error("no job " + name);
}

}  // namespace stewart::test
