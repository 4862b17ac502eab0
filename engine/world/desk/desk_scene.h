// The plain-data scene of a desk configuration (engine/world/scene.h), for the renderer: no GL.
//
// Parts: the floor; the table top and its four legs; every block (cuboid) and ball (sphere);
// every box as five cuboids (floor and walls, role "box") plus its lid (role "lid") at its
// angle; the gripper as a palm and two fingers (role "gripper"), open as wide as what it holds
// and around it.
// One label anchor per relational object, just above its top (the table's at the middle of its
// front edge). Blocks and balls take the palette colour of their index in the description.
#pragma once

#include "engine/world/desk/configuration.h"
#include "engine/world/scene.h"

namespace rulelab::desk {

Scene BuildScene(const ScenarioDescription& d, const DeskConfiguration& c);

}  // namespace rulelab::desk
