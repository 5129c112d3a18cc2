#version 330 core
// Polylines: quads expanded on the CPU, already in clip space.
layout(location = 0) in vec4 a_clip_position;
layout(location = 1) in vec4 a_colour;

out vec4 v_colour;

void main() {
  v_colour = a_colour;
  gl_Position = a_clip_position;
}
