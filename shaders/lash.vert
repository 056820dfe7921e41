#version 330 core
// Eyelashes (render/lashes.py): a ribbon per lid, root on the lid margin, tip in the air. The
// positions come from the solved mesh each frame; in_lash is static: the strand coordinate
// along the margin (strands), the place along the lash (0 root .. 1 tip) and the lashes'
// presence (0 where they have faded out towards a canthus, 1 from 30% of the longest).

in vec3 in_position;
in vec3 in_lash;

uniform mat4 u_view_proj;

out vec3 v_lash;
out vec3 v_position;

void main() {
    v_lash = in_lash;
    v_position = in_position;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
