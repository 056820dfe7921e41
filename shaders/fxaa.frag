#version 330 core
// Post-process antialiasing: FXAA 3.11 "quality" (Timothy Lottes, NVIDIA, 2011; the PC quality
// path with preset 29's search steps), for frames drawn without multisampling (frame.py).
//
// A pixel whose neighbourhood is an edge in luma gets its colour read from across the edge, at
// the fraction of a pixel that the edge's two ends, found by walking along it, say the true edge
// covers it: long silhouette edges come out as smooth as a multisampled render's. Drawn only
// where fxaa_edges.frag marked an edge (depth test; see there why).

#include "fxaa.glsl"

uniform vec2 u_texel;          // 1 / size
uniform float u_subpix;        // 0..1: how much sub-pixel aliasing is removed (0.75 FXAA's default)

out vec4 f_colour;

const int STEPS = 12;
const float STEP[12] = float[12](1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0);

float luma_at(vec2 uv) {
    return luma(textureLod(u_image, uv, 0.0).rgb);
}

float luma_off(ivec2 p, ivec2 o, ivec2 last) {
    return luma(texelFetch(u_image, clamp(p + o, ivec2(0), last), 0).rgb);
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(u_image, 0) - 1;
    vec2 pos = gl_FragCoord.xy * u_texel;
    vec4 rgb_m = texelFetch(u_image, p, 0);
    float luma_m, luma_s, luma_n, luma_w, luma_e;
    luma_cross(p, luma_m, luma_s, luma_n, luma_w, luma_e);
    float range_max = max(max(luma_n, luma_w), max(luma_e, max(luma_s, luma_m)));
    float range_min = min(min(luma_n, luma_w), min(luma_e, min(luma_s, luma_m)));
    float range = range_max - range_min;
    if (!is_edge(range_min, range_max)) {
        f_colour = rgb_m;   // not an edge (the depth test lets no such pixel through)
        return;
    }

    float luma_sw = luma_off(p, ivec2(-1, -1), last);
    float luma_ne = luma_off(p, ivec2(1, 1), last);
    float luma_nw = luma_off(p, ivec2(-1, 1), last);
    float luma_se = luma_off(p, ivec2(1, -1), last);

    // Is the edge horizontal or vertical? (second differences along both axes)
    float luma_ns = luma_n + luma_s;
    float luma_we = luma_w + luma_e;
    float edge_horz = abs(-2.0 * luma_w + luma_nw + luma_sw)
                    + 2.0 * abs(-2.0 * luma_m + luma_ns)
                    + abs(-2.0 * luma_e + luma_ne + luma_se);
    float edge_vert = abs(-2.0 * luma_s + luma_sw + luma_se)
                    + 2.0 * abs(-2.0 * luma_m + luma_we)
                    + abs(-2.0 * luma_n + luma_nw + luma_ne);
    bool horz = edge_horz >= edge_vert;

    // Sub-pixel aliasing: how much the centre stands out of its neighbourhood's low-pass.
    float subpix_a = 2.0 * (luma_ns + luma_we) + (luma_nw + luma_sw + luma_ne + luma_se);
    float subpix_c = clamp(abs(subpix_a / 12.0 - luma_m) / range, 0.0, 1.0);
    float subpix_f = (-2.0 * subpix_c + 3.0) * subpix_c * subpix_c;

    // Which side of the pixel the edge is on: the steeper of the two gradients across it.
    float luma_1 = horz ? luma_s : luma_w;   // below / left
    float luma_2 = horz ? luma_n : luma_e;   // above / right
    float gradient_1 = luma_1 - luma_m;
    float gradient_2 = luma_2 - luma_m;
    bool side_1 = abs(gradient_1) >= abs(gradient_2);
    float gradient_scaled = 0.25 * max(abs(gradient_1), abs(gradient_2));
    float step_len = horz ? u_texel.y : u_texel.x;
    float luma_local = 0.5 * (side_1 ? luma_1 + luma_m : luma_2 + luma_m);
    if (side_1) {
        step_len = -step_len;
    }

    // Walk along the edge, half a pixel towards that side, both ways, until the luma pair leaves it.
    vec2 along = horz ? vec2(u_texel.x, 0.0) : vec2(0.0, u_texel.y);
    vec2 pos_b = pos + (horz ? vec2(0.0, 0.5 * step_len) : vec2(0.5 * step_len, 0.0));
    vec2 pos_n = pos_b - along * STEP[0];
    vec2 pos_p = pos_b + along * STEP[0];
    float end_n = luma_at(pos_n) - luma_local;
    float end_p = luma_at(pos_p) - luma_local;
    bool done_n = abs(end_n) >= gradient_scaled;
    bool done_p = abs(end_p) >= gradient_scaled;
    for (int i = 1; i < STEPS && !(done_n && done_p); ++i) {
        if (!done_n) {
            pos_n -= along * STEP[i];
            end_n = luma_at(pos_n) - luma_local;
            done_n = abs(end_n) >= gradient_scaled;
        }
        if (!done_p) {
            pos_p += along * STEP[i];
            end_p = luma_at(pos_p) - luma_local;
            done_p = abs(end_p) >= gradient_scaled;
        }
    }

    // The nearer end decides: if its luma change has the sign the centre's would, the edge
    // crosses this pixel at the fraction given by the distance to that end.
    float dist_n = horz ? pos.x - pos_n.x : pos.y - pos_n.y;
    float dist_p = horz ? pos_p.x - pos.x : pos_p.y - pos.y;
    bool centre_below = luma_m - luma_local < 0.0;
    bool good = dist_n < dist_p ? ((end_n < 0.0) != centre_below) : ((end_p < 0.0) != centre_below);
    float offset = good ? 0.5 - min(dist_n, dist_p) / (dist_n + dist_p) : 0.0;
    offset = max(offset, subpix_f * subpix_f * u_subpix);

    vec2 at = pos + (horz ? vec2(0.0, offset * step_len) : vec2(offset * step_len, 0.0));
    f_colour = textureLod(u_image, at, 0.0);   // alpha too: premultiplied over a transparent backdrop
}
