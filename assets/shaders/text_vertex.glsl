#version 330 core
// Text: glyph quads built on the CPU, already in clip space, with atlas
// coordinates.
layout(location = 0) in vec2 a_clip_position;
layout(location = 1) in vec2 a_uv;

out vec2 v_uv;

void main() {
  v_uv = a_uv;
  gl_Position = vec4(a_clip_position, 0.0, 1.0);
}
