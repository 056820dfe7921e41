// The brows as hair, per pixel (skin.frag; needs common.glsl): how much of a pixel is brow.
//
// A brow reads as hair by its strands' direction and its soft, broken edge, not by a flat band
// (issue 19). The band's extent comes from the interpolated brow coordinates (brow: across the
// band, +-1 at its edges, and beyond its ends; head/regions.py brow_tint); the strands from the
// skin's rest position under the pixel (rest.xy, cm), interpolated from static vertex data, so
// the strands stay on the skin when the brows move and never swim.
//
// The strands are the curves y = g(s) + c in the rest (s = |x|, y) plane, so their slope g'(s)
// is the strands' direction: steeply up at the inner head, lateral and a little up along the
// body, down along the tail, as brows grow. Each curve c = k * period is one stripe; a hash of
// k gives each strand its own dashes (start and length), width and reach towards the band's
// edge, so the edge is ragged and thins out. Under the strands a lighter tone fills the core,
// as skin seen between hairs. Stripes finer than a pixel fade into their mean (fwidth), so a
// small render shows a soft tone, not moire.

const float STRAND_PERIOD = 0.10;    // cm between strand curves, measured along y
const float STRAND_WIDTH = 0.42;     // of the period

float hair_hash(float n) {
    return fract(sin(n * 12.9898 + 78.233) * 43758.5453);
}

// The integral of smoothstep(a, b, x) from a to x.
float smoothstep_integral(float a, float b, float x) {
    float u = clamp((x - a) / (b - a), 0.0, 1.0);
    return (b - a) * (u * u * u - 0.5 * u * u * u * u) + max(x - b, 0.0);
}

// g'(s): the strands' slope at s cm from the midline, and g(s), its integral; ``tilt`` is
// added to the slope along the body: the lower hairs point up and out, the upper ones out and
// a little down, and they meet along the middle (the brow's herringbone).
float strand_slope(float s, float tilt) {
    return 0.1 + tilt + 2.3 * (1.0 - smoothstep(1.0, 2.2, s)) - 0.6 * smoothstep(3.8, 5.9, s);
}

float strand_curve(float s, float tilt) {
    return (2.4 + tilt) * s - 2.3 * smoothstep_integral(1.0, 2.2, s) - 0.6 * smoothstep_integral(3.8, 5.9, s);
}

// Coverage 0..1 of one layer of strands at rest point p = (|x|, y) with band radius r.
float strand_layer(vec2 p, float r, float tilt, float period, float seed) {
    float w = (p.y - strand_curve(p.x, tilt)) / period;    // constant along a strand
    float id = floor(w);
    float h = hair_hash(id + seed);
    float h2 = hair_hash(id * 1.7 + seed + 3.1);
    // dashes along the strand: hairs of 0.45-0.9 cm, tapered at both ends
    float slope = strand_slope(p.x, tilt);
    float u = p.x + 0.8 * p.y * slope / sqrt(1.0 + slope * slope);
    float span = 1.05;
    float along = fract((u + 2.3 * h) / span) * span;
    float len = 0.45 + 0.45 * h2;
    float dash = smoothstep(0.0, 0.05, along) * (1.0 - smoothstep(0.45 * len, len, along));
    // the strand's profile, anti-aliased by the pixel's footprint across the stripes
    float aa = max(fwidth(w), 1e-4);
    float f = abs(fract(w) - 0.5);
    float half_width = 0.5 * STRAND_WIDTH * (0.7 + 0.6 * h2);
    float line = 1.0 - smoothstep(half_width - aa, half_width + aa, f);
    line = mix(line, 2.0 * half_width, smoothstep(0.3, 0.7, aa));   // sub-pixel stripes: the mean
    // each strand reaches its own distance towards the band's edge
    float reach = 1.0 - smoothstep(0.55 + 0.45 * h, 0.75 + 0.45 * h, r);
    return line * dash * reach;
}

// How much of the pixel is brow (0..1); rest.z: 1 on the brows (strands), 0 on the lash lines.
float brow_cover(vec2 brow, vec3 rest) {
    float r = length(brow);
    float solid = 1.0 - smoothstep(0.4, 1.0, r);            // the lash lines: a plain dark line
    vec2 p = vec2(abs(rest.x), rest.y);
    float upper = smoothstep(-0.35, 0.35, brow.x);          // which half of the band
    float strands = max(strand_layer(p, r, 0.4, STRAND_PERIOD, 0.0) * (1.0 - upper),
                        strand_layer(p, r, -0.2, STRAND_PERIOD * 1.15, 7.0) * upper);
    strands = max(strands, 0.8 * strand_layer(p + vec2(0.41, 0.037), r, 0.1, STRAND_PERIOD * 1.4, 13.0));
    float core = 0.62 * (1.0 - smoothstep(0.15, 0.95, r));
    float hair = clamp(core + strands, 0.0, 0.96);
    return mix(solid, hair, rest.z);
}
