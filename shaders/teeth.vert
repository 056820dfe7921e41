#version 330 core
// Crowns of one dental arch, moved by the arch's rigid motion (identity for the upper teeth,
// the jaw for the lower). ``in_shade`` runs from the neck (0) to the biting edge (1).

in vec3 in_position;
in vec3 in_normal;
in float in_shade;

uniform mat4 u_view_proj;
uniform mat4 u_model;

out vec3 v_world;
out vec3 v_rest;     // before the rigid motion: how deep in the mouth the part sits
out vec3 v_normal;
out float v_shade;

void main() {
    vec4 world = u_model * vec4(in_position, 1.0);
    v_world = world.xyz;
    v_rest = in_position;
    v_normal = mat3(u_model) * in_normal;
    v_shade = in_shade;
    gl_Position = u_view_proj * world;
}
