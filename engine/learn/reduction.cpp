#include "engine/learn/reduction.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

// nauty's header must come after the standard headers (it defines short macros).
#include <nauty.h>

namespace rulelab::learn {

namespace {

template <class T>
void Put(std::string& out, T x) {
  char buf[sizeof(T)];
  std::memcpy(buf, &x, sizeof(T));
  out.append(buf, sizeof(T));
}

void PutAtom(std::string& out, const GroundAtom& a) {
  Put(out, a.symbol);
  Put(out, a.arity);
  for (int i = 0; i < a.arity; ++i) Put(out, a.args[static_cast<size_t>(i)]);
}

void PutState(std::string& out, const State& s) {
  Put(out, static_cast<uint32_t>(s.objects().size()));
  for (ObjectId o : s.objects()) Put(out, o);
  Put(out, static_cast<uint32_t>(s.atoms().size()));
  for (const auto& a : s.atoms()) PutAtom(out, a);
  Put(out, static_cast<uint32_t>(s.values().size()));
  for (const auto& v : s.values()) {
    PutAtom(out, v.atom);
    Put(out, v.value == 0 ? 0.0 : v.value);
  }
}

// Vertex colours of the experience graph, compared lexicographically.
using Colour = std::array<int64_t, 5>;
enum VertexKind : int64_t { kObject = 0, kAtom = 1, kValue = 2, kSlot = 3 };

struct ExperienceGraph {
  std::vector<Colour> colour;
  std::vector<std::pair<int, int>> edges;

  int AddVertex(const Colour& c) {
    colour.push_back(c);
    return static_cast<int>(colour.size()) - 1;
  }
};

int64_t ValueBits(double v) {
  if (v == 0) v = 0;  // -0 == +0
  int64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

// Adds one atom (phase 0: pre, 1: post): a vertex for the atom, joined to its last argument
// directly and to each other argument through a vertex for that argument position.
void AddAtom(ExperienceGraph& g, const std::vector<ObjectId>& objects, const GroundAtom& a, int64_t phase,
             bool is_value, double value) {
  const int atom = g.AddVertex({is_value ? kValue : kAtom, phase, a.symbol, is_value ? ValueBits(value) : 0, 0});
  auto object_vertex = [&](ObjectId o) {
    return static_cast<int>(std::lower_bound(objects.begin(), objects.end(), o) - objects.begin());
  };
  for (int i = 0; i < a.arity; ++i) {
    const int obj = object_vertex(a.args[static_cast<size_t>(i)]);
    if (i + 1 == a.arity) {
      g.edges.emplace_back(atom, obj);
    } else {
      const int slot = g.AddVertex({kSlot, phase, a.symbol, i, 0});
      g.edges.emplace_back(atom, slot);
      g.edges.emplace_back(slot, obj);
    }
  }
}

// nauty keeps work space per thread and frees it only when asked: do it as each thread that
// used it ends (experiments run learners on worker threads).
struct NautyThreadWorkspace {
  ~NautyThreadWorkspace() {
    nauty_freedyn();
    nautil_freedyn();
    naugraph_freedyn();
  }
};

}  // namespace

std::string ExactKey(const Experience& e) {
  std::string key;
  PutState(key, e.pre);
  PutAtom(key, e.action);
  PutState(key, e.post);
  return key;
}

std::string CanonicalKey(const Vocabulary&, const Experience& e) {
  // Objects are the first vertices, coloured by the set of action positions they fill.
  const std::vector<ObjectId>& objects = e.pre.objects();
  ExperienceGraph g;
  for (ObjectId o : objects) {
    int64_t positions = 0;
    for (int i = 0; i < e.action.arity; ++i) {
      if (e.action.args[static_cast<size_t>(i)] == o) positions |= int64_t{1} << i;
    }
    g.AddVertex({kObject, 0, 0, positions, 0});
  }
  // The pre-state and the change determine the post-state, and are about half its size:
  // phase 0 the pre-state, 1 added atoms, 2 deleted atoms, 3 changed values (with their new
  // value; a value that disappeared is marked by a NaN-free sentinel phase 4).
  for (const auto& a : e.pre.atoms()) AddAtom(g, objects, a, 0, false, 0);
  for (const auto& v : e.pre.values()) AddAtom(g, objects, v.atom, 0, true, v.value);
  const StateChange change = Difference(e.pre, e.post);
  for (const auto& a : change.added) AddAtom(g, objects, a, 1, false, 0);
  for (const auto& a : change.deleted) AddAtom(g, objects, a, 2, false, 0);
  for (const auto& vc : change.values) AddAtom(g, objects, vc.atom, vc.has_after ? 3 : 4, vc.has_after, vc.after);
  const int n = static_cast<int>(g.colour.size());
  std::string key;
  Put(key, e.action.symbol);
  Put(key, e.action.arity);
  Put(key, n);
  if (n == 0) return key;

  // The initial partition: vertices ordered by colour, one cell per colour.
  std::vector<int> lab(static_cast<size_t>(n)), ptn(static_cast<size_t>(n)), orbits(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) lab[static_cast<size_t>(v)] = v;
  std::stable_sort(lab.begin(), lab.end(), [&](int a, int b) { return g.colour[static_cast<size_t>(a)] < g.colour[static_cast<size_t>(b)]; });
  for (int i = 0; i < n; ++i) {
    const bool last_of_cell = i + 1 == n || g.colour[static_cast<size_t>(lab[static_cast<size_t>(i)])] !=
                                                g.colour[static_cast<size_t>(lab[static_cast<size_t>(i + 1)])];
    ptn[static_cast<size_t>(i)] = last_of_cell ? 0 : 1;
  }
  thread_local NautyThreadWorkspace workspace;
  (void)workspace;
  const int m = SETWORDSNEEDED(n);
  nauty_check(WORDSIZE, m, n, NAUTYVERSIONID);
  std::vector<graph> adjacency(static_cast<size_t>(m) * static_cast<size_t>(n), 0);
  std::vector<graph> canonical(static_cast<size_t>(m) * static_cast<size_t>(n), 0);
  for (const auto& [a, b] : g.edges) {
    ADDONEEDGE(adjacency.data(), a, b, m);
  }
  DEFAULTOPTIONS_GRAPH(options);
  options.getcanon = TRUE;
  options.defaultptn = FALSE;
  statsblk stats;
  densenauty(adjacency.data(), lab.data(), ptn.data(), orbits.data(), &options, &stats, m, n, canonical.data());

  // Key: the colours in canonical order, then the canonical adjacency matrix.
  for (int i = 0; i < n; ++i) {
    for (int64_t c : g.colour[static_cast<size_t>(lab[static_cast<size_t>(i)])]) Put(key, c);
  }
  key.append(reinterpret_cast<const char*>(canonical.data()), canonical.size() * sizeof(graph));
  return key;
}

std::optional<size_t> ExperienceIndex::Find(const Vocabulary& v, const Experience& experience) {
  if (reduction_ == Reduction::kNone) return std::nullopt;
  Experience e = experience;
  e.UnifyObjects();
  pending_exact_ = ExactKey(e);
  // An identical experience is isomorphic too: the cheap exact key is tried first.
  if (auto it = exact_.find(pending_exact_); it != exact_.end()) {
    pending_canonical_.clear();
    return it->second;
  }
  if (reduction_ == Reduction::kExact) return std::nullopt;
  pending_canonical_ = CanonicalKey(v, e);
  if (auto it = canonical_.find(pending_canonical_); it != canonical_.end()) {
    // Record the new spelling too, so that its next identical copy is found cheaply.
    exact_.emplace(std::move(pending_exact_), it->second);
    return it->second;
  }
  return std::nullopt;
}

void ExperienceIndex::InsertLastFound(size_t index) {
  if (reduction_ == Reduction::kNone) return;
  exact_.emplace(std::move(pending_exact_), index);
  if (reduction_ == Reduction::kAbstract) canonical_.emplace(std::move(pending_canonical_), index);
}

}  // namespace rulelab::learn
