#version 330 core
// FXAA's first pass: marks the pixels that are on an edge (FXAA 3.11's early exit test) with depth
// 0, for fxaa.frag to be drawn only there (depth test). llvmpipe runs every instruction of a
// shader for every pixel of a SIMD batch, whatever the branches say, but it skips the shader for a
// batch whose pixels all fail an early depth test: marked this way, the full FXAA costs only the
// few percent of the face's pixel batches that hold an edge.

#include "fxaa.glsl"

void main() {
    float m, s, n, w, e;
    luma_cross(ivec2(gl_FragCoord.xy), m, s, n, w, e);
    if (!is_edge(min(min(n, w), min(e, min(s, m))), max(max(n, w), max(e, max(s, m))))) {
        discard;
    }
    gl_FragDepth = 0.0;
}
