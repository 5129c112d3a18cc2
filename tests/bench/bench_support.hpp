#pragma once
// Helpers shared by the benchmark programs.

#include <benchmark/benchmark.h>

#include <exception>

namespace stewart::bench {

// Runs the body, reporting a load failure (e.g. a missing project or data
// file) as the benchmark's error rather than aborting the whole program.
template <typename Body>
void guarded(benchmark::State& state, Body&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

}  // namespace stewart::bench
