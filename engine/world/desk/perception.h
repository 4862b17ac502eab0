// Reading the relational state off the physics (docs/design.md §1.5 and §4.6): a pure function of the
// description and the configuration. It builds a Bullet world from the configuration, runs
// collision detection, and reads contacts and poses. The definitions:
//
//   table(T) block(X) ball(X) box(X)  by the object's kind
//   size(X)        the object's size class; the table's from the description
//   inhand(X)      the gripper holds X
//   out(X)         X has fallen off the table: its centre is below the table top. An object that
//                  is out has its kind, its size and out, nothing else: it is off the stage
//   on(X Y)        X rests on Y: X is neither held nor out; they touch (a contact point closer
//                  than kContactTolerance) with a contact normal within 45 degrees of vertical,
//                  X on the upper side; and X is not inside box Y (what lies on a box's floor is
//                  contained, not on the box). Y is the table, a block, a ball or a box (its lid,
//                  or the top of its walls), and may be held: what rides on the held object is on
//                  it. A box stands on the table: on(B T) for every box B
//   contains(B X)  X's centre lies inside box B: within its inner walls and between the top of
//                  its floor and its rim; X is not held and not out
//   closed(B)      B's lid is turned less than kClosedAngle from shut
//   upright(X)     X is neither held nor out and stands square: for a block, one of its axes is
//                  within kUprightAngle of vertical (a cube stands on any face); a ball always;
//                  the table and every box always (libPRADA's data: the held block is not upright)
//
// The derived symbols (clear, inhandNil, above, height, onBox, filled, inClosedBox, ...) are
// not read here: Facts (engine/logic/facts.h) computes them from these primitives.
#pragma once

#include <memory>

#include "engine/logic/state.h"
#include "engine/world/desk/configuration.h"

namespace rulelab::desk {

inline constexpr double kContactTolerance = 0.002;  // m
inline constexpr double kClosedAngle = 0.0873;      // 5 degrees
inline constexpr double kUprightAngle = 0.1745;     // 10 degrees

// The primitive symbols the desk world writes, resolved in a vocabulary once.
struct DeskSymbols {
  SymbolId table, block, ball, box, on, contains, closed, inhand, upright, out, size;
  SymbolId grab, puton, open, close;

  // Fails unless `v` has each of them with the desk world's arity and kind: table, block, ball,
  // box, closed, inhand, upright, out primitive predicates of arity 1; on, contains of arity 2;
  // size a primitive integer function of arity 1; grab, puton, open, close actions of arity 1.
  static Result<DeskSymbols> Resolve(const Vocabulary& v);
};

// The primitive state of configuration `c`. REQUIRES: ValidateScenario(d).ok(), c of d.
State Perceive(const DeskSymbols& s, const ScenarioDescription& d, const DeskConfiguration& c);

}  // namespace rulelab::desk
