// The shadow pass: the depth along the view's axis, kept where smallest by GL_MIN blending.
in float v_depth;
out vec4 o_depth;

void main() { o_depth = vec4(v_depth, 0.0, 0.0, 1.0); }
