// The PPDDL parser and its checks: every construct of the subset, positions, and bad files
// refused with file:line:column and what is wrong.
#include <gtest/gtest.h>

#include "engine/formats/ppddl_check.h"
#include "engine/formats/ppddl_lexer.h"
#include "engine/formats/ppddl_parser.h"
#include "test_support.h"

namespace rulelab::ppddl {
namespace {

// A domain with every construct the subset has (mdpsim's grammar).
constexpr const char* kDomain = R"((define (domain Every)
  (:requirements :typing :equality :negative-preconditions :conditional-effects
                 :probabilistic-effects :universal-preconditions :existential-preconditions)
  (:types box ball - thing thing)
  (:constants lid - (either box thing))
  (:predicates (in ?x - thing ?y - box) (open ?b - box) (held ?x) (free))
  (:action Move
    :parameters (?x - thing ?from ?to - box)
    :precondition (and (in ?x ?from) (not (= ?from ?to)) (or (open ?to) (free))
                       (imply (held ?x) (free))
                       (exists (?y - ball) (in ?y ?to))
                       (forall (?z) (not (held ?z))))
    :effect (and (in ?x ?to) (not (in ?x ?from))
                 (when (open ?from) (probabilistic 0.25 (not (open ?from)) 2/5 (and (free) (held lid))))
                 (forall (?b - box) (when (in ?x ?b) (probabilistic .5 (open ?b))))))
  (:action nothing))
)";

constexpr const char* kProblem = R"((define (problem p1) (:domain every)
  (:requirements :rewards)
  (:objects b1 b2 - box c - ball)
  (:init (in c b1) (open b2) free)
  (:goal (and (in c b2) (not (open b1))))
  (:goal-reward 10)
  (:metric maximize (reward)))
)";

Result<Document> Parse(const std::string& text, const std::string& source = "d.pddl") {
  return ParseDocument(text, source);
}

// The error of parsing and checking `text` as a domain (and `problem`, when given).
std::string ErrorOf(const std::string& text, const std::string& problem = "") {
  auto doc = Parse(text);
  if (!doc.ok()) return doc.error().message();
  if (doc->domains.size() != 1) return "expected one domain";
  if (problem.empty()) {
    auto sig = CheckDomain(doc->domains[0]);
    return sig.ok() ? "" : sig.error().message();
  }
  auto pdoc = ParseDocument(problem, "p.pddl");
  if (!pdoc.ok()) return pdoc.error().message();
  auto sig = CheckProblem(doc->domains[0], pdoc->problems.at(0));
  return sig.ok() ? "" : sig.error().message();
}

TEST(PpddlParser, ReadsEveryConstructWithPositions) {
  ASSERT_OK_AND_ASSIGN(Document doc, Parse(kDomain));
  ASSERT_EQ(doc.domains.size(), 1u);
  const Domain& d = doc.domains[0];
  EXPECT_EQ(d.name, "Every");
  EXPECT_EQ(d.requirements.size(), 7u);
  EXPECT_EQ(d.requirements[1].name, ":equality");
  EXPECT_EQ(d.requirements[1].pos, (Pos{2, 26}));
  ASSERT_EQ(d.types.size(), 3u);
  EXPECT_EQ(d.types[0].parent.names, std::vector<std::string>{"thing"});
  EXPECT_TRUE(d.types[2].parent.names.empty());
  ASSERT_EQ(d.constants.size(), 1u);
  EXPECT_TRUE(d.constants[0].type.either);
  EXPECT_EQ(d.predicates[0].parameters[1].type.names, std::vector<std::string>{"box"});
  EXPECT_TRUE(d.predicates[2].parameters[0].type.names.empty());  // object
  ASSERT_EQ(d.actions.size(), 2u);
  const Action& a = d.actions[0];
  EXPECT_EQ(a.parameters.size(), 3u);
  EXPECT_EQ(a.parameters[2].pos, (Pos{8, 35}));
  const Formula& pre = *a.precondition;
  ASSERT_EQ(pre.kind, FormulaKind::kAnd);
  ASSERT_EQ(pre.children.size(), 6u);
  EXPECT_EQ(pre.children[1].kind, FormulaKind::kNot);
  EXPECT_EQ(pre.children[1].children[0].kind, FormulaKind::kEqual);
  EXPECT_EQ(pre.children[2].kind, FormulaKind::kOr);
  EXPECT_EQ(pre.children[2].children[1].kind, FormulaKind::kAtom);  // bare (free)
  EXPECT_EQ(pre.children[3].kind, FormulaKind::kImply);
  EXPECT_EQ(pre.children[4].kind, FormulaKind::kExists);
  EXPECT_EQ(pre.children[4].pos, (Pos{11, 24}));
  EXPECT_EQ(pre.children[5].kind, FormulaKind::kForall);
  const Effect& eff = *a.effect;
  ASSERT_EQ(eff.children.size(), 4u);
  EXPECT_EQ(eff.children[1].kind, EffectKind::kDelete);
  const Effect& when = eff.children[2];
  ASSERT_EQ(when.kind, EffectKind::kWhen);
  const Effect& prob = when.children[0];
  ASSERT_EQ(prob.kind, EffectKind::kProbabilistic);
  ASSERT_EQ(prob.probabilities.size(), 2u);
  EXPECT_EQ(prob.probabilities[1].text, "2/5");
  EXPECT_DOUBLE_EQ(prob.probabilities[1].value, 0.4);
  EXPECT_EQ(eff.children[3].kind, EffectKind::kForall);
  EXPECT_DOUBLE_EQ(eff.children[3].children[0].children[0].probabilities[0].value, 0.5);
  EXPECT_FALSE(d.actions[1].precondition.has_value());
  ASSERT_OK(CheckDomain(d));
}

TEST(PpddlParser, ReadsProblemsAndChecksThemAgainstTheDomain) {
  ASSERT_OK_AND_ASSIGN(Document dd, Parse(kDomain));
  ASSERT_OK_AND_ASSIGN(Document pd, ParseDocument(kProblem, "p.pddl"));
  ASSERT_EQ(pd.problems.size(), 1u);
  const Problem& p = pd.problems[0];
  EXPECT_EQ(p.domain, "every");
  EXPECT_EQ(p.objects.size(), 3u);
  EXPECT_EQ(p.init.size(), 3u);
  EXPECT_EQ(p.init[2].predicate, "free");
  EXPECT_EQ(p.goal_reward->value, 10);
  EXPECT_TRUE(p.metric->maximize);
  ASSERT_OK_AND_ASSIGN(Signature sig, CheckProblem(dd.domains[0], p));
  EXPECT_TRUE(sig.rewards);
  EXPECT_TRUE(sig.HasType("b1", "thing"));  // box is a thing
  EXPECT_FALSE(sig.HasType("c", "box"));
  EXPECT_EQ(sig.object_order, (std::vector<std::string>{"lid", "b1", "b2", "c"}));
}

TEST(PpddlParser, KeywordsAndNamesIgnoreCase) {
  ASSERT_OK_AND_ASSIGN(Document doc, Parse("(DEFINE (DOMAIN D) (:REQUIREMENTS :STRIPS) (:PREDICATES (P ?X))\n"
                                           " (:ACTION A :PARAMETERS (?X) :PRECONDITION (p ?x) :EFFECT (NOT (P ?X))))"));
  ASSERT_EQ(doc.domains.size(), 1u);
  ASSERT_OK(CheckDomain(doc.domains[0]));
}

TEST(PpddlParser, OneFileMayHoldADomainAndProblems) {
  ASSERT_OK_AND_ASSIGN(Document doc, Parse(std::string(kDomain) + kProblem + kProblem));
  EXPECT_EQ(doc.domains.size(), 1u);
  EXPECT_EQ(doc.problems.size(), 2u);
  EXPECT_EQ(doc.problems[1].pos.line, 24);
}

TEST(PpddlParser, NumbersAsMdpsimReadsThem) {
  ASSERT_OK_AND_ASSIGN(std::vector<Token> t, Tokenize("0.25 .5 2/5 1 ?x-y :k - =", "t"));
  ASSERT_EQ(t.size(), 9u);  // eight tokens and the end
  EXPECT_DOUBLE_EQ(NumberValue(t[0], "t").value(), 0.25);
  EXPECT_DOUBLE_EQ(NumberValue(t[1], "t").value(), 0.5);
  EXPECT_DOUBLE_EQ(NumberValue(t[2], "t").value(), 0.4);
  EXPECT_EQ(t[4].kind, TokenKind::kVariable);
  EXPECT_EQ(t[4].text, "?x-y");
  EXPECT_EQ(t[6].kind, TokenKind::kOperator);
  ASSERT_OK_AND_ASSIGN(std::vector<Token> z, Tokenize("1/0", "t"));
  EXPECT_EQ(NumberValue(z[0], "t").error().message(), "t:1:1: division by zero in '1/0'");
}

// ---- Bad files: each a clear error at file:line:column ------------------------------------

TEST(PpddlParser, UnknownRequirement) {
  EXPECT_EQ(ErrorOf("(define (domain d)\n  (:requirements :strips :teleportation))"),
            "d.pddl:2:26: unknown requirement ':teleportation'");
}

TEST(PpddlParser, UnsupportedRequirementIsNamed) {
  const std::string e = ErrorOf("(define (domain d) (:requirements :fluents))");
  EXPECT_EQ(e.rfind("d.pddl:1:35: requirement ':fluents' is not supported", 0), 0u) << e;
}

TEST(PpddlParser, UndeclaredPredicate) {
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p ?x))\n"
                    "  (:action a :parameters (?x) :precondition (p ?x)\n"
                    "     :effect (and (q ?x))))"),
            "d.pddl:3:19: undeclared predicate 'q'");
}

TEST(PpddlParser, WrongArity) {
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (on ?x ?y))\n"
                    "  (:action a :parameters (?x) :precondition (on ?x)))"),
            "d.pddl:2:45: predicate 'on' takes 2 arguments, not 1");
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p))\n  (:action a :effect (p x)))"),
            "d.pddl:2:22: predicate 'p' takes 0 arguments, not 1");
}

TEST(PpddlParser, ProbabilitiesOverOne) {
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p))\n  (:action a :effect (probabilistic 1.5 (p))))"),
            "d.pddl:2:37: outcome probability 1.5 is greater than 1");
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p) (q))\n"
                    "  (:action a :effect (probabilistic 0.7 (p) 2/5 (q))))"),
            "d.pddl:2:23: outcome probabilities add up to 1.1, more than 1");
}

TEST(PpddlParser, UnbalancedParentheses) {
  // The '(' of the action is never closed: the error points at it.
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p))\n  (:action a\n    :effect (p)"),
            "d.pddl:2:3: unbalanced parentheses: this '(' is never closed");
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p)))\n)"), "d.pddl:2:1: unexpected ')' (unbalanced parentheses)");
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p))) (:action"),
            "d.pddl:1:40: expected 'define', found ':action'");
}

TEST(PpddlParser, ConstructsOutsideTheSubsetAreRefusedByName) {
  struct Case {
    const char* text;
    const char* error;
  };
  const Case cases[] = {
      {"(define (domain d) (:functions (f)))", "d.pddl:1:21: section ':functions' is not supported (numeric fluents)"},
      {"(define (domain d) (:derived (p) (q)))",
       "d.pddl:1:21: section ':derived' is not supported (derived predicates are not part of PPDDL 1.0)"},
      {"(define (domain d) (:predicates (p)) (:action a :effect (increase (reward) 1)))",
       "d.pddl:1:58: effect 'increase' is not supported (numeric fluents and rewards in effects)"},
      {"(define (domain d) (:predicates (p)) (:action a :precondition (< 1 2)))",
       "d.pddl:1:64: numeric comparison '<' is not supported (numeric fluents)"},
      {"(define (domain d) (:durative-action a))", "d.pddl:1:21: section ':durative-action' is not supported"},
  };
  for (const Case& c : cases) EXPECT_EQ(ErrorOf(c.text), c.error) << c.text;
  const std::string domain = "(define (domain d) (:requirements :rewards) (:predicates (p)))";
  EXPECT_EQ(ErrorOf(domain, "(define (problem q) (:domain d) (:init (probabilistic 0.5 (p))))"),
            "p.pddl:1:41: a probabilistic initial state is not supported");
  EXPECT_EQ(ErrorOf(domain, "(define (problem q) (:domain d) (:init (= (f) 1)))"),
            "p.pddl:1:41: function values '(= ...)' in :init are not supported (numeric fluents)");
  EXPECT_EQ(ErrorOf(domain, "(define (problem q) (:domain d) (:metric minimize (total-time)))"),
            "p.pddl:1:42: metric 'minimize (total-time)' is not supported; rulelab reads ':metric maximize (reward)'");
}

TEST(PpddlParser, MeaningChecks) {
  struct Case {
    const char* text;
    const char* error;
  };
  const Case cases[] = {
      {"(define (domain d) (:types a) (:predicates (p ?x - a)) (:constants c)\n (:action x :effect (p c)))",
       "d.pddl:2:24: type mismatch: 'c' (object) as argument 1 of 'p', which takes a"},
      {"(define (domain d) (:predicates (p ?x)) (:action x :effect (p ?y)))",
       "d.pddl:1:63: free variable '?y' (not a parameter and not quantified)"},
      {"(define (domain d) (:predicates (p ?x - thing)))", "d.pddl:1:36: undeclared type 'thing'"},
      {"(define (domain d) (:types a - b b - a))", "d.pddl:1:28: the type hierarchy has a cycle through 'a'"},
      {"(define (domain d) (:predicates (p) (p)))", "d.pddl:1:38: predicate 'p' declared twice"},
      {"(define (domain d) (:predicates (p ?x)) (:action x :parameters (?x ?x)))",
       "d.pddl:1:68: variable '?x' repeated"},
      {"(define (domain d) (:predicates (p ?x)) (:action x :effect (p k)))", "d.pddl:1:63: undeclared constant 'k'"},
  };
  for (const Case& c : cases) EXPECT_EQ(ErrorOf(c.text), c.error) << c.text;
  const std::string domain = "(define (domain d) (:predicates (p ?x)))";
  EXPECT_EQ(ErrorOf(domain, "(define (problem q) (:domain e))"), "p.pddl:1:30: problem 'q' is for domain 'e', not 'd'");
  EXPECT_EQ(ErrorOf(domain, "(define (problem q) (:init))"),
            "p.pddl:1:2: problem 'q' names no domain: '(:domain name)' is missing");
  EXPECT_EQ(ErrorOf(domain, "(define (problem q) (:domain d) (:objects a) (:goal (p a)) (:goal-reward 1))"),
            "p.pddl:1:74: ':goal-reward' needs the ':rewards' requirement");
  EXPECT_EQ(ErrorOf(domain, "(define (problem q) (:domain d) (:init (p z)))"), "p.pddl:1:43: undeclared object 'z'");
  EXPECT_EQ(ErrorOf(domain, "(define (problem q) (:domain d) (:init (p ?v)))"),
            "p.pddl:1:43: variable '?v' in a ground atom");
}

// A predicate named like a keyword would not read back as itself (found by the fuzzer: a
// bare `imply` written as "(imply)").
TEST(PpddlParser, KeywordsCannotNamePredicates) {
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (and)))"),
            "d.pddl:1:34: 'and' is a keyword and cannot name a predicate");
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p)) (:action a :precondition (and (p) imply)))"),
            "d.pddl:1:72: 'imply' is a keyword and cannot name a predicate");
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p)) (:action a :effect (and forall)))"),
            "d.pddl:1:62: 'forall' is a keyword and cannot name a predicate");
}

TEST(PpddlParser, NestingIsBounded) {
  std::string deep = "(define (domain d) (:predicates (p)) (:action a :precondition ";
  for (int i = 0; i < 300; ++i) deep += "(not ";
  const std::string e = ErrorOf(deep);
  EXPECT_NE(e.find("parentheses nested deeper than 256"), std::string::npos) << e;
}

TEST(PpddlParser, StrangeCharactersAreNamed) {
  EXPECT_EQ(ErrorOf("(define (domain d)\n  #)"), "d.pddl:2:3: unexpected character '#'");
  EXPECT_EQ(ErrorOf("(define (domain d) \x01)"), "d.pddl:1:20: unexpected character '\\x01'");
}

}  // namespace
}  // namespace rulelab::ppddl
