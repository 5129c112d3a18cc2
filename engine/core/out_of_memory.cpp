#include "engine/core/out_of_memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include "engine/core/input_file.hpp"

namespace stewart {

namespace {

// The tightest of the address-space and data limits, or 0 if neither is set.
rlim_t processMemoryLimit() {
  rlim_t tightest = 0;
  for (const int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    struct rlimit limit {};
    if (::getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
        (tightest == 0 || limit.rlim_cur < tightest))
      tightest = limit.rlim_cur;
  }
  return tightest;
}

std::string memoryLimitText() {
  if (const rlim_t limit = processMemoryLimit(); limit > 0)
    return "the process's memory limit of " + describeByteCount(limit) + " (ulimit -v / -d)";
  const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0)
    return "the machine's memory of " +
           describeByteCount(static_cast<std::uintmax_t>(pages) * static_cast<std::uintmax_t>(page_size));
  return "the memory available";
}

}  // namespace

std::string outOfMemoryMessage(std::string_view activity) {
  return "out of memory running " + std::string(activity) + ": it needed more than " + memoryLimitText() +
         " allows; reduce the sizes it works on (samples, duration x rate, image size, seeds)";
}

}  // namespace stewart
