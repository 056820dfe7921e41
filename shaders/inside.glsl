// The inside of the head, seen through an opening: the mouth's dark interior, or, seen through
// an eye opening (the view ray passes near an eye centre), the pink of the caruncle and the
// conjunctiva, which fill the inner canthus past the eyeball where a dark wedge showed. Shared
// by interior.frag (the back-face pass) and skin.frag (drawn with culling off), so both paint
// the same. Needs common.glsl (u_camera_pos).

uniform vec3 u_interior;    // linear colour of the mouth interior
uniform vec3 u_caruncle;    // linear colour of the caruncle
uniform vec3 u_eye_right;   // eye centres (far away for a mesh without eyes)
uniform vec3 u_eye_left;

float ray_distance(vec3 centre, vec3 dir) {
    return length(cross(centre - u_camera_pos, dir));
}

// facing: |n.v| of the inner wall, darker where it is seen at a grazing angle
vec3 inside_colour(vec3 position, float facing) {
    vec3 dir = normalize(position - u_camera_pos);
    float d = min(ray_distance(u_eye_right, dir), ray_distance(u_eye_left, dir));
    float eye = 1.0 - smoothstep(1.9, 2.5, d);
    vec3 mouth = u_interior * (0.5 + 0.5 * facing);
    vec3 caruncle = u_caruncle * (0.6 + 0.4 * facing);
    return mix(mouth, caruncle, eye);
}
