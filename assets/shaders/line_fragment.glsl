#version 330 core
// Polylines are unlit.
in vec4 v_colour;
out vec4 f_colour;

void main() { f_colour = v_colour; }
