#version 330 core
// Skin: positions and normals arrive in world space (the solver's output), tint is static.

in vec3 in_position;
in vec3 in_normal;
in vec2 in_tint;        // lip weight, brow weight (FaceMesh.tint)

uniform mat4 u_view_proj;

out vec3 v_position;
out vec3 v_normal;
out vec2 v_tint;

void main() {
    v_position = in_position;
    v_normal = in_normal;
    v_tint = in_tint;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
