#pragma once
// Shared helpers for the render tests: output folder and simple scenes.

#include <filesystem>
#include <string>

#include "app/render/image.hpp"
#include "engine/scene/scene.hpp"

namespace stewart::render::test {

inline std::filesystem::path outputDir() {
  std::filesystem::path dir = std::filesystem::path(STEWART_TEST_OUTPUT_DIR) / "render";
  std::filesystem::create_directories(dir);
  return dir;
}

inline void save(const Image& image, const std::string& name) {
  writePng(image, outputDir() / (name + ".png"));
}

// Camera on -y looking at the origin, light travelling along +y (straight at
// the faces the camera sees).
inline Scene straightOnScene() {
  Scene scene;
  scene.camera.eye = Vec3(0, -4, 0);
  scene.camera.target = Vec3::Zero();
  scene.camera.up = Vec3::UnitZ();
  scene.camera.fov_y = 0.7;
  scene.camera.near_clip = 0.1;
  scene.camera.far_clip = 20.0;
  scene.lighting.direction = Vec3(0, 1, 0);
  scene.lighting.ambient = 0.25f;
  return scene;
}

inline int byteOf(float c) {
  return static_cast<int>(c * 255.0f + 0.5f);
}

}  // namespace stewart::render::test
