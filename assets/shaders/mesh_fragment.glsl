#version 330 core
// Blinn-Phong with one directional light plus ambient (Scene::lighting).
in vec3 v_world_position;
in vec3 v_world_normal;

uniform vec4 u_colour;           // RGBA, alpha < 1 is blended
uniform vec3 u_light_direction;  // normalised, the way light travels
uniform float u_ambient;         // fraction of the colour lit without the light
uniform vec3 u_eye;              // camera position, world
uniform float u_specular;        // strength of the white highlight
uniform float u_shininess;

out vec4 f_colour;

void main() {
  vec3 n = normalize(v_world_normal);
  vec3 to_eye = normalize(u_eye - v_world_position);
  // Two-sided: the inside of an open or transparent shape is lit like its outside.
  if (dot(n, to_eye) < 0.0) n = -n;
  vec3 to_light = -u_light_direction;
  float diffuse = max(dot(n, to_light), 0.0);
  vec3 halfway = normalize(to_light + to_eye);
  float specular = diffuse > 0.0 ? pow(max(dot(n, halfway), 0.0), u_shininess) * u_specular : 0.0;
  float lit = 1.0 - u_ambient;
  vec3 rgb = u_colour.rgb * (u_ambient + lit * diffuse) + vec3(lit * specular);
  f_colour = vec4(min(rgb, vec3(1.0)), u_colour.a);
}
