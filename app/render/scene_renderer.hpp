#pragma once
// Draws a stewart::Scene (engine/scene/scene.hpp) with OpenGL 3.3 core into the
// currently bound framebuffer. Needs a current context whose functions are
// loaded in a GlApi; the same renderer serves the GUI viewport (GLFW context)
// and offscreen frames (OffscreenRenderer).
//
// Colours are written as given (no sRGB encoding): a scene colour c appears
// in the image as round(255 * c) where unlit.

#include <Eigen/Core>

#include "app/render/gl_api.hpp"
#include "engine/scene/scene.hpp"

namespace stewart::render {

// Unit mesh -> world: the shape's transform times its size scale (see ShapeKind).
Eigen::Matrix4f modelMatrix(const Shape& shape);
// Inverse-transpose of modelMatrix's 3x3 part (normals under non-uniform scale).
Eigen::Matrix3f normalMatrix(const Shape& shape);
// Right-handed lookAt (OpenGL convention: the camera looks along -z).
Eigen::Matrix4f viewMatrix(const Camera& camera);
// OpenGL perspective projection, fov_y vertical, aspect = width / height.
Eigen::Matrix4f projectionMatrix(const Camera& camera, double aspect);

class SceneRenderer {
 public:
  // Builds the unit meshes and compiles the shaders in the current context.
  // Throws std::runtime_error (with the GLSL info log) on failure.
  explicit SceneRenderer(const GlApi& gl);
  // The context of construction must be current.
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Clears to scene.background and draws opaque shapes, polylines, then
  // transparent shapes (back to front by centre, front faces only, no depth
  // writes) into the bound framebuffer, viewport
  // (0, 0, width, height).
  void draw(const Scene& scene, int width, int height);

 private:
  struct Mesh {
    unsigned vao = 0, vbo = 0;
    int vertex_count = 0;
  };
  void uploadMesh(Mesh& mesh, const std::vector<float>& position_normal);
  void drawShape(const Shape& shape);
  void drawLines(const Scene& scene, const Eigen::Matrix4f& view_projection, int width, int height);

  GlApi gl_;
  Mesh box_, cylinder_, sphere_;
  unsigned mesh_program_ = 0, line_program_ = 0;
  unsigned line_vao_ = 0, line_vbo_ = 0;
  // Uniform locations.
  int u_model_ = -1, u_normal_matrix_ = -1, u_view_projection_ = -1, u_colour_ = -1, u_light_direction_ = -1,
      u_ambient_ = -1, u_eye_ = -1, u_specular_ = -1, u_shininess_ = -1;
  std::vector<float> line_vertices_;  // reused between frames
};

}  // namespace stewart::render
