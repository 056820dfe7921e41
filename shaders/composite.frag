#version 330 core
// Lays the resolved face layer (premultiplied by coverage: alpha is the fraction of samples the
// face covered) over the backdrop already in the framebuffer; blending is ONE, ONE_MINUS_SRC_ALPHA.

uniform sampler2D u_layer;

out vec4 f_colour;

void main() {
    f_colour = texelFetch(u_layer, ivec2(gl_FragCoord.xy), 0);
}
