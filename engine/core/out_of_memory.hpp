#pragma once
// The message for an allocation failure (std::bad_alloc) that ends a job or a
// command: what ran out of memory and the limit it ran into, so the user can
// reduce the sizes involved (samples, duration x rate, image size, seeds).

#include <string>
#include <string_view>

namespace stewart {

// "out of memory running <activity>: it needed more than <limit>; ..." where
// the limit is the process's address-space or data limit (ulimit -v, -d) when
// one is set, else the memory of the machine.
std::string outOfMemoryMessage(std::string_view activity);

}  // namespace stewart
