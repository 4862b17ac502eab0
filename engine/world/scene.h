// The plain-data scene of a world: what there is to draw, with no GL (MuJoCo's mjvScene).
//
// A world builds a Scene from its physics; render/ draws it. Everything is in metres, in a
// right-handed frame with z up; the table top is at z = 0 unless the world says otherwise.
// A scene is a list of primitive parts (cuboids and spheres), each belonging to a relational
// object (or to none: the floor, the gripper), plus one label anchor per object so that a
// picture can be annotated with the same ids the rules use.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/logic/vocabulary.h"

namespace rulelab {

using Vec3 = std::array<float, 3>;
using Quat = std::array<float, 4>;  // (w, x, y, z), unit length
using Rgb = std::array<float, 3>;   // display (sRGB) values, each in [0, 1] (render/renderer.h)

enum class PartShape : uint8_t { kCuboid, kSphere };

struct ScenePart {
  ObjectId object = -1;        // the relational object it belongs to; -1 for none
  PartShape shape = PartShape::kCuboid;
  Vec3 size{};                 // cuboid: full extents along its local axes; sphere: {radius, -, -}
  Vec3 position{};             // centre
  Quat rotation{1, 0, 0, 0};
  Rgb colour{0.5f, 0.5f, 0.5f};
  std::string role;            // "table", "block", "ball", "box", "lid", "gripper", "floor"
};

struct SceneObject {
  ObjectId id = 0;
  std::string kind;            // "table", "block", "ball", "box"
  Vec3 anchor{};               // where its label goes: the top of the object
};

struct Scene {
  std::vector<ScenePart> parts;
  std::vector<SceneObject> objects;
  Vec3 focus{0, 0, 0};         // a sensible camera target (the middle of the table top)
  float extent = 1.0f;         // the radius of the interesting region, for camera distance
};

// A colour-blind-safe palette (Okabe & Ito 2008) for object colours, by index.
inline Rgb PaletteColour(size_t i) {
  static constexpr Rgb kPalette[] = {
      {0.902f, 0.624f, 0.000f},  // orange
      {0.337f, 0.706f, 0.914f},  // sky blue
      {0.000f, 0.620f, 0.451f},  // bluish green
      {0.941f, 0.894f, 0.259f},  // yellow
      {0.000f, 0.447f, 0.698f},  // blue
      {0.835f, 0.369f, 0.000f},  // vermillion
      {0.800f, 0.475f, 0.655f},  // reddish purple
  };
  return kPalette[i % (sizeof kPalette / sizeof kPalette[0])];
}

}  // namespace rulelab
