// The shadow pass (src/raster/shadow_map.h): world position -> a view's (x, y, d, w), d the
// depth along the view's axis. Clip z puts the near plane at w = u_near for perspective views
// (z = w - 2 near: -w there, below w everywhere beyond, so no far plane) and clips nothing
// for orthographic ones; the fragment stage writes d, interpolated perspective-correctly.
layout(location = 0) in vec3 a_position;

uniform mat4 u_map_from_world;
uniform mat4 u_world_from_object;
uniform bool u_perspective;
uniform float u_near;

out float v_depth;

void main() {
    vec4 c = u_map_from_world * (u_world_from_object * vec4(a_position, 1.0));
    v_depth = c.z;
    gl_Position = vec4(c.x, c.y, u_perspective ? c.w - 2.0 * u_near : 0.0, c.w);
}
