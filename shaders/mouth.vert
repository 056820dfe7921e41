#version 330 core
// The soft inside of the mouth (cavity walls, gums, tongue): world positions and normals, the
// part's rigid motion (the jaw for the lower gums and the tongue) and, for the cavity, how deep
// into the bag a vertex lies (0 on the lip seam, 1 at the back of the throat).

in vec3 in_position;
in vec3 in_normal;
in float in_depth;

uniform mat4 u_view_proj;
uniform mat4 u_model;          // identity, or the jaw's rigid motion

out vec3 v_world;
out vec3 v_rest;     // before the rigid motion: how deep in the mouth the part sits
out vec3 v_normal;
out float v_depth;

void main() {
    vec4 world = u_model * vec4(in_position, 1.0);
    v_world = world.xyz;
    v_rest = in_position;
    v_normal = mat3(u_model) * in_normal;
    v_depth = in_depth;
    gl_Position = u_view_proj * world;
}
