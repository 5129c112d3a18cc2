#version 330 core
// Text: coverage from the single-channel glyph atlas, colour from a uniform.
uniform sampler2D u_atlas;
uniform vec4 u_colour;
in vec2 v_uv;
out vec4 f_colour;

void main() { f_colour = vec4(u_colour.rgb, u_colour.a * texture(u_atlas, v_uv).r); }
