#pragma once
// GLSL 3.30 core shaders of the renderer.

namespace cmasim::render::shaders {

// Instanced, lit meshes: per-vertex position/normal, per-instance model matrix and colour.
inline constexpr const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_m0;
layout(location = 3) in vec4 i_m1;
layout(location = 4) in vec4 i_m2;
layout(location = 5) in vec4 i_m3;
layout(location = 6) in vec4 i_color;
uniform mat4 u_view_proj;
out vec3 v_normal;
out vec4 v_color;
void main() {
  mat4 m = mat4(i_m0, i_m1, i_m2, i_m3);
  gl_Position = u_view_proj * (m * vec4(a_pos, 1.0));
  v_normal = transpose(inverse(mat3(m))) * a_normal;  // correct under non-uniform scale
  v_color = i_color;
}
)";

// Lambert with a key light and a weak fill from the other side, plus ambient. The normal is
// flipped on back faces, as imported meshes may be wound inconsistently.
inline constexpr const char* kMeshFragment = R"(#version 330 core
in vec3 v_normal;
in vec4 v_color;
uniform vec3 u_light_W;
uniform vec3 u_fill_W;
out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  float l = 0.40 + 0.55 * max(dot(n, u_light_W), 0.0) + 0.18 * max(dot(n, u_fill_W), 0.0);
  o_color = vec4(min(v_color.rgb * l, vec3(1.0)), v_color.a);
}
)";

// Unlit coloured lines and flat faces (grid, walls, trails, goal markers).
inline constexpr const char* kFlatVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;
uniform mat4 u_view_proj;
out vec4 v_color;
void main() {
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
  v_color = a_color;
}
)";

inline constexpr const char* kFlatFragment = R"(#version 330 core
in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)";

}  // namespace cmasim::render::shaders
