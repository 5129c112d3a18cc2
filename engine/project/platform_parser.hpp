#pragma once
// The "platform" section of a project file -> Model (internal to engine/project).

#include <string>

#include "engine/model/model.hpp"
#include "engine/project/json_reader.hpp"

namespace stewart::project_detail {

// Validates the platform object and compiles it into a consistent Model named
// `name`. Throws InputError naming the JSON pointer of the first bad field.
Model parsePlatform(const json& platform, const Location& at, const std::string& name);

// Physical ranges of the mass properties a project may give: up to 1000 t, and
// moments of inertia up to that of 1000 t at 10 m.
inline constexpr double kMaxMassKg = 1e6;
inline constexpr double kMaxInertiaKgM2 = 1e8;
// Centres of mass lie within this many times the platform's size (its largest
// joint radius) of their body's frame.
inline constexpr double kComReachFactor = 10.0;

// A rigid-body block {"mass", "com", "inertia"}: inertia as [Ixx, Iyy, Izz],
// [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] or a symmetric 3x3 array, kg m^2 about the com.
// The mass and moments must lie within kMaxMassKg and kMaxInertiaKgM2, and the
// com within kComReachFactor * platform_size of the body's origin.
RigidBodyInertia parseRigidBody(ObjectReader reader, double platform_size);

// A pose block {"position": [m], "orientation_deg": [roll, pitch, yaw]}.
Pose parsePoseBlock(ObjectReader reader, const Pose& fallback);

}  // namespace stewart::project_detail
