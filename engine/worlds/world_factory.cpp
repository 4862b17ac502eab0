#include "engine/worlds/world_factory.h"

#include "engine/world/desk/builtins.h"
#include "engine/world/desk/desk_world.h"
#include "engine/world/ppddl_world.h"

namespace rulelab {

namespace {

Result<WorldFactory> DeskFactory(const DeskWorldSpec& spec) {
  auto scenario = std::make_shared<const desk::ScenarioDescription>(spec.scenario);
  std::shared_ptr<const Vocabulary> vocabulary = desk::DeskVocabulary();
  // Fail now, not in every run, if the world cannot be made.
  RULELAB_RETURN_IF_ERROR(desk::DeskWorld::Create(*scenario, vocabulary));
  return WorldFactory([scenario, vocabulary]() -> Result<std::unique_ptr<World>> {
    RULELAB_ASSIGN_OR_RETURN(std::unique_ptr<desk::DeskWorld> world, desk::DeskWorld::Create(*scenario, vocabulary));
    return std::unique_ptr<World>(std::move(world));
  });
}

Result<RulesWorldDescription> LoadRules(const RulesWorldSpec& spec) {
  if (spec.source == RulesWorldSpec::Source::kFiles) return LoadRulesWorld(spec.symbols, spec.rules, spec.state);
  auto d = ParseRulesWorld(spec.symbols, spec.rules, spec.state, spec.label);
  if (!d.ok()) return Error::InvalidArgument(d.error().message(), spec.label);
  return d;
}

Result<WorldFactory> RulesFactory(const RulesWorldSpec& spec) {
  RULELAB_ASSIGN_OR_RETURN(RulesWorldDescription d, LoadRules(spec));
  d.noise = spec.noise;
  auto description = std::make_shared<const RulesWorldDescription>(std::move(d));
  return WorldFactory([description]() -> Result<std::unique_ptr<World>> {
    return std::unique_ptr<World>(std::make_unique<RulesWorld>(*description));
  });
}

Result<PpddlWorld> LoadPpddl(const PpddlWorldSpec& spec) {
  if (spec.source == PpddlWorldSpec::Source::kFiles) return LoadPpddlWorld(spec.domain, spec.problem);
  auto model = ppddl::ParseModel(spec.domain, spec.problem, spec.label + ".domain", spec.label + ".problem");
  if (!model.ok()) return Error::InvalidArgument(model.error().message(), spec.label);
  return MakePpddlWorld(std::move(model).value());
}

Result<WorldFactory> PpddlFactory(const PpddlWorldSpec& spec) {
  RULELAB_ASSIGN_OR_RETURN(PpddlWorld w, LoadPpddl(spec));
  auto description = std::make_shared<const RulesWorldDescription>(std::move(w.description));
  return WorldFactory([description]() -> Result<std::unique_ptr<World>> {
    return std::unique_ptr<World>(std::make_unique<RulesWorld>(*description));
  });
}

}  // namespace

Result<WorldFactory> MakeWorldFactory(const WorldSpec& spec) {
  if (const auto* desk = std::get_if<DeskWorldSpec>(&spec)) return DeskFactory(*desk);
  if (const auto* rules = std::get_if<RulesWorldSpec>(&spec)) return RulesFactory(*rules);
  if (const auto* ppddl = std::get_if<PpddlWorldSpec>(&spec)) return PpddlFactory(*ppddl);
  return Error::InvalidArgument("uploaded experiences are no world to act in", "kind");
}

}  // namespace rulelab
