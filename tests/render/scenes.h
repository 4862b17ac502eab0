// The scenes of the renderer's tests. The golden images (tests/render/golden) are of scenes
// built by hand from scene.h parts, to cover what the renderer must draw (stacks, turned
// blocks, open and closed lids, the gripper); the rest of the tests draw the desk world's own
// scene, as the renderer's benchmark does. Metres, z up, the table top at z = 0.
#pragma once

#include <cmath>
#include <string>
#include <utility>

#include "engine/world/desk/builtins.h"
#include "engine/world/desk/desk_scene.h"
#include "engine/world/scene.h"

namespace rulelab::render::testing {

inline constexpr float kBlock = 0.06f;       // block side
inline constexpr float kBallRadius = 0.03f;
inline constexpr float kBoxSide = 0.16f;     // outer width and depth
inline constexpr float kBoxHeight = 0.10f;   // without the lid
inline constexpr float kBoxWall = 0.01f;
inline constexpr Rgb kTableColour{0.62f, 0.52f, 0.42f};
inline constexpr Rgb kGripperColour{0.30f, 0.30f, 0.33f};

inline ScenePart Cuboid(ObjectId object, std::string role, Vec3 size, Vec3 centre, Rgb colour,
                        Quat rotation = {1, 0, 0, 0}) {
  ScenePart p;
  p.object = object;
  p.shape = PartShape::kCuboid;
  p.size = size;
  p.position = centre;
  p.rotation = rotation;
  p.colour = colour;
  p.role = std::move(role);
  return p;
}

// A rotation of `degrees` about the axis (x, y, z), which must be of unit length.
inline Quat AxisAngle(float x, float y, float z, float degrees) {
  const float h = 0.5f * degrees * 3.14159265f / 180.0f;
  return {std::cos(h), x * std::sin(h), y * std::sin(h), z * std::sin(h)};
}

// A 1.2 m x 0.8 m table whose top surface is at z = 0, on four 0.7 m legs.
inline void AddTable(Scene& s, ObjectId id) {
  s.parts.push_back(Cuboid(id, "table", {1.2f, 0.8f, 0.04f}, {0, 0, -0.02f}, kTableColour));
  for (float x : {-0.55f, 0.55f})
    for (float y : {-0.35f, 0.35f})
      s.parts.push_back(Cuboid(id, "table", {0.05f, 0.05f, 0.7f}, {x, y, -0.39f}, kTableColour));
  s.objects.push_back({id, "table", {0, 0, 0}});
  s.focus = {0, 0, 0};
  s.extent = 0.75f;
}

// A block whose bottom face is at height `bottom`, turned by `yaw_deg` about z.
inline void AddBlock(Scene& s, ObjectId id, float x, float y, float bottom, Rgb colour, float yaw_deg = 0) {
  s.parts.push_back(Cuboid(id, "block", {kBlock, kBlock, kBlock}, {x, y, bottom + 0.5f * kBlock}, colour,
                           AxisAngle(0, 0, 1, yaw_deg)));
  s.objects.push_back({id, "block", {x, y, bottom + kBlock}});
}

inline void AddBall(Scene& s, ObjectId id, float x, float y, float bottom, Rgb colour) {
  ScenePart p;
  p.object = id;
  p.shape = PartShape::kSphere;
  p.size = {kBallRadius, 0, 0};
  p.position = {x, y, bottom + kBallRadius};
  p.colour = colour;
  p.role = "ball";
  s.parts.push_back(p);
  s.objects.push_back({id, "ball", {x, y, bottom + 2 * kBallRadius}});
}

// A box standing on the table: a bottom, four walls and a lid hinged along its back (+y) top
// edge. lid_deg = 0 is closed; positive angles swing the front of the lid up and back.
inline void AddBox(Scene& s, ObjectId id, float x, float y, Rgb colour, float lid_deg) {
  const float h = kBoxSide / 2;
  const float w = kBoxWall;
  s.parts.push_back(Cuboid(id, "box", {kBoxSide, kBoxSide, w}, {x, y, w / 2}, colour));
  s.parts.push_back(Cuboid(id, "box", {kBoxSide, w, kBoxHeight - w}, {x, y - h + w / 2, (kBoxHeight + w) / 2}, colour));
  s.parts.push_back(Cuboid(id, "box", {kBoxSide, w, kBoxHeight - w}, {x, y + h - w / 2, (kBoxHeight + w) / 2}, colour));
  s.parts.push_back(Cuboid(id, "box", {w, kBoxSide - 2 * w, kBoxHeight - w}, {x - h + w / 2, y, (kBoxHeight + w) / 2}, colour));
  s.parts.push_back(Cuboid(id, "box", {w, kBoxSide - 2 * w, kBoxHeight - w}, {x + h - w / 2, y, (kBoxHeight + w) / 2}, colour));
  // The lid's centre relative to the hinge, rotated about the x axis.
  const float a = -lid_deg * 3.14159265f / 180.0f;
  const float cy = -h, cz = w / 2;
  const Vec3 centre{x, y + h + cy * std::cos(a) - cz * std::sin(a), kBoxHeight + cy * std::sin(a) + cz * std::cos(a)};
  // A lid a little lighter than its box, so that a closed box shows where it opens.
  const Rgb lid{colour[0] + 0.3f * (1 - colour[0]), colour[1] + 0.3f * (1 - colour[1]),
                colour[2] + 0.3f * (1 - colour[2])};
  s.parts.push_back(Cuboid(id, "lid", {kBoxSide, kBoxSide, w}, centre, lid, AxisAngle(1, 0, 0, -lid_deg)));
  s.objects.push_back({id, "box", {x, y, lid_deg == 0 ? kBoxHeight + w : kBoxHeight}});
}

// The gripper with its fingers' tips at height `tip_z` around (x, y), `gap` apart.
inline void AddGripper(Scene& s, float x, float y, float tip_z, float gap) {
  const float finger = 0.07f;
  s.parts.push_back(Cuboid(-1, "gripper", {0.03f, 0.03f, 0.30f}, {x, y, tip_z + finger + 0.02f + 0.15f}, kGripperColour));
  s.parts.push_back(Cuboid(-1, "gripper", {gap + 0.04f, 0.05f, 0.02f}, {x, y, tip_z + finger + 0.01f}, kGripperColour));
  for (float side : {-1.0f, 1.0f})
    s.parts.push_back(Cuboid(-1, "gripper", {0.01f, 0.04f, finger}, {x + side * (gap / 2 + 0.005f), y, tip_z + finger / 2},
                             kGripperColour));
}

// Golden scene 1: a three-block tower, a ball and a lone block on the table.
inline Scene TowerScene() {
  Scene s;
  AddTable(s, 60);
  AddBlock(s, 61, -0.10f, 0.05f, 0.0f, PaletteColour(0));
  AddBlock(s, 62, -0.10f, 0.05f, kBlock, PaletteColour(1), 8);
  AddBlock(s, 63, -0.095f, 0.048f, 2 * kBlock, PaletteColour(2), -5);
  AddBall(s, 64, 0.12f, -0.05f, 0.0f, PaletteColour(3));
  AddBlock(s, 65, 0.20f, 0.15f, 0.0f, PaletteColour(4), 20);
  return s;
}

// Golden scene 2: an open box with a block inside and its lid swung up past vertical, and a
// closed box with a block inside it and a ball on its lid.
inline Scene BoxesScene() {
  Scene s;
  AddTable(s, 60);
  AddBox(s, 70, -0.15f, 0.0f, PaletteColour(4), 110);
  AddBlock(s, 71, -0.15f, 0.0f, kBoxWall, PaletteColour(5), 15);
  AddBox(s, 72, 0.15f, 0.0f, PaletteColour(6), 0);
  AddBlock(s, 73, 0.15f, 0.0f, kBoxWall, PaletteColour(0));
  AddBall(s, 74, 0.15f, 0.0f, kBoxHeight + kBoxWall, PaletteColour(3));
  return s;
}

// Golden scene 3: the gripper holding a block above the table, over another block.
inline Scene GripperScene() {
  Scene s;
  AddTable(s, 60);
  AddBlock(s, 80, 0.0f, 0.0f, 0.0f, PaletteColour(2));
  AddBlock(s, 81, 0.0f, 0.0f, 0.20f, PaletteColour(5));
  AddGripper(s, 0.0f, 0.0f, 0.20f + 0.005f, kBlock);
  AddBall(s, 82, -0.25f, 0.1f, 0.0f, PaletteColour(1));
  return s;
}

// The desk world's own scene (engine/world/desk/desk_scene.h) of the thesis scenario as it
// starts: what a new session shows, and what the renderer's benchmark draws.
inline Scene ThesisScene() {
  const desk::ScenarioDescription d = *desk::FindBuiltinScenario("thesis");
  return desk::BuildScene(d, desk::InitialConfiguration(d));
}

}  // namespace rulelab::render::testing
