#include "render/shaders.h"

namespace rulelab::render::shaders {

// The fragment shader below writes the kinds as the literals 0, 1 and 2.
static_assert(kKindCuboid == 0 && kKindSphere == 1 && kKindGround == 2);

#define RULELAB_INSTANCE_INPUTS                                      \
  "layout(location = 0) in vec3 a_position;\n"                       \
  "layout(location = 1) in vec3 a_normal;\n"                         \
  "layout(location = 2) in vec3 i_centre;\n"                         \
  "layout(location = 3) in vec4 i_rotation;\n"                       \
  "layout(location = 4) in vec3 i_size;\n"                           \
  "layout(location = 5) in vec4 i_colour_kind;\n"                    \
  "vec3 Rotate(vec4 q, vec3 v) {\n"                                  \
  "  return v + 2.0 * cross(q.xyz, cross(q.xyz, v) + q.w * v);\n"    \
  "}\n"

const char* const kShadowVertex =
    "#version 330 core\n" RULELAB_INSTANCE_INPUTS R"(
uniform mat4 u_light_view_projection;
void main() {
  gl_Position = u_light_view_projection * vec4(i_centre + Rotate(i_rotation, a_position * i_size), 1.0);
}
)";

const char* const kShadowFragment = R"(#version 330 core
void main() {}
)";

const char* const kMainVertex =
    "#version 330 core\n" RULELAB_INSTANCE_INPUTS R"(
uniform mat4 u_view_projection;
uniform mat4 u_light_view_projection;
// Moves the shadow lookup off the surface along its normal, against self-shadowing "acne".
uniform float u_normal_offset;

out vec3 v_world;
out vec3 v_normal;
out vec3 v_local;          // position in the part's frame, metres
out vec3 v_shadow;         // position in the shadow map: xy texture coordinates, z depth
flat out vec3 v_half_size;
flat out vec3 v_albedo;    // linear
flat out int v_kind;

void main() {
  v_local = a_position * i_size;
  v_world = i_centre + Rotate(i_rotation, v_local);
  // The meshes are axis-aligned boxes and spheres, so scaling never bends a normal.
  v_normal = Rotate(i_rotation, a_normal);
  v_half_size = 0.5 * i_size;
  v_albedo = pow(i_colour_kind.rgb, vec3(2.2));
  v_kind = int(i_colour_kind.a + 0.5);
  vec4 s = u_light_view_projection * vec4(v_world + u_normal_offset * v_normal, 1.0);
  v_shadow = s.xyz * 0.5 + 0.5;  // orthographic: w is 1
  gl_Position = u_view_projection * vec4(v_world, 1.0);
}
)";

const char* const kMainFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec3 v_local;
in vec3 v_shadow;
flat in vec3 v_half_size;
flat in vec3 v_albedo;
flat in int v_kind;

uniform sampler2DShadow u_shadow_map;
uniform vec3 u_to_sun;          // unit vector towards the sun
uniform vec3 u_eye;
uniform vec3 u_background;      // sRGB

out vec4 o_colour;

// Linear light. On an upward face the sun's diffuse (the sun is ~55 degrees up) plus the sky's
// ambient comes to 1.00, so the top of a block shows its colour as given; faces in shadow keep
// the ambient third or so, side faces fall in between.
const vec3 kSun = vec3(1.00, 0.97, 0.92) * 0.78;
const vec3 kSky = vec3(0.36, 0.38, 0.42);
const vec3 kBounce = vec3(0.17, 0.16, 0.15);

// Percentage-closer filtering by the sampler: a shadow lookup with linear filtering blends the
// comparisons of four texels. With about one texel per pixel that already gives antialiased
// shadow edges; four offset lookups looked the same and made a 1280x720 frame 14 % slower.
float SunVisibility() { return texture(u_shadow_map, v_shadow); }

// 1 inside a face, falling to 0.55 over the last pixel or two before a cuboid's edge. The
// distance to the nearest edge is the second smallest distance to the three slab boundaries
// (the smallest is ~0: the face the fragment lies on); fwidth makes the line pixel-wide at any
// distance.
float EdgeShade() {
  vec3 d = v_half_size - abs(v_local);
  float e = d.x + d.y + d.z - min(d.x, min(d.y, d.z)) - max(d.x, max(d.y, d.z));
  float w = max(fwidth(e), 1e-6);
  return mix(0.55, 1.0, smoothstep(0.4 * w, 1.6 * w, e));
}

void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  float n_dot_l = max(dot(n, u_to_sun), 0.0);
  float sun = n_dot_l > 0.0 ? SunVisibility() : 0.0;
  vec3 ambient = mix(kBounce, kSky, 0.5 + 0.5 * n.z);
  vec3 colour = v_albedo * (ambient + kSun * (n_dot_l * sun));
  if (v_kind != 2) {
    vec3 h = normalize(u_to_sun + v);
    colour += kSun * (0.22 * sun * pow(max(dot(n, h), 0.0), 48.0));
  }
  if (v_kind == 0) colour *= EdgeShade();
  if (v_kind == 1) colour *= 1.0 - 0.3 * pow(1.0 - max(dot(n, v), 0.0), 3.0);
  vec3 srgb = pow(clamp(colour, 0.0, 1.0), vec3(1.0 / 2.2));
  if (v_kind == 2) {
    // Ground fades into the background towards its own edges (from 45 % to 95 % of the way out
    // from its centre), so that no edge of a finite floor shows against the sky.
    vec2 out_there = abs(v_local.xy) / v_half_size.xy;
    srgb = mix(srgb, u_background, smoothstep(0.45, 0.95, max(out_there.x, out_there.y)));
  }
  o_colour = vec4(srgb, 1.0);
}
)";

#undef RULELAB_INSTANCE_INPUTS

}  // namespace rulelab::render::shaders
