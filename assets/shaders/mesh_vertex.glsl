#version 330 core
// Shapes (app/render/scene_renderer.cpp): unit meshes placed by u_model.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_model;            // local -> world, including the shape's size
uniform mat3 u_normal_matrix;    // inverse-transpose of u_model's 3x3 part
uniform mat4 u_view_projection;  // world -> clip

out vec3 v_world_position;
out vec3 v_world_normal;

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world_position = world.xyz;
  v_world_normal = u_normal_matrix * a_normal;
  gl_Position = u_view_projection * world;
}
