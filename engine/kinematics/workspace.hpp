#pragma once
// Workspace maps on a regular grid, honouring every limit inverseKinematics
// checks. Only the model's free coordinates are gridded; fixed ones stay zero.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/kinematics/kinematics.hpp"

namespace stewart {

struct WorkspaceGrid {
  // Three coordinates of the pose that are varied: {x, y, z} for a position
  // workspace, {roll, pitch, yaw} for an orientation workspace.
  std::array<double, 3> lower{};  // m or rad
  std::array<double, 3> upper{};
  std::array<int, 3> counts{1, 1, 1};  // samples per axis (1 = held at lower)
};

struct WorkspaceResult {
  enum class Mode { Position, Orientation };
  Mode mode = Mode::Position;
  WorkspaceGrid grid;
  Vec3 fixed = Vec3::Zero();            // the orientation (rpy) or the position held fixed
  std::vector<std::uint8_t> reachable;  // counts[0]*counts[1]*counts[2], x fastest
  std::int64_t reachable_count = 0;
  // Sum of reachable cell sizes over the axes with more than one sample:
  // m^k (position) or rad^k (orientation), k = number of such axes.
  double measure = 0.0;
  int measure_dimension = 0;
  // How many grid points failed on each kind of limit (a point can fail
  // several). The condition bound, the costly check, is counted only at
  // points within every other limit.
  std::array<std::int64_t, LimitViolation::kKindCount> violation_counts{};
  // Bounding box of the reachable points (lower/upper), valid if reachable_count > 0.
  std::array<double, 3> reachable_lower{}, reachable_upper{};

  std::int64_t index(int i, int j, int k) const {
    return i + static_cast<std::int64_t>(grid.counts[0]) * (j + static_cast<std::int64_t>(grid.counts[1]) * k);
  }
  std::array<double, 3> point(int i, int j, int k) const;
};

using WorkspaceProgress = std::function<void(double fraction)>;

// Reachable positions at a fixed orientation rpy.
WorkspaceResult positionWorkspace(const Model& model, const Vec3& rpy, const WorkspaceGrid& grid,
                                  const WorkspaceProgress& progress = {});

// Reachable orientations at a fixed position.
WorkspaceResult orientationWorkspace(const Model& model, const Vec3& position, const WorkspaceGrid& grid,
                                     const WorkspaceProgress& progress = {});

// A grid that encloses the reachable set: along 26 directions from the home
// pose (position) or the zero orientation, the reach is found by bisection; the
// box is the extremes padded by 10 %. Axes the family cannot move get 1 sample.
WorkspaceGrid automaticPositionGrid(const Model& model, const Vec3& rpy, int samples_per_axis);
// Points of the automatic grid: samples_per_axis to the power of the number of
// the three coordinates the family can move (so the lift's z-only position
// map of 1001 samples is 1001 points, a hexapod's 1001^3).
double automaticGridPoints(const Model& model, WorkspaceResult::Mode mode, int samples_per_axis);
// Points of a grid: the product of its counts.
double gridPoints(const WorkspaceGrid& grid);
// Refuses (InputError naming `where`) a grid of more points than workspacePoints() accepts.
void requireWorkspaceWithinLimit(double points, const std::string& where, const std::string& request);
WorkspaceGrid automaticOrientationGrid(const Model& model, const Vec3& position, int samples_per_axis);

}  // namespace stewart
