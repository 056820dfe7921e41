#version 330 core
// A neutral studio backdrop: a vertical gradient mixed in linear light with a soft vignette
// and a one-bit dither so the gradient shows no bands after 8-bit quantisation.

#include "common.glsl"

in vec2 v_uv;

uniform vec3 u_top;       // linear colour at the top
uniform vec3 u_bottom;    // linear colour at the bottom
uniform vec2 u_aspect;    // (width / height, 1)

out vec4 f_colour;

void main() {
    vec3 c = mix(u_bottom, u_top, smoothstep(0.0, 1.0, v_uv.y));
    vec2 q = (v_uv - vec2(0.5, 0.55)) * u_aspect;
    c *= 1.0 - 0.35 * smoothstep(0.2, 1.0, dot(q, q) * 1.6);
    float dither = (hash13(vec3(gl_FragCoord.xy, 1.0)) - 0.5) / 255.0;
    f_colour = vec4(encode_srgb(c) + dither, 1.0);
}
