// A rules world's factory for the tests that run experiments on one (engine/world/rules_world.h).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "engine/world/rules_world.h"

namespace rulelab {

// The factory of data/worlds/slippery with its declared noise, from `state` (state.dat: 6 blocks).
inline WorldFactory SlipperyFactory(const std::string& state = "state.dat") {
  const std::string dir = std::string(RULELAB_SOURCE_DIR) + "/data/worlds/slippery/";
  auto d = LoadRulesWorld(dir + "symbols.dat", dir + "rules.dat", dir + state);
  EXPECT_TRUE(d.ok());
  auto shared = std::make_shared<const RulesWorldDescription>(std::move(d).value());
  return [shared]() -> Result<std::unique_ptr<World>> {
    return std::unique_ptr<World>(std::make_unique<RulesWorld>(*shared));
  };
}

}  // namespace rulelab
