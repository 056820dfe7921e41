#version 330 core
// The soft inside of the mouth (cavity walls, gums, tongue), lit per vertex: each vertex's rigid
// motion (the jaw for the lower gums and the tongue: one draw for all the parts), then wet, red and dark mucosa. Light
// reaches the inside of a mouth only through its opening, so everything darkens with its
// distance behind the opening (u_open_z; measured before the jaw's motion, which carries the
// lower parts and the lower lip down together) and, on the cavity walls, with how deep into
// the bag it lies (0 on the lip seam, 1 at the back of the throat); next to the seam the walls
// keep the colour of the lips' inner side. A tight highlight of the key light gives the wet
// sheen. Both sides of the cavity can face the camera, so the lighting uses the side that
// does. Per vertex because on llvmpipe the fragments are what costs, and these surfaces are
// small and dark (the same reasoning as skin.vert).

#include "common.glsl"

in vec3 in_position;
in vec3 in_normal;
in float in_depth;             // into the cavity: 0 on the seam; the gums and tongue say 0.07
in vec3 in_albedo;             // linear
in float in_gloss;             // strength of the wet highlight
in float in_jaw;               // 1: moves with the jaw (lower gums, tongue), 0: with the skull

uniform mat4 u_view_proj;
uniform mat4 u_jaw;            // the jaw's rigid motion
uniform vec3 u_rim_albedo;     // the lips' inner side, at depth 0
uniform float u_open_z;        // z of the mouth opening
uniform float u_reach;         // cm behind the opening over which light dies away

out vec3 v_colour;

void main() {
    mat4 model = in_jaw > 0.5 ? u_jaw : mat4(1.0);
    vec4 world = model * vec4(in_position, 1.0);
    vec3 v = normalize(u_camera_pos - world.xyz);
    vec3 n = normalize(mat3(model) * in_normal);
    n = dot(n, v) < 0.0 ? -n : n;
    float behind = max(u_open_z - in_position.z, 0.0) / u_reach;
    float light = 1.0 / (1.0 + behind * behind * 1.5);
    light *= 1.0 - 0.75 * smoothstep(0.1, 0.7, in_depth);
    vec3 albedo = mix(u_rim_albedo, in_albedo, smoothstep(0.0, 0.05, in_depth));
    float facing = clamp(dot(n, v), 0.0, 1.0);
    float key = clamp((dot(n, u_light_dir[0]) + 0.4) / 1.4, 0.0, 1.0);
    vec3 c = albedo * (0.25 + 0.55 * facing + 0.35 * key * u_light_colour[0]) * light;
    float s = max(dot(n, normalize(u_light_dir[0] + v)), 0.0);
    s *= s; s *= s; s *= s; s *= s; s *= s; s *= s;          // ^64
    v_colour = encode_srgb(tone_map(c + in_gloss * s * u_light_colour[0] * light * light));
    gl_Position = u_view_proj * world;
}
