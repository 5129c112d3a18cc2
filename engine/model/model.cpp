#include "engine/model/model.hpp"

#include <cassert>
#include <stdexcept>
#include <string>

namespace stewart {

const char* familyName(Family f) {
  switch (f) {
    case Family::Hexapod:
      return "hexapod";
    case Family::Rss6:
      return "rss6";
    case Family::Rss3Lift:
      return "rss3_lift";
  }
  return "?";
}

int Model::dof() const {
  int n = 0;
  for (bool f : free_coordinates) n += f ? 1 : 0;
  return n;
}

std::vector<int> Model::freeCoordinateIndices() const {
  std::vector<int> idx;
  for (int i = 0; i < 6; ++i)
    if (free_coordinates[i]) idx.push_back(i);
  return idx;
}

bool MotionLimits::anyRange() const {
  for (int c = 0; c < 6; ++c)
    if (rangeLimited(c)) return true;
  return false;
}

bool MotionLimits::anyRate() const {
  for (int c = 0; c < 6; ++c)
    if (max_velocity[c] > 0.0 || max_acceleration[c] > 0.0) return true;
  return false;
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::logic_error("inconsistent model: " + what);
}
bool isUnit(const Vec3& v) {
  return std::abs(v.norm() - 1.0) < 1e-9;
}
}  // namespace

void checkModelConsistency(const Model& m) {
  const int n = m.legCount();
  require(n == 6 || n == 3, "leg count " + std::to_string(n));
  require(static_cast<int>(m.actuator_limits.size()) == n, "one actuator limit per leg");
  require(static_cast<int>(m.leg_inertia.size()) == n, "one leg inertia per leg");
  require(m.dof() == n, "free coordinates must equal the number of legs");
  require(m.characteristic_length > 0, "characteristic length must be positive");
  for (int i = 0; i < n; ++i) {
    const Leg& leg = m.legs[i];
    const std::string tag = "leg " + std::to_string(i + 1);
    require(isUnit(leg.lower_joint_axis) && isUnit(leg.upper_joint_axis), tag + " joint axes must be unit");
    if (m.isRotary()) {
      require(isUnit(leg.crank_u) && isUnit(leg.crank_v), tag + " crank directions must be unit");
      require(std::abs(leg.crank_u.dot(leg.crank_v)) < 1e-9, tag + " crank directions must be orthogonal");
      require(leg.crank_length > 0 && leg.rod_length > 0, tag + " crank and rod lengths must be positive");
      require(leg.crank_branch == 1 || leg.crank_branch == -1, tag + " crank branch must be +1 or -1");
    }
    require(m.actuator_limits[i].min < m.actuator_limits[i].max, tag + " actuator min must be below max");
  }
  require(m.serial_axes.empty() || m.family == Family::Hexapod, "serial axes only on the hexapod");
  require(m.serial_axes.size() <= 2, "at most two serial axes");
  const MotionLimits& ml = m.motion_limits;
  for (int c = 0; c < 6; ++c) {
    require(ml.min[c] <= 0.0 && ml.max[c] >= 0.0 && ml.min[c] < ml.max[c], "motion range must contain home");
    require(ml.max_velocity[c] >= 0.0 && ml.max_acceleration[c] >= 0.0, "motion rate limits must be >= 0");
    require(
        m.free_coordinates[c] || (!ml.rangeLimited(c) && ml.max_velocity[c] == 0.0 && ml.max_acceleration[c] == 0.0),
        "motion limits only on free coordinates");
  }
  require(ml.max_condition_number == 0.0 || ml.max_condition_number > 1.0, "condition bound must exceed 1");
  require(m.lift_drive.has_value() == (m.family == Family::Rss3Lift), "lift drive exactly on the lift");
}

Eigen::Isometry3d serialAxisFrame(const Model& model, const Pose& pose, const std::vector<double>& axis_angles, int k) {
  assert(k >= 0 && k < static_cast<int>(model.serial_axes.size()));
  assert(axis_angles.size() >= model.serial_axes.size());
  Eigen::Isometry3d T = transformOf(pose);
  for (int j = 0; j <= k; ++j) {
    T = T * model.serial_axes[j].frame_on_parent * Eigen::AngleAxisd(axis_angles[j], Vec3::UnitZ());
  }
  return T;
}

}  // namespace stewart
