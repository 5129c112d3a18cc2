#pragma once
// The "platform" section of a project file -> Model (internal to engine/project).

#include <string>

#include "engine/model/model.hpp"
#include "engine/project/json_reader.hpp"

namespace stewart::project_detail {

// Validates the platform object and compiles it into a consistent Model named
// `name`. Throws InputError naming the JSON pointer of the first bad field.
Model parsePlatform(const json& platform, const Location& at, const std::string& name);

// A rigid-body block {"mass", "com", "inertia"}: inertia as [Ixx, Iyy, Izz],
// [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] or a symmetric 3x3 array, kg m^2 about the com.
RigidBodyInertia parseRigidBody(ObjectReader reader);

// A pose block {"position": [m], "orientation_deg": [roll, pitch, yaw]}.
Pose parsePoseBlock(ObjectReader reader, const Pose& fallback);

}  // namespace stewart::project_detail
