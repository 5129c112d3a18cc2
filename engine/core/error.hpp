#pragma once
// Errors for bad user input. Programmer mistakes use assert(); a failed solve
// or an unreachable pose is a status value, not an exception.

#include <stdexcept>
#include <string>

namespace stewart {

// Bad input from a file or the command line. what() names the file, the field
// (as a JSON pointer or a row/column), the offending value and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace stewart
