#include "engine/world/desk/physics.h"

#include <btBulletDynamicsCommon.h>

#include <cmath>

namespace rulelab::desk {

namespace {

// The Bullet world of one action (see PhysicsScene).
class BulletScene final : public PhysicsScene {
 public:
  BulletScene(const ScenarioDescription& d, const DeskConfiguration& c);
  ~BulletScene() override;

  void MoveHeld(const Pose& pose) override;
  void MoveLid(int box, double angle) override;
  void Release() override;
  void Push(int i, const Vec3d& velocity) override;
  void Step() override;
  double time() const override { return static_cast<double>(steps_) * kTimeStep; }
  bool AtRest() const override;
  void ReadBack(DeskConfiguration& c) const override;
  std::vector<Support> Supports(double tolerance) override;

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

constexpr btScalar kMargin = 0.01f;               // 1 mm, in simulation units
constexpr double kDensity = 600;                  // kg/m^3, a light wood
constexpr btScalar kFriction = 0.8f;              // per body; Bullet multiplies the two
constexpr btScalar kBallRollingFriction = 0.01f;  // simulation units: balls roll a few cm, then stop
constexpr btScalar kRestLinear = 0.01f * kScale;  // 1 cm/s
constexpr btScalar kRestAngular = 0.1f;           // rad/s

btVector3 Sim(const Vec3d& v) {
  return btVector3(static_cast<btScalar>(v[0] * kScale), static_cast<btScalar>(v[1] * kScale),
                   static_cast<btScalar>(v[2] * kScale));
}

btTransform SimTransform(const Pose& p) {
  const btQuaternion q(static_cast<btScalar>(p.rotation[1]), static_cast<btScalar>(p.rotation[2]),
                       static_cast<btScalar>(p.rotation[3]), static_cast<btScalar>(p.rotation[0]));
  return btTransform(q, Sim(p.position));
}

Pose FromSim(const btTransform& t) {
  const btVector3& o = t.getOrigin();
  const btQuaternion q = t.getRotation();
  return {{o.x() / kScale, o.y() / kScale, o.z() / kScale}, {q.w(), q.x(), q.y(), q.z()}};
}

// A body of mass 0 is static; a kinematic one must not be, or Bullet never reads its motion
// state and it stays where it was built.
void MakeKinematic(btRigidBody& body) {
  body.setCollisionFlags((body.getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT) |
                         btCollisionObject::CF_KINEMATIC_OBJECT);
}

// Every cuboid, static or not, is a convex hull shrunk by the margin, so that hull plus margin
// is the cuboid. (Bullet's btBoxShape would do for the static parts, but its sphere-box contacts
// appear only once a ball sinks in: a ball resting exactly on the table would not touch it.)
std::unique_ptr<btConvexHullShape> Cuboid(const btVector3& half) {
  auto hull = std::make_unique<btConvexHullShape>();
  const btVector3 h = half - btVector3(kMargin, kMargin, kMargin);
  for (int corner = 0; corner < 8; ++corner) {
    hull->addPoint(btVector3(corner & 1 ? h.x() : -h.x(), corner & 2 ? h.y() : -h.y(), corner & 4 ? h.z() : -h.z()),
                   false);
  }
  hull->recalcLocalAabb();
  hull->setMargin(kMargin);
  return hull;
}

// Convex pairs get several contact points from their first step (perturbed GJK), as a resting
// body in a freshly built world needs: with one point a cube rocks until its manifold fills up.
struct MultipointConfiguration : btDefaultCollisionConfiguration {
  MultipointConfiguration() { setConvexConvexMultipointIterations(3, 3); }
};

}  // namespace

struct BulletScene::Bullet {
  MultipointConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
};

struct BulletScene::Body {
  int index = 0;                                          // object index, kTableBody or kFloorBody
  bool lid = false;                                       // the lid of box `index`
  double mass = 0;                                        // kg; 0 for static and kinematic bodies
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // the last is the body's shape
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> rigid;
};

btRigidBody* BulletScene::AddBody(Body& body) {
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(body.mass), body.motion.get(),
                                                body.shapes.back().get());
  if (body.mass > 0) body.shapes.back()->calculateLocalInertia(info.m_mass, info.m_localInertia);
  info.m_friction = kFriction;
  info.m_restitution = 0;
  info.m_angularDamping = 0.05f;
  body.rigid = std::make_unique<btRigidBody>(info);
  body.rigid->setUserIndex(body.index);
  body.rigid->setActivationState(DISABLE_DEACTIVATION);
  return body.rigid.get();
}

BulletScene::BulletScene(const ScenarioDescription& d, const DeskConfiguration& c)
    : d_(d), bt_(std::make_unique<Bullet>()) {
  btDiscreteDynamicsWorld& world = bt_->world;
  world.setGravity(btVector3(0, 0, static_cast<btScalar>(-9.81 * kScale)));
  world.getSolverInfo().m_numIterations = 50;
  const double s = kScale;
  auto box_shape = [&](const Vec3d& half) { return Cuboid(Sim(half)); };
  auto static_body = [&](std::unique_ptr<Body> body, const btTransform& at) {
    body->motion = std::make_unique<btDefaultMotionState>(at);
    world.addRigidBody(AddBody(*body));
    bodies_.push_back(std::move(body));
  };

  // The table: a top slab on four legs, down to the floor.
  {
    auto table = std::make_unique<Body>();
    table->index = kTableBody;
    auto compound = std::make_unique<btCompoundShape>();
    const double w = d.table.width, dp = d.table.depth, leg = (kTableHeight - kTableThickness) / 2;
    table->shapes.push_back(box_shape({w / 2, dp / 2, kTableThickness / 2}));
    compound->addChildShape(btTransform(btQuaternion::getIdentity(), Sim({0, 0, -kTableThickness / 2})),
                            table->shapes.back().get());
    for (int corner = 0; corner < 4; ++corner) {
      table->shapes.push_back(box_shape({0.02, 0.02, leg}));
      const Vec3d at{(corner & 1 ? 1 : -1) * (w / 2 - 0.04), (corner & 2 ? 1 : -1) * (dp / 2 - 0.04),
                     -kTableThickness - leg};
      compound->addChildShape(btTransform(btQuaternion::getIdentity(), Sim(at)), table->shapes.back().get());
    }
    table->shapes.push_back(std::move(compound));
    static_body(std::move(table), btTransform::getIdentity());
  }
  {
    auto floor = std::make_unique<Body>();
    floor->index = kFloorBody;
    floor->shapes.push_back(
        std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), static_cast<btScalar>(-kTableHeight * s)));
    static_body(std::move(floor), btTransform::getIdentity());
  }

  object_body_.assign(d.objects.size(), nullptr);
  lid_body_.assign(d.objects.size(), nullptr);
  box_pose_.assign(d.objects.size(), Pose{});
  for (size_t i = 0; i < d.objects.size(); ++i) {
    const DeskObject& o = d.objects[i];
    const ObjectConfiguration& oc = c.objects[i];
    const Vec3d half = HalfExtents(o);
    if (o.kind == ObjectKind::kBox) {
      // Floor and four walls, one static compound; the lid a kinematic body of its own.
      auto box = std::make_unique<Body>();
      box->index = static_cast<int>(i);
      auto compound = std::make_unique<btCompoundShape>();
      const double w2 = half[0], h2 = half[2], t2 = kBoxWall / 2;
      const Vec3d parts[5][2] = {{{w2, w2, t2}, {0, 0, -h2 + t2}},
                                 {{w2, t2, h2}, {0, -w2 + t2, 0}},
                                 {{w2, t2, h2}, {0, w2 - t2, 0}},
                                 {{t2, w2 - 2 * t2, h2}, {-w2 + t2, 0, 0}},
                                 {{t2, w2 - 2 * t2, h2}, {w2 - t2, 0, 0}}};
      for (const auto& part : parts) {
        box->shapes.push_back(box_shape(part[0]));
        compound->addChildShape(btTransform(btQuaternion::getIdentity(), Sim(part[1])), box->shapes.back().get());
      }
      box->shapes.push_back(std::move(compound));
      object_body_[i] = box.get();
      box_pose_[i] = oc.pose;
      static_body(std::move(box), SimTransform(oc.pose));

      auto lid = std::make_unique<Body>();
      lid->index = static_cast<int>(i);
      lid->lid = true;
      lid->shapes.push_back(box_shape({w2, w2, kLidThickness / 2}));
      lid->motion = std::make_unique<btDefaultMotionState>(SimTransform(LidPose(o, oc.pose, oc.lid_angle)));
      btRigidBody* rigid = AddBody(*lid);
      MakeKinematic(*rigid);
      world.addRigidBody(rigid);
      lid_body_[i] = lid.get();
      bodies_.push_back(std::move(lid));
      continue;
    }
    if (IsOut(oc.pose)) continue;
    auto body = std::make_unique<Body>();
    body->index = static_cast<int>(i);
    const double edge = ObjectEdge(o.size);
    if (o.kind == ObjectKind::kBall) {
      body->shapes.push_back(std::make_unique<btSphereShape>(static_cast<btScalar>(edge / 2 * s)));
      body->mass = kDensity * M_PI / 6 * edge * edge * edge;
    } else {
      const btScalar h = static_cast<btScalar>(edge / 2 * s);
      body->shapes.push_back(Cuboid(btVector3(h, h, h)));
      body->mass = kDensity * edge * edge * edge;
    }
    const bool held = c.held == static_cast<int>(i);
    const double mass = body->mass;
    if (held) body->mass = 0;
    body->motion = std::make_unique<btDefaultMotionState>(SimTransform(oc.pose));
    btRigidBody* rigid = AddBody(*body);
    if (o.kind == ObjectKind::kBall) {
      rigid->setRollingFriction(kBallRollingFriction);
      rigid->setSpinningFriction(kBallRollingFriction);
    }
    if (held) {
      MakeKinematic(*rigid);
      body->mass = mass;  // kept for Release
    }
    world.addRigidBody(rigid);
    object_body_[i] = body.get();
    bodies_.push_back(std::move(body));
  }
  held_ = c.held;
}

BulletScene::~BulletScene() {
  // The world releases the bodies' broadphase proxies, so it goes first, while they live.
  bt_.reset();
  bodies_.clear();
}

void BulletScene::MoveHeld(const Pose& pose) {
  object_body_[static_cast<size_t>(held_)]->motion->setWorldTransform(SimTransform(pose));
}

void BulletScene::MoveLid(int box, double angle) {
  const size_t i = static_cast<size_t>(box);
  lid_body_[i]->motion->setWorldTransform(SimTransform(LidPose(d_.objects[i], box_pose_[i], angle)));
}

void BulletScene::Release() {
  Body& body = *object_body_[static_cast<size_t>(held_)];
  btRigidBody& rigid = *body.rigid;
  // A kinematic body sits in the static broadphase group; re-adding it as dynamic moves it to
  // the default group, so that it collides with the table and the boxes.
  bt_->world.removeRigidBody(&rigid);
  rigid.setCollisionFlags(rigid.getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
  btVector3 inertia;
  body.shapes.back()->calculateLocalInertia(static_cast<btScalar>(body.mass), inertia);
  rigid.setMassProps(static_cast<btScalar>(body.mass), inertia);
  rigid.updateInertiaTensor();
  rigid.setLinearVelocity(btVector3(0, 0, 0));
  rigid.setAngularVelocity(btVector3(0, 0, 0));
  bt_->world.addRigidBody(&rigid);
  held_ = -1;
}

void BulletScene::Push(int i, const Vec3d& velocity) {
  btRigidBody& rigid = *object_body_[static_cast<size_t>(i)]->rigid;
  rigid.setLinearVelocity(rigid.getLinearVelocity() + Sim(velocity));
}

void BulletScene::Step() {
  bt_->world.stepSimulation(static_cast<btScalar>(kTimeStep), 0, static_cast<btScalar>(kTimeStep));
  ++steps_;
}

bool BulletScene::AtRest() const {
  for (const Body* body : object_body_) {
    if (body == nullptr || body->rigid->isStaticOrKinematicObject()) continue;
    const btRigidBody& r = *body->rigid;
    if (r.getWorldTransform().getOrigin().z() < 0) continue;
    if (r.getLinearVelocity().length2() > kRestLinear * kRestLinear ||
        r.getAngularVelocity().length2() > kRestAngular * kRestAngular) {
      return false;
    }
  }
  return true;
}

void BulletScene::ReadBack(DeskConfiguration& c) const {
  for (size_t i = 0; i < object_body_.size(); ++i) {
    const Body* body = object_body_[i];
    if (body == nullptr || body->rigid->isStaticOrKinematicObject()) continue;
    c.objects[i].pose = FromSim(body->rigid->getWorldTransform());
  }
}

std::vector<Support> BulletScene::Supports(double tolerance) {
  btDiscreteDynamicsWorld& world = bt_->world;
  world.performDiscreteCollisionDetection();
  std::vector<Support> out;
  const btScalar tol = static_cast<btScalar>(tolerance * kScale);
  const btScalar vertical = static_cast<btScalar>(std::cos(M_PI / 4));
  btDispatcher& dispatcher = *world.getDispatcher();
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold& manifold = *dispatcher.getManifoldByIndexInternal(m);
    const int a = manifold.getBody0()->getUserIndex(), b = manifold.getBody1()->getUserIndex();
    for (int k = 0; k < manifold.getNumContacts(); ++k) {
      const btManifoldPoint& p = manifold.getContactPoint(k);
      if (p.getDistance() > tol) continue;
      // The normal on body 1 points from body 1 towards body 0.
      const btScalar nz = p.m_normalWorldOnB.z();
      if (nz >= vertical && a >= 0) {
        out.push_back({a, b});
        break;
      }
      if (nz <= -vertical && b >= 0) {
        out.push_back({b, a});
        break;
      }
    }
  }
  return out;
}

}  // namespace rulelab::desk

// Exported from the physics module (which is built with hidden visibility) and found there by
// name; linked into a program, it is what LoadPhysics finds at once.
extern "C" __attribute__((visibility("default"))) rulelab::desk::PhysicsScene* rulelab_desk_physics_create(
    const rulelab::desk::ScenarioDescription* d, const rulelab::desk::DeskConfiguration* c) {
  return new rulelab::desk::BulletScene(*d, *c);
}
