#pragma once
// The "cameras" array of a project file -> named Cameras (internal to
// engine/project): views a project defines beside the presets of
// engine/scene/scene_builder.hpp, for renders and the GUI.

#include <vector>

#include "engine/project/json_reader.hpp"
#include "engine/scene/scene.hpp"

namespace stewart::project_detail {

// Each entry {"name", "eye": [m], "target": [m], "up": [0, 0, 1], "fov_deg": 40};
// names are unique and not a preset's; eye and target differ; up is not along
// the view direction.
std::vector<Camera> parseCameras(const json& cameras, const Location& at);

}  // namespace stewart::project_detail
