// The Bullet side of the desk world (internal to engine/world/desk/): one Bullet world built
// from a DeskConfiguration, stepped, read back and destroyed within one action.
//
// Settings after measurements on this machine (docs/design.md §4.9): the world is scaled x10 internally (decimetres), so
// centimetre cubes do not jitter; cuboids are convex hulls with a 1 mm margin; convex pairs get
// several contact points per step (Bullet's polyhedral clipping misreads hull margins: it finds
// no contact for a 4 cm cube resting on the table); 50 solver iterations; a fixed 240 Hz step;
// Bullet's default single-threaded solver. Nothing is random here: the same description and
// configuration give the same steps, bit for bit.
//
// Where Bullet lives: PhysicsScene is an interface, and its one implementation (physics.cpp, the
// only file that includes Bullet) is either linked into the program (the target
// rulelab_desk_physics: the desk world's tests and benchmark) or loaded with dlopen from the
// physics module, librulelab_desk_physics.so next to the program (engine/core/module.h), by
// LoadPhysics. So the rulelab program and the server load Bullet only when a desk world is
// made, and `rulelab learn` and the other commands start without it.
//
// Bodies: the table (static, with legs) and the floor (static); boxes (static: the robot does
// not move them) with their lids (kinematic, turned by the gripper); every object that is not
// out (dynamic; the held one kinematic, so it follows the gripper exactly). Objects that are out
// (their centre below the table top) have fallen off the stage for good and are left out of the
// simulation: their pose is frozen where they landed.
#pragma once

#include <memory>
#include <vector>

#include "engine/core/module.h"
#include "engine/core/result.h"
#include "engine/world/desk/configuration.h"

namespace rulelab::desk {

inline constexpr double kScale = 10;            // simulation units per metre
inline constexpr double kTimeStep = 1.0 / 240;  // seconds per step
inline constexpr int kStepsPerSecond = 240;

// True when an object has fallen off: its centre is below the table top.
inline bool IsOut(const Pose& pose) { return pose.position[2] < 0; }

// Who touches whom, read from Bullet's contact manifolds.
inline constexpr int kTableBody = -1;
inline constexpr int kFloorBody = -2;
struct Support {
  int upper = 0;  // object index
  int lower = 0;  // object index (a lid counts as its box), kTableBody or kFloorBody
};

class PhysicsScene {
 public:
  // Builds the Bullet world of configuration `c` of `d`.
  // REQUIRES: ValidateScenario(d).ok(), c a configuration of d. Needs the implementation:
  // linked in, or loaded by LoadPhysics() before (without it, Create loads the module itself
  // and aborts the process when that fails).
  static std::unique_ptr<PhysicsScene> Create(const ScenarioDescription& d, const DeskConfiguration& c);

  virtual ~PhysicsScene() = default;
  PhysicsScene(const PhysicsScene&) = delete;
  PhysicsScene& operator=(const PhysicsScene&) = delete;

  // Kinematic motions take effect over the next Step: Bullet infers the body's velocity from
  // the move, so what rests on it is carried (or shed) as by a real motion.
  // REQUIRES: c.held >= 0 (MoveHeld), object `box` a box (MoveLid).
  virtual void MoveHeld(const Pose& pose) = 0;
  virtual void MoveLid(int box, double angle) = 0;
  // The held object becomes dynamic, at rest where it is.
  virtual void Release() = 0;
  // Knocks object i sideways: a velocity change of `velocity` (m/s) at its centre.
  virtual void Push(int i, const Vec3d& velocity) = 0;

  virtual void Step() = 0;
  // Simulated seconds since the world was built.
  virtual double time() const = 0;
  // True when every simulated dynamic object is slower than 1 cm/s and 0.1 rad/s. Objects that
  // are already out are not waited for.
  virtual bool AtRest() const = 0;

  // Writes the poses of the simulated dynamic objects into c. What moves kinematically (the held
  // object, the lids) is where the caller commanded it, so the caller keeps those: reading them
  // back would only round them to Bullet's floats, and the motion would then depend on when it
  // was read.
  virtual void ReadBack(DeskConfiguration& c) const = 0;
  // Runs collision detection and returns every pair in which `upper` rests on `lower`: they
  // touch (a contact point closer than `tolerance` metres) with a contact normal within 45
  // degrees of vertical, `upper` on the upper side.
  virtual std::vector<Support> Supports(double tolerance) = 0;

 protected:
  PhysicsScene() = default;
};

inline constexpr ModuleSpec kPhysicsModule{"desk physics", "librulelab_desk_physics.so", "RULELAB_DESK_PHYSICS_MODULE",
                                           "rulelab_desk_physics_module"};

// Makes PhysicsScene::Create work in this process: at once when the implementation is linked
// into the program, otherwise by opening the physics module (kPhysicsModule). Fails as
// ModuleEntryPoint fails: Io, naming the path and RULELAB_DESK_PHYSICS_MODULE, when the module
// is missing. Thread-safe; after the first success it only reads an atomic.
Status LoadPhysics();

}  // namespace rulelab::desk

// The implementation's factory (physics.cpp; with C linkage, so that the module's is found by
// name): a new Bullet world, owned by the caller. REQUIRES: as PhysicsScene::Create.
extern "C" rulelab::desk::PhysicsScene* rulelab_desk_physics_create(const rulelab::desk::ScenarioDescription* d,
                                                                    const rulelab::desk::DeskConfiguration* c);
