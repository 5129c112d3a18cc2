// Workspace grids. The per-point check is the same set of limits as
// inverseKinematics, evaluated without building a report: rotations and joint
// axes are prepared once per orientation and cone limits compared as cosines.

#include "engine/kinematics/workspace.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/resource_limits.hpp"
#include "engine/kinematics/leg_closure.hpp"

namespace stewart {

namespace {

using Kind = LimitViolation::Kind;
constexpr double kFixedTolerance = 1e-12;

std::uint32_t bit(Kind k) {
  return 1u << static_cast<int>(k);
}

// Leg data that depends only on the orientation.
struct OrientedLegs {
  Vec3 rp[6];          // R p_i
  Vec3 upper_axis[6];  // R * upper joint axis
};

OrientedLegs orient(const Model& model, const Mat3& R) {
  OrientedLegs o;
  for (int i = 0; i < model.legCount(); ++i) {
    o.rp[i] = R * model.legs[i].platform;
    o.upper_axis[i] = R * model.legs[i].upper_joint_axis;
  }
  return o;
}

// Bit mask of the limit kinds violated at pose (t, R); zero if within limits.
std::uint32_t violationMask(const Model& model, const Pose& pose, const OrientedLegs& o) {
  std::uint32_t mask = 0;
  for (int c = 0; c < 6; ++c)
    if (!model.free_coordinates[c] && std::abs(pose[c]) > kFixedTolerance) mask |= bit(Kind::FixedCoordinate);
  const double cos_lower = std::cos(model.joint_limits.lower_cone_max);
  const double cos_upper = std::cos(model.joint_limits.upper_cone_max);
  const bool lower_limited = model.joint_limits.lower_cone_max > 0;
  const bool upper_limited = model.joint_limits.upper_cone_max > 0;
  const Vec3 t = pose.head<3>();
  for (int i = 0; i < model.legCount(); ++i) {
    const Leg& leg = model.legs[i];
    const Vec3 P = t + o.rp[i];
    double q;
    if (!detail::solveLeg(model, leg, P, q)) {
      mask |= bit(Kind::Unreachable);
      continue;
    }
    const ActuatorLimits& lim = model.actuator_limits[i];
    if (q < lim.min || q > lim.max) mask |= bit(model.isRotary() ? Kind::ActuatorAngle : Kind::Stroke);
    if (!lower_limited && !upper_limited) continue;
    const Vec3 s = P - detail::lowerJoint(model, leg, q);
    const double len = s.norm();
    if (lower_limited && s.dot(detail::lowerAxisInBase(model, leg, q)) < cos_lower * len) mask |= bit(Kind::LowerCone);
    if (upper_limited && s.dot(o.upper_axis[i]) < cos_upper * len) mask |= bit(Kind::UpperCone);
  }
  const MotionLimits& ml = model.motion_limits;
  if (ml.anyRange()) {
    const Pose offset = offsetFromHome(model, pose);
    for (int c = 0; c < 6; ++c)
      if (offset[c] < ml.min[c] || offset[c] > ml.max[c]) mask |= bit(Kind::PoseRange);
  }
  // The condition number, the costly check, only where every other limit holds.
  if (mask == 0 && ml.max_condition_number > 0.0 && jacobianConditionNumber(model, pose) > ml.max_condition_number)
    mask |= bit(Kind::ConditionNumber);
  return mask;
}

double spacing(const WorkspaceGrid& g, int axis) {
  return g.counts[axis] > 1 ? (g.upper[axis] - g.lower[axis]) / (g.counts[axis] - 1) : 0.0;
}

double coordinate(const WorkspaceGrid& g, int axis, int i) {
  return g.lower[axis] + i * spacing(g, axis);
}

void accumulate(WorkspaceResult& res, std::uint32_t mask, const std::array<double, 3>& p, std::int64_t idx) {
  for (int k = 0; k < LimitViolation::kKindCount; ++k)
    if (mask & (1u << k)) ++res.violation_counts[k];
  if (mask) return;
  res.reachable[idx] = 1;
  if (res.reachable_count == 0) res.reachable_lower = res.reachable_upper = p;
  for (int a = 0; a < 3; ++a) {
    res.reachable_lower[a] = std::min(res.reachable_lower[a], p[a]);
    res.reachable_upper[a] = std::max(res.reachable_upper[a], p[a]);
  }
  ++res.reachable_count;
}

void finish(WorkspaceResult& res) {
  double cell = 1.0;
  res.measure_dimension = 0;
  for (int a = 0; a < 3; ++a) {
    if (res.grid.counts[a] > 1) {
      cell *= spacing(res.grid, a);
      ++res.measure_dimension;
    }
  }
  res.measure = res.reachable_count * cell;
}

WorkspaceResult prepare(WorkspaceResult::Mode mode, const Vec3& fixed, const WorkspaceGrid& grid) {
  WorkspaceResult res;
  res.mode = mode;
  res.grid = grid;
  res.fixed = fixed;
  res.reachable.assign(static_cast<size_t>(grid.counts[0]) * grid.counts[1] * grid.counts[2], 0);
  return res;
}

}  // namespace

std::array<double, 3> WorkspaceResult::point(int i, int j, int k) const {
  return {coordinate(grid, 0, i), coordinate(grid, 1, j), coordinate(grid, 2, k)};
}

WorkspaceResult positionWorkspace(const Model& model, const Vec3& rpy, const WorkspaceGrid& grid,
                                  const WorkspaceProgress& progress) {
  WorkspaceResult res = prepare(WorkspaceResult::Mode::Position, rpy, grid);
  const OrientedLegs o = orient(model, rotationFromRpy(rpy[0], rpy[1], rpy[2]));
  Pose pose;
  pose.tail<3>() = rpy;
  for (int k = 0; k < grid.counts[2]; ++k) {
    for (int j = 0; j < grid.counts[1]; ++j) {
      for (int i = 0; i < grid.counts[0]; ++i) {
        const auto p = res.point(i, j, k);
        pose.head<3>() << p[0], p[1], p[2];
        accumulate(res, violationMask(model, pose, o), p, res.index(i, j, k));
      }
    }
    if (progress) progress(double(k + 1) / grid.counts[2]);
  }
  finish(res);
  return res;
}

WorkspaceResult orientationWorkspace(const Model& model, const Vec3& position, const WorkspaceGrid& grid,
                                     const WorkspaceProgress& progress) {
  WorkspaceResult res = prepare(WorkspaceResult::Mode::Orientation, position, grid);
  Pose pose;
  pose.head<3>() = position;
  for (int k = 0; k < grid.counts[2]; ++k) {
    for (int j = 0; j < grid.counts[1]; ++j) {
      for (int i = 0; i < grid.counts[0]; ++i) {
        const auto p = res.point(i, j, k);
        pose.tail<3>() << p[0], p[1], p[2];
        const OrientedLegs o = orient(model, rotationFromRpy(p[0], p[1], p[2]));
        accumulate(res, violationMask(model, pose, o), p, res.index(i, j, k));
      }
    }
    if (progress) progress(double(k + 1) / grid.counts[2]);
  }
  finish(res);
  return res;
}

namespace {

// Farthest distance along `dir` (from `start`) at which the pose is within
// limits: march in steps, then bisect the last reachable-to-unreachable change.
double reachAlong(const Model& model, const Pose& start, const Vec6& dir, double max_distance) {
  constexpr int kSteps = 200;
  auto ok = [&](double s) {
    const Pose p = start + s * dir;
    return violationMask(model, p, orient(model, rotationOf(p))) == 0;
  };
  double last_ok = -1.0;
  for (int k = 0; k <= kSteps; ++k) {
    const double s = max_distance * k / kSteps;
    if (ok(s)) last_ok = s;
  }
  if (last_ok < 0) return -1.0;
  double lo = last_ok, hi = std::min(max_distance, last_ok + max_distance / kSteps);
  for (int it = 0; it < 40 && hi > lo; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

// The rays miss reach that lies off them (a hexapod reaches farthest sideways
// below its home height), so the box grows while any point on one of its
// faces is within limits: a connected workspace that extends past a face must
// cross it.
void growUntilFacesClear(const Model& model, const Pose& start, int first, const std::array<bool, 3>& free, double cap,
                         WorkspaceGrid& grid) {
  constexpr int kFaceSamples = 17;
  auto within = [&](const Pose& p) { return violationMask(model, p, orient(model, rotationOf(p))) == 0; };
  for (int round = 0; round < 40; ++round) {
    bool grew = false;
    for (int a = 0; a < 3; ++a) {
      if (!free[a]) continue;
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        const double face = side == 0 ? grid.lower[a] : grid.upper[a];
        bool hit = false;
        for (int i = 0; i < kFaceSamples && !hit; ++i) {
          for (int j = 0; j < kFaceSamples && !hit; ++j) {
            Pose p = start;
            p[first + a] = face;
            if (free[b]) p[first + b] = grid.lower[b] + (grid.upper[b] - grid.lower[b]) * i / (kFaceSamples - 1);
            if (free[c]) p[first + c] = grid.lower[c] + (grid.upper[c] - grid.lower[c]) * j / (kFaceSamples - 1);
            hit = within(p);
          }
        }
        if (!hit) continue;
        const double step = 0.1 * (grid.upper[a] - grid.lower[a]);
        double& bound = side == 0 ? grid.lower[a] : grid.upper[a];
        const double moved =
            std::clamp(bound + (side == 0 ? -step : step), start[first + a] - cap, start[first + a] + cap);
        grew = grew || moved != bound;
        bound = moved;
      }
    }
    if (!grew) return;
  }
}

WorkspaceGrid automaticGrid(const Model& model, const Pose& start, int first_coordinate, double max_distance,
                            int samples) {
  std::array<bool, 3> free{};
  for (int a = 0; a < 3; ++a) free[a] = model.free_coordinates[first_coordinate + a];
  std::array<double, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = start[first_coordinate + a];
  bool any = false;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const int d[3] = {dx, dy, dz};
        Vec6 dir = Vec6::Zero();
        bool possible = true;
        for (int a = 0; a < 3; ++a) {
          possible = possible && (d[a] == 0 || free[a]);
          dir[first_coordinate + a] = d[a];
        }
        if (!possible || dir.norm() == 0) continue;
        dir.normalize();
        const double s = reachAlong(model, start, dir, max_distance);
        if (s < 0) continue;
        any = true;
        for (int a = 0; a < 3; ++a) {
          const double c = start[first_coordinate + a] + s * dir[first_coordinate + a];
          lo[a] = std::min(lo[a], c);
          hi[a] = std::max(hi[a], c);
        }
      }
  WorkspaceGrid grid;
  for (int a = 0; a < 3; ++a) {
    if (!free[a]) {
      grid.lower[a] = grid.upper[a] = 0.0;
      grid.counts[a] = 1;
      continue;
    }
    const double pad = any ? 0.1 * std::max(hi[a] - lo[a], 1e-6) : max_distance;
    grid.lower[a] = lo[a] - pad;
    grid.upper[a] = hi[a] + pad;
    grid.counts[a] = std::max(samples, 2);
  }
  growUntilFacesClear(model, start, first_coordinate, free, max_distance, grid);
  return grid;
}

double positionSearchDistance(const Model& model) {
  double max_b = 0, max_p = 0, max_leg = 0;
  for (int i = 0; i < model.legCount(); ++i) {
    const Leg& leg = model.legs[i];
    max_b = std::max(max_b, leg.base.norm());
    max_p = std::max(max_p, leg.platform.norm());
    max_leg = std::max(max_leg, model.isRotary() ? leg.crank_length + leg.rod_length : model.actuator_limits[i].max);
  }
  return max_b + max_p + max_leg;
}

}  // namespace

double automaticGridPoints(const Model& model, WorkspaceResult::Mode mode, int samples_per_axis) {
  const int first = mode == WorkspaceResult::Mode::Position ? 0 : 3;
  double points = 1.0;
  for (int a = 0; a < 3; ++a)
    if (model.free_coordinates[first + a]) points *= std::max(samples_per_axis, 2);
  return points;
}

double gridPoints(const WorkspaceGrid& grid) {
  return static_cast<double>(grid.counts[0]) * grid.counts[1] * grid.counts[2];
}

void requireWorkspaceWithinLimit(double points, const std::string& where, const std::string& request) {
  requireWithinLimit(workspacePoints(), points, where, request, "; use fewer samples per axis");
}

WorkspaceGrid automaticPositionGrid(const Model& model, const Vec3& rpy, int samples_per_axis) {
  Pose start = model.home;
  start.tail<3>() = rpy;
  return automaticGrid(model, start, 0, positionSearchDistance(model), samples_per_axis);
}

WorkspaceGrid automaticOrientationGrid(const Model& model, const Vec3& position, int samples_per_axis) {
  Pose start = Pose::Zero();
  start.head<3>() = position;
  WorkspaceGrid grid = automaticGrid(model, start, 3, std::numbers::pi, samples_per_axis);
  // Orientation ranges beyond +-pi repeat themselves.
  for (int a = 0; a < 3; ++a) {
    grid.lower[a] = std::max(grid.lower[a], -std::numbers::pi);
    grid.upper[a] = std::min(grid.upper[a], std::numbers::pi);
  }
  return grid;
}

}  // namespace stewart
