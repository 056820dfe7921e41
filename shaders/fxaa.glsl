// Shared by the two FXAA passes (fxaa_edges.frag, fxaa.frag): the luma of the frame's pixels and
// FXAA 3.11's early exit, the test of whether a pixel is on an edge at all. The luma is that of
// the sRGB values as written (FXAA expects perceptual luma).

uniform sampler2D u_image;     // the frame, bilinear filtering, clamped at the borders
uniform float u_edge;          // minimum local contrast, relative to the brightest luma (0.166)
uniform float u_edge_min;      // and absolute, for dark areas (0.0833)

float luma(vec3 c) {
    return dot(c, vec3(0.299, 0.587, 0.114));
}

// The luma of pixel p and of its four neighbours (clamped at the image's borders).
void luma_cross(ivec2 p, out float m, out float s, out float n, out float w, out float e) {
    ivec2 last = textureSize(u_image, 0) - 1;
    m = luma(texelFetch(u_image, p, 0).rgb);
    s = luma(texelFetch(u_image, ivec2(p.x, max(p.y - 1, 0)), 0).rgb);
    n = luma(texelFetch(u_image, ivec2(p.x, min(p.y + 1, last.y)), 0).rgb);
    w = luma(texelFetch(u_image, ivec2(max(p.x - 1, 0), p.y), 0).rgb);
    e = luma(texelFetch(u_image, ivec2(min(p.x + 1, last.x), p.y), 0).rgb);
}

bool is_edge(float range_min, float range_max) {
    return range_max - range_min >= max(u_edge_min, range_max * u_edge);
}
