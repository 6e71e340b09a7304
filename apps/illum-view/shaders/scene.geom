// Flat shading with illum's `face` rule (src/raster/pipeline.h, face_point): one evaluation
// per triangle, at the centroid of its world-space corners, with the face normal
// cross(p1 - p0, p2 - p0) normalised (counter-clockwise front; zero when degenerate). With
// SHADOWS each light's terms apart, the face normal and the corners' world positions, for the
// fragment's shadow lookup.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in vec3 vg_position[];
in vec2 vg_uv[];

#if SHADOWS
flat out vec3 v_front_terms[TERMS];
flat out vec3 v_back_terms[TERMS];
flat out vec3 v_face_normal;
out vec3 v_position;
#else
flat out vec3 v_front_primary;
flat out vec3 v_front_secondary;
flat out vec3 v_back_primary;
flat out vec3 v_back_secondary;
#endif
out vec2 v_uv;

void main() {
    vec3 p0 = vg_position[0], p1 = vg_position[1], p2 = vg_position[2];
    vec3 c = cross(p1 - p0, p2 - p0);
    float len = length(c);
    vec3 n = len > 0.0 ? c / len : vec3(0.0);
    vec3 mid = (p0 + p1 + p2) / 3.0;
#if SHADOWS
    vec3 front[TERMS], back[TERMS];
    lit_apart(mid, n, u_front, front);
    if (TWO_SIDED) lit_apart(mid, -n, u_back, back);
#else
    vec3 fp, fs, bp, bs;
    lit(mid, n, u_front, fp, fs);
    if (TWO_SIDED) {
        lit(mid, -n, u_back, bp, bs);
    } else {
        bp = fp;
        bs = fs;
    }
#endif
    // The corners in their order, so the facing (and gl_FrontFacing) is the triangle's.
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
#if SHADOWS
        v_front_terms = front;
        if (TWO_SIDED) v_back_terms = back;
        v_face_normal = n;
        v_position = vg_position[i];
#else
        v_front_primary = fp;
        v_front_secondary = fs;
        v_back_primary = bp;
        v_back_secondary = bs;
#endif
        v_uv = vg_uv[i];
        EmitVertex();
    }
    EndPrimitive();
}
