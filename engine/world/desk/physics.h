// The Bullet side of the desk world (internal to engine/world/desk/): one Bullet world built
// from a DeskConfiguration, stepped, read back and destroyed within one action.
//
// Settings after STACK.md's measurements: the world is scaled x10 internally (decimetres), so
// centimetre cubes do not jitter; cuboids are convex hulls with a 1 mm margin; convex pairs get
// several contact points per step (Bullet's polyhedral clipping misreads hull margins: it finds
// no contact for a 4 cm cube resting on the table); 50 solver iterations; a fixed 240 Hz step;
// Bullet's default single-threaded solver. Nothing is random here: the same description and
// configuration give the same steps, bit for bit.
//
// Bodies: the table (static, with legs) and the floor (static); boxes (static: the robot does
// not move them) with their lids (kinematic, turned by the gripper); every object that is not
// out (dynamic; the held one kinematic, so it follows the gripper exactly). Objects that are out
// (their centre below the table top) have fallen off the stage for good and are left out of the
// simulation: their pose is frozen where they landed.
#pragma once

#include <memory>
#include <vector>

#include "engine/world/desk/configuration.h"

class btDiscreteDynamicsWorld;
class btRigidBody;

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
  // REQUIRES: ValidateScenario(d).ok() and c a configuration of d.
  PhysicsScene(const ScenarioDescription& d, const DeskConfiguration& c);
  ~PhysicsScene();
  PhysicsScene(const PhysicsScene&) = delete;
  PhysicsScene& operator=(const PhysicsScene&) = delete;

  // Kinematic motions take effect over the next Step: Bullet infers the body's velocity from
  // the move, so what rests on it is carried (or shed) as by a real motion.
  // REQUIRES: c.held >= 0 (MoveHeld), object `box` a box (MoveLid).
  void MoveHeld(const Pose& pose);
  void MoveLid(int box, double angle);
  // The held object becomes dynamic, at rest where it is.
  void Release();
  // Knocks object i sideways: a velocity change of `velocity` (m/s) at its centre.
  void Push(int i, const Vec3d& velocity);

  void Step();
  double time() const { return static_cast<double>(steps_) * kTimeStep; }
  // True when every simulated dynamic object is slower than 1 cm/s and 0.1 rad/s. Objects that
  // are already out are not waited for.
  bool AtRest() const;

  // Writes the poses of the simulated dynamic objects into c. What moves kinematically (the held
  // object, the lids) is where the caller commanded it, so the caller keeps those: reading them
  // back would only round them to Bullet's floats, and the motion would then depend on when it
  // was read.
  void ReadBack(DeskConfiguration& c) const;
  // Runs collision detection and returns every pair in which `upper` rests on `lower`: they
  // touch (a contact point closer than `tolerance` metres) with a contact normal within 45
  // degrees of vertical, `upper` on the upper side.
  std::vector<Support> Supports(double tolerance);

 private:
  struct Body;
  btRigidBody* AddBody(Body& body);

  const ScenarioDescription& d_;
  struct Bullet;
  std::unique_ptr<Bullet> bt_;
  std::vector<std::unique_ptr<Body>> bodies_;
  std::vector<Body*> object_body_;  // per object index; null when out
  std::vector<Body*> lid_body_;     // per object index; null when not a box
  std::vector<Pose> box_pose_;      // per object index; where each box stands
  int held_ = -1;
  long steps_ = 0;
};

}  // namespace rulelab::desk
