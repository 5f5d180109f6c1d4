#version 330 core
// A soft round sprite: opaque in the middle, fading to transparent over the rim.

in vec4 v_colour;
in float v_softness;

out vec4 frag_colour;

void main() {
    vec2 p = gl_PointCoord * 2.0 - 1.0;
    float r2 = dot(p, p);
    if (r2 > 1.0) {
        discard;
    }
    float r = sqrt(r2);
    float rim = 1.0 - smoothstep(1.0 - max(v_softness, 0.001), 1.0, r);
    frag_colour = vec4(v_colour.rgb, v_colour.a * rim);
}
