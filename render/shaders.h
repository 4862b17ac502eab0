// GLSL sources of the renderer's two passes. Internal to render/.
//
// Both passes draw instanced unit meshes (a cube of side 1, a sphere of diameter 1) with one
// instance per scene part. Per-instance attributes, in this order in the instance buffer:
//   location 2: centre (vec3), 3: rotation (vec4, unit quaternion stored x, y, z, w),
//   4: size (vec3, full extents), 5: colour and kind (vec4: sRGB colour, kind as a float).
#pragma once

namespace rulelab::render::shaders {

// Values of the kind attribute: what the fragment shader adds to plain lighting.
inline constexpr int kKindCuboid = 0;  // darkened edges
inline constexpr int kKindSphere = 1;  // darkened rim
inline constexpr int kKindGround = 2;  // no specular, fades into the background towards its edges

// Shadow pass: depth only, from the sun.
extern const char* const kShadowVertex;
extern const char* const kShadowFragment;

// Main pass: lit, shadowed, gamma-correct shading.
extern const char* const kMainVertex;
extern const char* const kMainFragment;

}  // namespace rulelab::render::shaders
