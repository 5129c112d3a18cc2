#pragma once
// Load cases of paper 000: one force or moment component transmitted through
// a serial axis's bearing, taken about a chosen point and expressed in a
// chosen frame of the structure above the hexapod. Maximising it over all
// motions gives the load case for a finite-element stress analysis; the
// translational and angular accelerations at that point go with it.

#include <string>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/model/model.hpp"

namespace stewart {

struct LoadCase {
  std::string name;
  // The cut: the wrench that serial axis `cut_axis`'s parent (the platform
  // for axis 7, axis 7's body for axis 8) exerts on the axis's moving body and
  // everything it carries, through the bearing (drive torque included). Cut 0
  // is the flange between the hexapod and the structure above it.
  int cut_axis = 0;
  // The frame the point is fixed in and the components are expressed in:
  // -1 = the platform frame, k = serial axis k's joint frame (turning with it).
  int frame = 0;
  Vec3 point = Vec3::Zero();  // m, in `frame`: the moment is taken about it
  int component = 0;          // 0..2: force x, y, z [N]; 3..5: moment x, y, z [N m]
  std::string note;
};

// "fx", "fy", "fz", "mx", "my", "mz"; -1 for an unknown name.
const char* loadComponentName(int component);
int loadComponentIndex(const std::string& name);
// "N" or "N m".
const char* loadComponentUnit(int component);

// Frame names used in project files and reports: "platform" (-1), "axis7"
// (serial axis 0), "axis8" (serial axis 1): the hexapod's six actuators are
// motors 1-6, so serial axis k is motor 7 + k.
std::string serialAxisId(int axis);
std::string loadFrameName(int frame);
// The frame or axis index of an id ("platform" -> -1, "axis7" -> 0); throws
// InputError naming `field`, the value and the model's ids if it has no such axis.
int loadFrameIndex(const Model& model, const std::string& id, const std::string& field);
int serialAxisIndex(const Model& model, const std::string& id, const std::string& field);

// One-line description, e.g. "moment x at (0, 0, 0) m in axis7 through the axis7 bearing".
std::string describeLoadCase(const LoadCase& load);

}  // namespace stewart
