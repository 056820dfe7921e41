#version 330 core
// Eyelashes as separate strands with alpha (render/lashes.py). Across the ribbon a stripe field
// (one stripe per strand, v_lash.x counts strands along the margin) gives each strand a hash:
// its own length (a fraction of the ribbon's), thickness and a sideways sweep towards the tip;
// a strand tapers from root to tip. Stripes finer than a pixel fade into their mean coverage
// (fwidth), so a small render shows a soft dark fringe, not moire. Lit flat: hemisphere light
// and a little of the key, dark and matte like hair.

#include "common.glsl"

uniform vec3 u_lash;    // linear albedo

in vec3 v_lash;
in vec3 v_position;

out vec4 f_colour;

float lash_hash(float n) {
    return fract(sin(n * 17.137 + 3.7) * 43758.5453);
}

void main() {
    float v = clamp(v_lash.y, 0.0, 1.0);
    float strands = 0.0;
    for (int layer = 0; layer < 2; ++layer) {
        float w = v_lash.x * (layer == 0 ? 1.0 : 0.77) + float(layer) * 0.43;
        float id = floor(w);
        float h = lash_hash(id + 31.0 * float(layer));
        float h2 = lash_hash(id * 1.9 + 5.0 + 31.0 * float(layer));
        float reach = 0.55 + 0.45 * h;                       // this strand's length
        float sweep = (h2 - 0.5) * 0.8 * v * v;              // and its sideways curve
        float f = abs(fract(w + sweep) - 0.5);
        float half_width = (0.2 + 0.1 * h2) * (1.0 - 0.8 * v / reach);
        float aa = max(fwidth(w), 1e-4);
        float line = 1.0 - smoothstep(half_width - aa, half_width + aa, f);
        line = mix(line, min(1.0, 2.6 * half_width), smoothstep(0.3, 0.7, aa));
        line *= 1.0 - smoothstep(reach - 0.12, reach, v);
        strands = max(strands, line);
    }
    // the roots crowd into a dark line along the margin
    float alpha = max(strands, 1.0 - smoothstep(0.04, 0.16, v)) * 0.97 * clamp(v_lash.z, 0.0, 1.0);
    if (alpha < 0.01) {
        discard;
    }
    vec3 light = u_sky * 0.9 + u_light_colour[0] * 0.25;
    f_colour = vec4(encode_srgb(tone_map(u_lash * light)), alpha);
}
