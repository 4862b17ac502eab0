#include "engine/world/desk/perception.h"

#include <algorithm>
#include <cmath>

#include "engine/world/desk/physics.h"

namespace rulelab::desk {

namespace {

Result<SymbolId> Need(const Vocabulary& v, const std::string& name, int arity, SymbolKind kind, bool function) {
  const auto id = v.Find(name);
  if (!id) return Error::InvalidArgument("the desk world needs the symbol '" + name + "'", "symbols");
  const Symbol& s = v.at(*id);
  if (s.arity != arity || s.kind != kind || s.is_function() != function) {
    return Error::InvalidArgument("symbol '" + name + "' must be " +
                                      (kind == SymbolKind::kAction ? "an action" : "primitive") +
                                      (function ? " integer function" : "") + " of arity " + std::to_string(arity),
                                  "symbols");
  }
  return *id;
}

// The angle between the vertical and the body axis nearest to it.
double TiltFromSquare(const Quatd& q) {
  double best = 0;
  for (const Vec3d& axis : {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}}) {
    best = std::max(best, std::fabs(Rotate(q, axis)[2]));
  }
  return std::acos(std::min(1.0, best));
}

}  // namespace

Result<DeskSymbols> DeskSymbols::Resolve(const Vocabulary& v) {
  DeskSymbols s;
  const auto P = SymbolKind::kPrimitive;
  const auto A = SymbolKind::kAction;
  RULELAB_ASSIGN_OR_RETURN(s.table, Need(v, "table", 1, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.block, Need(v, "block", 1, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.ball, Need(v, "ball", 1, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.box, Need(v, "box", 1, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.on, Need(v, "on", 2, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.contains, Need(v, "contains", 2, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.closed, Need(v, "closed", 1, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.inhand, Need(v, "inhand", 1, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.upright, Need(v, "upright", 1, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.out, Need(v, "out", 1, P, false));
  RULELAB_ASSIGN_OR_RETURN(s.size, Need(v, "size", 1, P, true));
  RULELAB_ASSIGN_OR_RETURN(s.grab, Need(v, "grab", 1, A, false));
  RULELAB_ASSIGN_OR_RETURN(s.puton, Need(v, "puton", 1, A, false));
  RULELAB_ASSIGN_OR_RETURN(s.open, Need(v, "open", 1, A, false));
  RULELAB_ASSIGN_OR_RETURN(s.close, Need(v, "close", 1, A, false));
  return s;
}

State Perceive(const DeskSymbols& s, const ScenarioDescription& d, const DeskConfiguration& c) {
  const ObjectId table = d.table.id;
  std::vector<ObjectId> objects{table};
  std::vector<GroundAtom> atoms{GroundAtom(s.table, {table}), GroundAtom(s.upright, {table})};
  std::vector<FunctionValue> values{{GroundAtom(s.size, {table}), static_cast<double>(d.table.size)}};
  const size_t n = d.objects.size();
  std::vector<bool> out(n), inside(n * n);  // inside[b * n + x]: box b contains x

  for (size_t i = 0; i < n; ++i) {
    const DeskObject& o = d.objects[i];
    const ObjectId id = o.id;
    const Pose& pose = c.objects[i].pose;
    objects.push_back(id);
    const SymbolId kind = o.kind == ObjectKind::kBlock ? s.block : o.kind == ObjectKind::kBall ? s.ball : s.box;
    atoms.push_back(GroundAtom(kind, {id}));
    values.push_back({GroundAtom(s.size, {id}), static_cast<double>(o.size)});
    const bool held = c.held == static_cast<int>(i);
    out[i] = !held && IsOut(pose);
    if (held) atoms.push_back(GroundAtom(s.inhand, {id}));
    if (out[i]) {
      atoms.push_back(GroundAtom(s.out, {id}));
      continue;
    }
    if (o.kind == ObjectKind::kBox) {
      atoms.push_back(GroundAtom(s.on, {id, table}));
      atoms.push_back(GroundAtom(s.upright, {id}));
      if (c.objects[i].lid_angle < kClosedAngle) atoms.push_back(GroundAtom(s.closed, {id}));
      continue;
    }
    if (!held && (o.kind == ObjectKind::kBall || TiltFromSquare(pose.rotation) <= kUprightAngle)) {
      atoms.push_back(GroundAtom(s.upright, {id}));
    }
  }

  for (size_t b = 0; b < n; ++b) {
    const DeskObject& box = d.objects[b];
    if (box.kind != ObjectKind::kBox) continue;
    const Vec3d& centre = c.objects[b].pose.position;
    const Vec3d half = HalfExtents(box);
    const double inner = half[0] - kBoxWall;
    for (size_t x = 0; x < n; ++x) {
      if (x == b || out[x] || c.held == static_cast<int>(x) || d.objects[x].kind == ObjectKind::kBox) continue;
      const Vec3d& p = c.objects[x].pose.position;
      if (std::fabs(p[0] - centre[0]) < inner && std::fabs(p[1] - centre[1]) < inner &&
          p[2] > centre[2] - half[2] + kBoxWall && p[2] < centre[2] + half[2]) {
        inside[b * n + x] = true;
        atoms.push_back(GroundAtom(s.contains, {box.id, d.objects[x].id}));
      }
    }
  }

  const std::unique_ptr<PhysicsScene> physics = PhysicsScene::Create(d, c);
  for (const Support& sup : physics->Supports(kContactTolerance)) {
    const size_t x = static_cast<size_t>(sup.upper);
    if (c.held == sup.upper || out[x] || d.objects[x].kind == ObjectKind::kBox) continue;
    if (sup.lower < 0) {
      if (sup.lower == kTableBody) atoms.push_back(GroundAtom(s.on, {d.objects[x].id, table}));
      continue;
    }
    const size_t y = static_cast<size_t>(sup.lower);
    if (inside[y * n + x] || out[y]) continue;
    atoms.push_back(GroundAtom(s.on, {d.objects[x].id, d.objects[y].id}));
  }
  return State(std::move(objects), std::move(atoms), std::move(values));
}

}  // namespace rulelab::desk
