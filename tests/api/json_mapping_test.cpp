// Tests for api/json_mapping.h: round trips of every value type (encode, decode, encode
// again, compare) and the strict errors, whose field() is the JSON path of the offending member.
#include "api/json_mapping.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "test_support.h"

namespace rulelab::api {
namespace {

using testing::Atom;
using testing::DataPath;

class JsonMappingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_OK_AND_ASSIGN(desktop_, prada::ReadSymbols(DataPath("desktop/symbols.dat")));
    ASSERT_OK_AND_ASSIGN(scale_, prada::ReadSymbols(DataPath("scale/scaleSymbols.dat")));
  }
  // Expects `r` to fail with `field` as its JSON path and `fragment` in its message.
  // Errors in JSON are invalid arguments, or parse errors where a definition in libPRADA's
  // syntax is embedded (vocabularies).
  template <class T>
  static void ExpectError(const Result<T>& r, const std::string& field, const std::string& fragment,
                          ErrorCode code = ErrorCode::kInvalidArgument) {
    ASSERT_FALSE(r.ok()) << "expected an error at " << field;
    EXPECT_EQ(r.error().field(), field) << r.error().message();
    EXPECT_NE(r.error().message().find(fragment), std::string::npos)
        << "expected '" << fragment << "' in: " << r.error().message();
    EXPECT_EQ(ErrorCodeName(r.error().code()), std::string(ErrorCodeName(code))) << r.error().message();
  }
  // A valid rule set in JSON: grab(X) on(X Y) clear(X) -> inhand(X) -on(X Y).
  static Json RuleSetJson() {
    return Json::parse(R"({"rules":[{"action":{"symbol":"grab","args":["X"]},
      "context":[{"symbol":"on","args":["X","Y"],"relation":"true"},
                 {"symbol":"clear","args":["X"]},
                 {"symbol":"size","args":["Y"],"relation":"<=","value":3}],
      "outcomes":[{"probability":0.8,"changes":[{"symbol":"inhand","args":["X"]},
                                               {"symbol":"on","args":["X","Y"],"relation":"false"}]}],
      "noise":0.2}],
      "default_rule":{"no_change":0.4,"noise":0.6}})");
  }
  Vocabulary desktop_, scale_;
};

// Encodes, decodes (through text), encodes again.
template <class T, class Decode>
void ExpectRoundTrip(const T& value, const Json& encoded, Decode decode) {
  const Json reparsed = Json::parse(encoded.dump());
  auto decoded = decode(reparsed);
  ASSERT_TRUE(decoded.ok()) << decoded.error().message() << "\n" << encoded.dump(2);
  EXPECT_EQ(decoded.value(), value) << encoded.dump(2);
}

TEST_F(JsonMappingTest, VocabularyRoundTripsWithEveryKindOfDefinition) {
  const Vocabulary extra = testing::MustParseSymbols(
      "f 1 primitive integer_set [1,2,3]\non 2 primitive binary\n"
      "avg_f 0 avg integers <-- Avg f\nmax_f 0 max integers <-- Max f\nsum_f 0 sum integers <-- Sum f\n"
      "c 1 conjunction binary <-- E Y on(X Y) -on(Y X)\nn 1 count integers <-- Num Y on(Y X)\n"
      "t 2 transclosure binary <-- + on\nd 1 function_difference integers <-- f(Y) f(Z) on(Y X) on(Z X)\n"
      "a 0 action binary\n");
  for (const Vocabulary* v : std::vector<const Vocabulary*>{&desktop_, &scale_, &extra}) {
    const Json j = ToJson(*v);
    ExpectRoundTrip(*v, j, [](const Json& x) { return VocabularyFromJson(x); });
    EXPECT_EQ(ToJson(VocabularyFromJson(Json::parse(j.dump())).value()), j);
  }
  const Json j = ToJson(extra);
  EXPECT_EQ(j["symbols"][0], Json::parse(R"({"name":"f","arity":1,"kind":"primitive","range":"integer_set","values":[1,2,3]})"));
  EXPECT_EQ(j["symbols"][8]["definition"], "f(Y) f(Z) on(Y X) on(Z X)");
  // A bare array of symbols is accepted too.
  ASSERT_OK_AND_ASSIGN(Vocabulary bare, VocabularyFromJson(j["symbols"]));
  EXPECT_EQ(bare, extra);
}

TEST_F(JsonMappingTest, AtomStateAndExperienceRoundTrip) {
  const GroundAtom on = Atom(desktop_, "on", {65, 60});
  EXPECT_EQ(ToJson(desktop_, on), Json::parse(R"({"symbol":"on","args":[65,60]})"));
  ExpectRoundTrip(on, ToJson(desktop_, on), [&](const Json& x) { return AtomFromJson(desktop_, x, "atom"); });
  const GroundAtom nil = Atom(desktop_, "inhandNil", {});
  ExpectRoundTrip(nil, ToJson(desktop_, nil), [&](const Json& x) { return AtomFromJson(desktop_, x, "atom"); });

  ASSERT_OK_AND_ASSIGN(prada::ExperienceFile f, prada::ReadExperiences(scale_, DataPath("scale/scaleSamples.dat")));
  const State& s = f.experiences[0].pre;
  ExpectRoundTrip(s, ToJson(scale_, s), [&](const Json& x) { return StateFromJson(scale_, x, "state"); });
  Experience e = f.experiences[3];
  e.weight = 2.5;
  const Json je = ToJson(scale_, e);
  EXPECT_EQ(je["weight"], 2.5);
  ExpectRoundTrip(e, je, [&](const Json& x) { return ExperienceFromJson(scale_, x, "experience"); });
  ExpectRoundTrip(f.experiences, ToJson(scale_, f.experiences),
                  [&](const Json& x) { return ExperiencesFromJson(scale_, x, "experiences"); });
  // "objects" and "values" may be left out; "weight" defaults to 1; objects are unified.
  ASSERT_OK_AND_ASSIGN(Experience minimal,
                       ExperienceFromJson(desktop_, Json::parse(R"({"pre":{"atoms":[{"symbol":"on","args":[65,60]}]},
                          "action":{"symbol":"grab","args":[65]},"post":{"atoms":[]}})"),
                                          "e"));
  EXPECT_EQ(minimal.weight, 1);
  EXPECT_EQ(minimal.post.objects(), (std::vector<ObjectId>{60, 65}));
}

TEST_F(JsonMappingTest, LiteralRoundTripsForEveryRelation) {
  const char* texts[] = {"on(X Y)", "-on(X 60)", "size(X)=3", "size(X)<3", "size(X)<=2.5", "size(Y)>-1",
                         "size(Y)>=0", "size(Z)=?", "size(Z)+=-2", "inhandNil()"};
  for (const char* text : texts) {
    SCOPED_TRACE(text);
    // Build the literal through a rule context or outcome, which the rules parser maps.
    const bool outcome = std::string(text).find("+=") != std::string::npos;
    const Rule r = testing::MustParseRule(desktop_, "grab(X)", outcome ? "size(Z)=?" : text,
                                          {outcome ? std::string("1 ") + text : std::string("1 <noise>")});
    const Literal& l = outcome ? r.outcomes[0].changes[0] : r.context[0];
    const Json j = ToJson(desktop_, l);
    ExpectRoundTrip(l, j, [&](const Json& x) { return LiteralFromJson(desktop_, x, "literal"); });
  }
  EXPECT_EQ(ToJson(desktop_, testing::MustParseRule(desktop_, "grab(X)", "size(X)<=2", {"1 <noise>"}).context[0]),
            Json::parse(R"({"symbol":"size","args":["X"],"relation":"<=","value":2.0})"));
  // "relation" defaults to true.
  ASSERT_OK_AND_ASSIGN(Literal plain, LiteralFromJson(desktop_, Json::parse(R"({"symbol":"on","args":["X",60]})"), "l"));
  EXPECT_EQ(plain.relation, Relation::kTrue);
  EXPECT_EQ(plain.args[1], Term::Object(60));
}

TEST_F(JsonMappingTest, RuleAndRuleSetRoundTrip) {
  for (const char* file : {"desktop/libprada_learned_rules.dat", "desktop/plan_rules.dat"}) {
    ASSERT_OK_AND_ASSIGN(RuleSet rs, prada::ReadRules(desktop_, DataPath(file)));
    ExpectRoundTrip(rs, ToJson(desktop_, rs), [&](const Json& x) { return RuleSetFromJson(desktop_, x); });
    for (const Rule& r : rs.rules) {
      ExpectRoundTrip(r, ToJson(desktop_, r), [&](const Json& x) { return RuleFromJson(desktop_, x, "rule"); });
    }
  }
  for (const char* file : {"scale/libprada_learned_rules.dat", "scale/rules.dat"}) {
    ASSERT_OK_AND_ASSIGN(RuleSet rs, prada::ReadRules(scale_, DataPath(file)));
    const Json j = ToJson(scale_, rs);
    ExpectRoundTrip(rs, j, [&](const Json& x) { return RuleSetFromJson(scale_, x); });
    EXPECT_EQ(ToJson(scale_, RuleSetFromJson(scale_, Json::parse(j.dump())).value()), j);
  }
  ASSERT_OK_AND_ASSIGN(RuleSet rs, RuleSetFromJson(desktop_, RuleSetJson()));
  EXPECT_EQ(rs.default_noise_probability, 0.6);
  ASSERT_EQ(rs.rules.size(), 1u);
  EXPECT_EQ(ToString(desktop_, rs.rules[0].context), "on(X Y) clear(X) size(Y)<=3");  // canonical
  const Json j = ToJson(desktop_, rs.rules[0]);
  EXPECT_FALSE(j["action"].contains("relation"));
  EXPECT_EQ(j["noise"], 0.2);
}

TEST_F(JsonMappingTest, UnknownMember) {
  Json j = RuleSetJson();
  j["rules"][0]["context"][1]["negated"] = true;
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[1].negated", "unknown member 'negated'");
  j = RuleSetJson();
  j["extra"] = 1;
  ExpectError(RuleSetFromJson(desktop_, j), "extra", "unknown member 'extra'");
  j = RuleSetJson();
  j["default_rule"]["p"] = 1;
  ExpectError(RuleSetFromJson(desktop_, j), "default_rule.p", "unknown member 'p'");
}

TEST_F(JsonMappingTest, WrongType) {
  Json j = RuleSetJson();
  j["rules"][0]["context"][1]["args"] = "X";
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[1].args", "expected an array");
  j = RuleSetJson();
  j["rules"][0]["context"][1]["symbol"] = 7;
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[1].symbol", "expected a string");
  j = RuleSetJson();
  j["rules"][0]["outcomes"][0]["probability"] = "0.8";
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].outcomes[0].probability", "expected a number");
  j = RuleSetJson();
  j["rules"][0]["context"][0]["args"][1] = 1.5;
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[0].args[1]", "expected an integer");
  j = RuleSetJson();
  j["rules"] = Json::object();
  ExpectError(RuleSetFromJson(desktop_, j), "rules", "expected an array");
  ExpectError(RuleSetFromJson(desktop_, Json::array()), "", "expected an object");
  j = RuleSetJson();
  j["rules"][0]["context"][0]["args"][0] = "x";
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[0].args[0]", "'x' is not a variable");
  j = RuleSetJson();
  j["rules"][0]["context"][0]["args"][1] = -4;
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[0].args[1]", "must be in [0, 2147483647]");
}

TEST_F(JsonMappingTest, UnknownSymbol) {
  Json j = RuleSetJson();
  j["rules"][0]["context"][1]["symbol"] = "flying";
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[1].symbol", "unknown symbol 'flying'");
  j = RuleSetJson();
  j["rules"][0]["action"]["symbol"] = "fly";
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].action.symbol", "unknown symbol 'fly'");
}

TEST_F(JsonMappingTest, WrongArity) {
  Json j = RuleSetJson();
  j["rules"][0]["context"][0]["args"] = Json::array({"X"});
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[0].args", "'on' takes 2 arguments");
  ExpectError(AtomFromJson(desktop_, Json::parse(R"({"symbol":"grab","args":[]})"), "action"), "action.args",
              "'grab' takes 1 arguments");
}

TEST_F(JsonMappingTest, BadRelation) {
  Json j = RuleSetJson();
  j["rules"][0]["context"][0]["relation"] = "!=";
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[0].relation", "unknown relation '!='");
}

TEST_F(JsonMappingTest, MissingValue) {
  Json j = RuleSetJson();
  j["rules"][0]["context"][2].erase("value");
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[2].value", "missing for relation '<='");
  j = RuleSetJson();
  j["rules"][0]["context"][0]["value"] = 1;
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].context[0].value", "relation 'true' takes no value");
  ExpectError(StateFromJson(desktop_, Json::parse(R"({"atoms":[],"values":[{"symbol":"size","args":[65]}]})"), "pre"),
              "pre.values[0].value", "missing");
}

TEST_F(JsonMappingTest, MissingMember) {
  Json j = RuleSetJson();
  j["rules"][0].erase("outcomes");
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].outcomes", "missing");
  ExpectError(RuleSetFromJson(desktop_, Json::object()), "rules", "missing");
  j = RuleSetJson();
  j["rules"][0]["outcomes"][0].erase("changes");
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0].outcomes[0].changes", "missing");
}

TEST_F(JsonMappingTest, MeaninglessRule) {
  // Well-formed JSON, but the outcome uses a variable nothing binds: the rule's path.
  Json j = RuleSetJson();
  j["rules"][0]["outcomes"][0]["changes"][0]["args"] = Json::array({"Z"});
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0]", "outcome variable Z");
  j = RuleSetJson();
  j["rules"][0]["noise"] = 0.5;
  ExpectError(RuleSetFromJson(desktop_, j), "rules[0]", "sum to 1.3");
  j = RuleSetJson();
  j["default_rule"]["noise"] = 1.5;
  ExpectError(RuleSetFromJson(desktop_, j), "default_rule.noise", "must be in [0, 1]");
  j = RuleSetJson();
  j["default_rule"]["no_change"] = 0.5;
  ExpectError(RuleSetFromJson(desktop_, j), "default_rule", "no_change + noise must be 1");
}

TEST_F(JsonMappingTest, StateAndExperienceErrors) {
  ExpectError(StateFromJson(desktop_, Json::parse(R"({"atoms":[{"symbol":"clear","args":[65]}]})"), "pre"),
              "pre.atoms[0].symbol", "not a primitive predicate");
  ExpectError(StateFromJson(desktop_, Json::parse(R"({"atoms":[{"symbol":"size","args":[65]}]})"), "pre"),
              "pre.atoms[0].symbol", "not a primitive predicate");
  ExpectError(StateFromJson(desktop_, Json::parse(R"({"atoms":[],"values":[{"symbol":"height","args":[65],"value":1}]})"),
                            "pre"),
              "pre.values[0].symbol", "not a primitive function");
  ExpectError(StateFromJson(desktop_, Json::parse(R"({"atoms":[],"objects":[1,"2"]})"), "pre"), "pre.objects[1]",
              "expected an integer");
  const Json pre = Json::parse(R"({"atoms":[]})");
  ExpectError(ExperienceFromJson(desktop_, {{"pre", pre}, {"action", Json::parse(R"({"symbol":"on","args":[1,2]})")}, {"post", pre}},
                                 "experiences[3]"),
              "experiences[3].action.symbol", "'on' is not an action");
  ExpectError(ExperienceFromJson(desktop_,
                                 {{"pre", pre}, {"action", Json::parse(R"({"symbol":"grab","args":[1]})")}, {"post", pre}, {"weight", 0}},
                                 "e"),
              "e.weight", "must be positive");
  ExpectError(ExperiencesFromJson(desktop_, Json::object(), "experiences"), "experiences", "expected an array");
}

TEST_F(JsonMappingTest, VocabularyErrorsNameTheSymbol) {
  ExpectError(VocabularyFromJson(Json::parse(R"js({"symbols":[{"name":"on","arity":2,"kind":"primitive"},
      {"name":"clear","arity":1,"kind":"conjunction","definition":"All Y -above(Y X)"}]})js")),
              "symbols[1]", "unknown symbol 'above'", ErrorCode::kParseError);
  ExpectError(VocabularyFromJson(Json::parse(R"({"symbols":[{"name":"on","arity":9,"kind":"primitive"}]})")),
              "symbols[0].arity", "must be at most 4");
  ExpectError(VocabularyFromJson(Json::parse(R"({"symbols":[{"name":"on","arity":2,"kind":"primitive","colour":1}]})")),
              "symbols[0].colour", "unknown member 'colour'");
  ExpectError(VocabularyFromJson(Json::parse(R"({"symbols":[{"name":"o n","arity":2,"kind":"primitive"}]})")),
              "symbols[0]", "bad name, kind or range");
  ExpectError(VocabularyFromJson(Json::parse(R"({"symbols":[{"name":"on","arity":2,"kind":"primitive","definition":"x\ny"}]})")),
              "symbols[0].definition", "must be one line");
  ExpectError(VocabularyFromJson(Json::parse(R"({"symbols":[{"name":"on","arity":2}]})")), "symbols[0].kind", "missing");
}

TEST_F(JsonMappingTest, VocabularyErrorMessagesNameTheSymbolNotALine) {
  auto r = VocabularyFromJson(Json::parse(R"js([{"name":"on","arity":2,"kind":"primitive"},
      {"name":"block","arity":1,"kind":"primitive"},
      {"name":"clear","arity":1,"kind":"conjunction","definition":"All Y -on(Y X"}])js"),
                              "world.symbols");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field(), "world.symbols[2]");
  EXPECT_EQ(r.error().message().rfind("world.symbols[2]:", 0), 0u) << r.error().message();
  EXPECT_NE(r.error().message().find("unclosed parenthesis"), std::string::npos) << r.error().message();
}

TEST_F(JsonMappingTest, IntegerSetValuesCoverTheRangeOfTheSymbolsFile) {
  // Found by tests/fuzz/fuzz_symbols: the symbols file accepts any int, so JSON must too.
  const Vocabulary v = testing::MustParseSymbols("big 1 primitive integer_set [-2147483648,1,2147483647]\n");
  ExpectRoundTrip(v, ToJson(v), [](const Json& x) { return VocabularyFromJson(x); });
  ExpectError(VocabularyFromJson(Json::parse(R"([{"name":"f","arity":1,"kind":"primitive","range":"integer_set",
      "values":[1,2147483648]}])")),
              "symbols[0].values[1]", "must be at most 2147483647");
}

TEST_F(JsonMappingTest, LargeVocabularyParsesInLinearTime) {
  // 20000 symbols: a parse per prefix (quadratic) takes minutes; one parse takes milliseconds.
  Json symbols = Json::array();
  for (int i = 0; i < 20000; ++i) symbols.push_back({{"name", "p" + std::to_string(i)}, {"arity", 1}, {"kind", "primitive"}});
  const auto start = std::chrono::steady_clock::now();
  ASSERT_OK_AND_ASSIGN(Vocabulary v, VocabularyFromJson(Json{{"symbols", symbols}}));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(v.size(), 20000u);
  EXPECT_LT(seconds, 5.0);
  // An error in the last symbol still names it.
  symbols.push_back({{"name", "p0"}, {"arity", 1}, {"kind", "primitive"}});
  ExpectError(VocabularyFromJson(Json{{"symbols", symbols}}), "symbols[20000]", "defined twice");
}

TEST_F(JsonMappingTest, ScoreErrorAndNumber) {
  ASSERT_OK_AND_ASSIGN(prada::ExperienceFile f, prada::ReadExperiences(desktop_, DataPath("desktop/data.dat")));
  ASSERT_OK_AND_ASSIGN(RuleSet rs, prada::ReadRules(desktop_, DataPath("desktop/libprada_learned_rules.dat")));
  ASSERT_OK_AND_ASSIGN(auto prepared, PrepareAll(desktop_, f.experiences));
  const Json j = ToJson(ScoreRuleSet(rs, prepared, ScoreParameters{}), prepared.size());
  EXPECT_EQ(j["score"], -108.31685954593848);
  EXPECT_EQ(j["penalty"], 5.0);
  EXPECT_EQ(j["experiences"], 29);
  EXPECT_EQ(j["rules"], 4);
  EXPECT_EQ(j["coverage"][0], Json::parse(R"({"rule":1,"experiences":14,"weight":14.0})"));
  EXPECT_EQ(j["coverage"][3]["rule"], "default");
  EXPECT_EQ(Number(std::numeric_limits<double>::infinity()), Json(nullptr));
  EXPECT_EQ(Number(-std::numeric_limits<double>::infinity()), Json(nullptr));
  EXPECT_EQ(Number(2.5), Json(2.5));
  EXPECT_EQ(ErrorJson(Error::InvalidArgument("bad", "rules[0]")),
            Json::parse(R"({"error":{"code":"invalid_argument","message":"bad","field":"rules[0]"}})"));
  EXPECT_EQ(ErrorJson(Error::NotFound("gone"))["error"]["field"], Json(nullptr));
}

}  // namespace
}  // namespace rulelab::api
