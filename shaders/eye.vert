#version 330 core
// Eyeball: a unit sphere scaled to the eye's radius, turned by the gaze rotation and moved to
// the eye centre. The fragment shader paints sclera, iris and pupil from the local position.

in vec3 in_position;    // unit sphere, the rest gaze along +z

uniform mat4 u_view_proj;
uniform mat3 u_rotation;   // gaze rotation (head space)
uniform vec3 u_centre;     // eye centre, cm
uniform float u_radius;    // eyeball radius, cm

out vec3 v_local;      // the only varying: world position and normal follow from it

void main() {
    v_local = in_position;
    vec3 world = u_centre + u_radius * (u_rotation * in_position);
    gl_Position = u_view_proj * vec4(world, 1.0);
}
