#include "engine/project/camera_parser.hpp"

#include <limits>
#include <map>
#include <numbers>

#include "engine/scene/scene_builder.hpp"

namespace stewart::project_detail {

std::vector<Camera> parseCameras(const json& cameras, const Location& at) {
  requireArray(cameras, at, 0, std::numeric_limits<std::size_t>::max(),
               "camera objects {\"name\", \"eye\", \"target\", ...}");
  std::vector<Camera> result;
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    ObjectReader r(cameras[i], at.child(i));
    Camera c;
    c.name = readUniqueName(r, at, i, names, "camera");
    for (const std::string& preset : cameraPresetNames())
      if (c.name == preset) fail(r.at("name"), "is a preset's name", c.name, "a name other than the presets'");
    c.eye = r.vec3("eye", anyNumber("m"));
    c.target = r.vec3("target", anyNumber("m"));
    c.up = r.vec3("up", Vec3::UnitZ(), anyNumber());
    c.fov_y = r.angleDeg("fov_deg", 40.0, NumberRule{1.0, 170.0, false, false, "deg"});
    const Vec3 view = c.target - c.eye;
    if (view.norm() < 1e-9)
      fail(r.at("target"), "equals the eye position", cameras[i]["target"], "a point away from \"eye\"");
    if (c.up.norm() < 1e-12 || view.normalized().cross(c.up.normalized()).norm() < 1e-6)
      fail(r.at("up"), "zero or along the view direction", cameras[i].value("up", json::array({0, 0, 1})),
           "a direction not parallel to target - eye");
    const double distance = view.norm();
    c.near_clip = 0.01 * distance;
    c.far_clip = 100.0 * distance;
    r.finish();
    result.push_back(c);
  }
  return result;
}

}  // namespace stewart::project_detail
