#include "app/render/scene_renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/render/embedded_shaders.hpp"
#include "app/render/gl_program.hpp"

namespace stewart::render {

namespace {

constexpr int kCylinderSegments = 48;
constexpr int kSphereSegments = 24;  // around z
constexpr int kSphereRings = 16;     // pole to pole
constexpr float kSpecular = 0.2f;
constexpr float kShininess = 32.0f;

using V3 = Eigen::Vector3f;

void pushVertex(std::vector<float>& out, const V3& p, const V3& n) {
  out.insert(out.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
}

// Unit box [-0.5, 0.5]^3, flat normals, counter-clockwise seen from outside.
std::vector<float> boxVertices() {
  std::vector<float> out;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      V3 n = V3::Zero();
      n[axis] = static_cast<float>(sign);
      // u, v span the face so that u x v = n.
      V3 u = V3::Zero(), v = V3::Zero();
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = 1.0f;
      if (sign < 0) std::swap(u, v);
      const V3 c = 0.5f * n;
      const V3 p00 = c - 0.5f * u - 0.5f * v, p10 = c + 0.5f * u - 0.5f * v, p11 = c + 0.5f * u + 0.5f * v,
               p01 = c - 0.5f * u + 0.5f * v;
      for (const V3& p : {p00, p10, p11, p00, p11, p01}) pushVertex(out, p, n);
    }
  }
  return out;
}

// Radius 1, z in [-0.5, 0.5], smooth side, flat caps.
std::vector<float> cylinderVertices() {
  std::vector<float> out;
  auto ring = [](int i) {
    const float a = 2.0f * std::numbers::pi_v<float> * static_cast<float>(i % kCylinderSegments) / kCylinderSegments;
    return V3(std::cos(a), std::sin(a), 0.0f);
  };
  const V3 top(0, 0, 0.5f), bottom(0, 0, -0.5f);
  for (int i = 0; i < kCylinderSegments; ++i) {
    const V3 r0 = ring(i), r1 = ring(i + 1);
    const V3 b0 = r0 + bottom, b1 = r1 + bottom, t0 = r0 + top, t1 = r1 + top;
    pushVertex(out, b0, r0);
    pushVertex(out, b1, r1);
    pushVertex(out, t1, r1);
    pushVertex(out, b0, r0);
    pushVertex(out, t1, r1);
    pushVertex(out, t0, r0);
    pushVertex(out, top, V3::UnitZ());
    pushVertex(out, t0, V3::UnitZ());
    pushVertex(out, t1, V3::UnitZ());
    pushVertex(out, bottom, -V3::UnitZ());
    pushVertex(out, b1, -V3::UnitZ());
    pushVertex(out, b0, -V3::UnitZ());
  }
  return out;
}

// Radius 1, smooth normals.
std::vector<float> sphereVertices() {
  std::vector<float> out;
  auto point = [](int seg, int ring) {
    const float theta = std::numbers::pi_v<float> * static_cast<float>(ring) / kSphereRings;  // from +z
    const float phi = 2.0f * std::numbers::pi_v<float> * static_cast<float>(seg % kSphereSegments) / kSphereSegments;
    return V3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  };
  for (int r = 0; r < kSphereRings; ++r) {
    for (int s = 0; s < kSphereSegments; ++s) {
      const V3 a = point(s, r), b = point(s, r + 1), c = point(s + 1, r + 1), d = point(s + 1, r);
      if (r != 0) {
        pushVertex(out, a, a);
        pushVertex(out, b, b);
        pushVertex(out, d, d);
      }
      if (r != kSphereRings - 1) {
        pushVertex(out, d, d);
        pushVertex(out, b, b);
        pushVertex(out, c, c);
      }
    }
  }
  return out;
}

Eigen::Vector3d sizeScale(const Shape& shape) {
  const Vec3& s = shape.size;
  switch (shape.kind) {
    case ShapeKind::Box:
      return s;  // unit box has full extents 1
    case ShapeKind::Cylinder:
      return Vec3(s.x(), s.y(), s.z());  // unit radius 1, length 1
    case ShapeKind::Sphere:
      return s;  // unit radius 1
  }
  return s;
}

}  // namespace

Eigen::Matrix4f modelMatrix(const Shape& shape) {
  Eigen::Matrix4d m = shape.transform.matrix();
  m.block<3, 3>(0, 0) = m.block<3, 3>(0, 0) * sizeScale(shape).asDiagonal();
  return m.cast<float>();
}

Eigen::Matrix3f normalMatrix(const Shape& shape) {
  Vec3 s = sizeScale(shape);
  // A zero extent (a flat box) keeps a finite, normalisable normal.
  for (int i = 0; i < 3; ++i) {
    if (std::abs(s[i]) < 1e-9) s[i] = s[i] < 0 ? -1e-9 : 1e-9;
  }
  // (R S)^-T = R S^-1 for a rotation R and a diagonal S.
  const Mat3 n = shape.transform.linear() * s.cwiseInverse().asDiagonal();
  return n.cast<float>();
}

Eigen::Matrix4f viewMatrix(const Camera& camera) {
  const Vec3 f = (camera.target - camera.eye).normalized();
  Vec3 up = camera.up.normalized();
  if (std::abs(f.dot(up)) > 0.999999) up = std::abs(f.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitY();
  const Vec3 s = f.cross(up).normalized();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(camera.eye);
  m(1, 3) = -u.dot(camera.eye);
  m(2, 3) = f.dot(camera.eye);
  return m.cast<float>();
}

Eigen::Matrix4f projectionMatrix(const Camera& camera, double aspect) {
  const double f = 1.0 / std::tan(0.5 * camera.fov_y);
  const double n = camera.near_clip, fa = camera.far_clip;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (fa + n) / (n - fa);
  m(2, 3) = 2.0 * fa * n / (n - fa);
  m(3, 2) = -1.0;
  return m.cast<float>();
}

SceneRenderer::SceneRenderer(const GlApi& gl) : gl_(gl) {
  mesh_program_ = linkProgram(gl_, shaders::k_mesh_vertex, shaders::k_mesh_fragment, "mesh");
  try {
    line_program_ = linkProgram(gl_, shaders::k_line_vertex, shaders::k_line_fragment, "line");
  } catch (...) {
    gl_.DeleteProgram(mesh_program_);
    throw;
  }
  u_model_ = gl_.GetUniformLocation(mesh_program_, "u_model");
  u_normal_matrix_ = gl_.GetUniformLocation(mesh_program_, "u_normal_matrix");
  u_view_projection_ = gl_.GetUniformLocation(mesh_program_, "u_view_projection");
  u_colour_ = gl_.GetUniformLocation(mesh_program_, "u_colour");
  u_light_direction_ = gl_.GetUniformLocation(mesh_program_, "u_light_direction");
  u_ambient_ = gl_.GetUniformLocation(mesh_program_, "u_ambient");
  u_eye_ = gl_.GetUniformLocation(mesh_program_, "u_eye");
  u_specular_ = gl_.GetUniformLocation(mesh_program_, "u_specular");
  u_shininess_ = gl_.GetUniformLocation(mesh_program_, "u_shininess");

  uploadMesh(box_, boxVertices());
  uploadMesh(cylinder_, cylinderVertices());
  uploadMesh(sphere_, sphereVertices());

  gl_.GenVertexArrays(1, &line_vao_);
  gl_.GenBuffers(1, &line_vbo_);
  gl_.BindVertexArray(line_vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 8 * sizeof(float), nullptr);
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 8 * sizeof(float), reinterpret_cast<void*>(4 * sizeof(float)));
  gl_.BindVertexArray(0);
  checkGlError(gl_, "SceneRenderer setup");
}

SceneRenderer::~SceneRenderer() {
  for (Mesh* mesh : {&box_, &cylinder_, &sphere_}) {
    gl_.DeleteBuffers(1, &mesh->vbo);
    gl_.DeleteVertexArrays(1, &mesh->vao);
  }
  gl_.DeleteBuffers(1, &line_vbo_);
  gl_.DeleteVertexArrays(1, &line_vao_);
  gl_.DeleteProgram(mesh_program_);
  gl_.DeleteProgram(line_program_);
}

void SceneRenderer::uploadMesh(Mesh& mesh, const std::vector<float>& position_normal) {
  gl_.GenVertexArrays(1, &mesh.vao);
  gl_.GenBuffers(1, &mesh.vbo);
  gl_.BindVertexArray(mesh.vao);
  gl_.BindBuffer(GL_ARRAY_BUFFER, mesh.vbo);
  gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(position_normal.size() * sizeof(float)),
                 position_normal.data(), GL_STATIC_DRAW);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  gl_.BindVertexArray(0);
  mesh.vertex_count = static_cast<int>(position_normal.size() / 6);
}

void SceneRenderer::drawShape(const Shape& shape) {
  const Mesh& mesh = shape.kind == ShapeKind::Box ? box_ : shape.kind == ShapeKind::Cylinder ? cylinder_ : sphere_;
  const Eigen::Matrix4f model = modelMatrix(shape);
  const Eigen::Matrix3f normal = normalMatrix(shape);
  gl_.UniformMatrix4fv(u_model_, 1, GL_FALSE, model.data());  // Eigen is column-major like GL
  gl_.UniformMatrix3fv(u_normal_matrix_, 1, GL_FALSE, normal.data());
  gl_.Uniform4f(u_colour_, shape.colour.r, shape.colour.g, shape.colour.b, shape.colour.a);
  gl_.BindVertexArray(mesh.vao);
  gl_.DrawArrays(GL_TRIANGLES, 0, mesh.vertex_count);
}

void SceneRenderer::drawLines(const Scene& scene, const Eigen::Matrix4f& view_projection, int width, int height) {
  line_vertices_.clear();
  const Eigen::Vector2f pixel_to_ndc(2.0f / static_cast<float>(width), 2.0f / static_cast<float>(height));
  auto emit = [&](const Eigen::Vector4f& clip, const Rgba& c) {
    line_vertices_.insert(line_vertices_.end(), {clip.x(), clip.y(), clip.z(), clip.w(), c.r, c.g, c.b, c.a});
  };
  for (const Polyline& line : scene.lines) {
    const std::size_t n = line.points.size();
    if (n < 2) continue;
    const std::size_t segments = line.closed && n > 2 ? n : n - 1;
    const float half_width = 0.5f * std::max(line.width_px, 1.0f);
    for (std::size_t i = 0; i < segments; ++i) {
      Eigen::Vector4f a = view_projection * line.points[i].cast<float>().homogeneous();
      Eigen::Vector4f b = view_projection * line.points[(i + 1) % n].cast<float>().homogeneous();
      // Clip against the near plane (z > -w) so that w stays positive.
      const float da = a.z() + a.w(), db = b.z() + b.w();
      if (da < 0 && db < 0) continue;
      if (da < 0) a = a + (b - a) * (da / (da - db));
      if (db < 0) b = b + (a - b) * (db / (db - da));
      if (a.w() <= 0 || b.w() <= 0) continue;
      // Screen-space direction in pixels.
      const Eigen::Vector2f sa = a.head<2>() / a.w(), sb = b.head<2>() / b.w();
      Eigen::Vector2f d((sb.x() - sa.x()) / pixel_to_ndc.x(), (sb.y() - sa.y()) / pixel_to_ndc.y());
      const float length = d.norm();
      if (length < 1e-6f) continue;
      d /= length;
      // Perpendicular and along-the-line offsets (square caps fill the joints), in NDC.
      const Eigen::Vector2f side = Eigen::Vector2f(-d.y(), d.x()).cwiseProduct(pixel_to_ndc) * half_width;
      const Eigen::Vector2f along = d.cwiseProduct(pixel_to_ndc) * half_width;
      auto offset = [](Eigen::Vector4f p, const Eigen::Vector2f& ndc) {
        p.x() += ndc.x() * p.w();
        p.y() += ndc.y() * p.w();
        return p;
      };
      const Eigen::Vector4f a0 = offset(a, -side - along), a1 = offset(a, side - along);
      const Eigen::Vector4f b0 = offset(b, -side + along), b1 = offset(b, side + along);
      for (const Eigen::Vector4f* p : {&a0, &b0, &b1, &a0, &b1, &a1}) emit(*p, line.colour);
    }
  }
  if (line_vertices_.empty()) return;
  gl_.UseProgram(line_program_);
  gl_.BindVertexArray(line_vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(line_vertices_.size() * sizeof(float)), line_vertices_.data(),
                 GL_STREAM_DRAW);
  // Lines lying on a surface (grids, frames) win the depth test against it.
  gl_.Enable(GL_POLYGON_OFFSET_FILL);
  gl_.PolygonOffset(-1.0f, -4.0f);
  gl_.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(line_vertices_.size() / 8));
  gl_.Disable(GL_POLYGON_OFFSET_FILL);
}

void SceneRenderer::draw(const Scene& scene, int width, int height) {
  if (width <= 0 || height <= 0) return;
  gl_.Viewport(0, 0, width, height);
  gl_.ClearColor(scene.background.r, scene.background.g, scene.background.b, scene.background.a);
  gl_.ClearDepth(1.0);
  gl_.DepthMask(GL_TRUE);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.DepthFunc(GL_LEQUAL);
  gl_.Disable(GL_CULL_FACE);
  gl_.Enable(GL_BLEND);
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  const Eigen::Matrix4f view = viewMatrix(scene.camera);
  const Eigen::Matrix4f view_projection =
      projectionMatrix(scene.camera, static_cast<double>(width) / static_cast<double>(height)) * view;

  Vec3 light = scene.lighting.direction;
  light = light.norm() > 0 ? light.normalized() : Vec3(0, 0, -1);

  gl_.UseProgram(mesh_program_);
  gl_.UniformMatrix4fv(u_view_projection_, 1, GL_FALSE, view_projection.data());
  gl_.Uniform3f(u_light_direction_, static_cast<float>(light.x()), static_cast<float>(light.y()),
                static_cast<float>(light.z()));
  gl_.Uniform1f(u_ambient_, std::clamp(scene.lighting.ambient, 0.0f, 1.0f));
  const Vec3& eye = scene.camera.eye;
  gl_.Uniform3f(u_eye_, static_cast<float>(eye.x()), static_cast<float>(eye.y()), static_cast<float>(eye.z()));
  gl_.Uniform1f(u_specular_, kSpecular);
  gl_.Uniform1f(u_shininess_, kShininess);

  std::vector<std::pair<float, const Shape*>> transparent;
  for (const Shape& shape : scene.shapes) {
    if (shape.colour.a <= 0.0f) continue;
    if (shape.colour.a < 1.0f) {
      const Eigen::Vector3f centre = shape.transform.translation().cast<float>();
      const float depth = (view * centre.homogeneous()).z();  // negative in front of the camera
      transparent.emplace_back(depth, &shape);
      continue;
    }
    drawShape(shape);
  }

  drawLines(scene, view_projection, width, height);

  if (!transparent.empty()) {
    // Farthest first (most negative view z), without writing depth.
    std::stable_sort(transparent.begin(), transparent.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    gl_.UseProgram(mesh_program_);
    // Front faces only (the meshes wind counter-clockwise outwards), so a
    // closed shape blends once; a mirroring size flips the winding.
    gl_.DepthMask(GL_FALSE);
    gl_.Enable(GL_CULL_FACE);
    gl_.CullFace(GL_BACK);
    for (const auto& [depth, shape] : transparent) {
      const double det = shape->transform.linear().determinant() * sizeScale(*shape).prod();
      gl_.FrontFace(det < 0 ? GL_CW : GL_CCW);
      drawShape(*shape);
    }
    gl_.FrontFace(GL_CCW);
    gl_.Disable(GL_CULL_FACE);
    gl_.DepthMask(GL_TRUE);
  }
  gl_.BindVertexArray(0);
  gl_.UseProgram(0);
  checkGlError(gl_, "SceneRenderer::draw");
}

}  // namespace stewart::render
