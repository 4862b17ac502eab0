// The PPDDL writer: write → parse → write gives the same text, for the three worlds and for a
// domain with every construct; the layout is the one documented.
#include <gtest/gtest.h>

#include "engine/formats/ppddl_parser.h"
#include "engine/formats/ppddl_writer.h"
#include "engine/formats/prada_text.h"
#include "test_support.h"

namespace rulelab::ppddl {
namespace {

std::string WorldFile(const std::string& world, const std::string& file) {
  return std::string(RULELAB_SOURCE_DIR) + "/data/worlds/" + world + "/" + file;
}

// Parses `text`, writes each definition, parses that and writes it again: the two writes agree.
void ExpectRoundTrip(const std::string& text, const std::string& source) {
  ASSERT_OK_AND_ASSIGN(Document doc, ParseDocument(text, source));
  ASSERT_FALSE(doc.domains.empty() && doc.problems.empty());
  for (const Domain& d : doc.domains) {
    const std::string once = WriteDomain(d);
    ASSERT_OK_AND_ASSIGN(Document again, ParseDocument(once, "written"));
    ASSERT_EQ(again.domains.size(), 1u) << once;
    EXPECT_EQ(WriteDomain(again.domains[0]), once);
  }
  for (const Problem& p : doc.problems) {
    const std::string once = WriteProblem(p);
    ASSERT_OK_AND_ASSIGN(Document again, ParseDocument(once, "written"));
    ASSERT_EQ(again.problems.size(), 1u) << once;
    EXPECT_EQ(WriteProblem(again.problems[0]), once);
  }
}

TEST(PpddlWriter, RoundTripsTheWorlds) {
  for (const std::string world : {"exploding-blocksworld", "triangle-tireworld", "slippery-gripper"}) {
    for (const std::string file : {"domain.pddl", "p01.pddl", "p02.pddl", "p03.pddl"}) {
      ASSERT_OK_AND_ASSIGN(std::string text, prada::ReadFile(WorldFile(world, file)));
      SCOPED_TRACE(world + "/" + file);
      ExpectRoundTrip(text, file);
    }
  }
}

TEST(PpddlWriter, RoundTripsEveryConstruct) {
  const std::string text = R"(
(define (domain every) (:requirements :typing :adl :probabilistic-effects :rewards)
  (:types a b - c d - (either a b))
  (:constants k1 k2 - a k3 - object k4)
  (:predicates (p ?x - a ?y) (q) (r ?z - (either a d)))
  (:action act :parameters (?x - a ?y)
    :precondition (and (p ?x ?y) (not (q)) (or (q) (= ?x ?y)) (imply (q) (q))
                       (exists (?z - d) (r ?z)) (forall (?z ?w) (not (p ?z ?w))))
    :effect (and (q) (not (p ?x ?y)) (when (q) (and))
                 (forall (?z - a) (probabilistic 1/3 (p ?z k3) 0.25 (when (r ?z) (probabilistic .5 (not (q))))))))
  (:action empty :parameters ()))
(define (problem pr) (:domain every) (:objects o1 o2 - a)
  (:init (q) (p o1 o2) (p k1 o1)) (:goal (or (q) (forall (?v) (p o1 ?v)))) (:goal-reward 2.5)
  (:metric maximize (reward)))
)";
  ExpectRoundTrip(text, "every.pddl");
}

TEST(PpddlWriter, LayoutIsFixed) {
  ASSERT_OK_AND_ASSIGN(Document doc, ParseDocument("(define (domain d) (:requirements :typing) (:types t) "
                                                   "(:predicates (p ?x - t) (q)) (:action a :parameters (?x - t) "
                                                   ":precondition (p ?x) :effect (probabilistic 0.5 (q))))",
                                                   "d"));
  EXPECT_EQ(WriteDomain(doc.domains[0]),
            "(define (domain d)\n"
            "  (:requirements :typing)\n"
            "  (:types t)\n"
            "  (:predicates\n"
            "    (p ?x - t)\n"
            "    (q))\n"
            "  (:action a\n"
            "    :parameters (?x - t)\n"
            "    :precondition (p ?x)\n"
            "    :effect (probabilistic 0.5 (q)))\n"
            ")\n");
}

TEST(PpddlWriter, LongFormulasAreBrokenOverLines) {
  std::string conj = "(and";
  for (int i = 0; i < 20; ++i) conj += " (p o" + std::to_string(i) + ")";
  conj += ")";
  ASSERT_OK_AND_ASSIGN(Document doc, ParseDocument("(define (problem x) (:domain d) (:goal " + conj + "))", "p"));
  const std::string text = WriteProblem(doc.problems[0]);
  EXPECT_NE(text.find("(:goal (and\n    (p o0)\n    (p o1)\n"), std::string::npos) << text;
  for (size_t start = 0, end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    EXPECT_LE(end - start, 96u);
  }
}

}  // namespace
}  // namespace rulelab::ppddl
