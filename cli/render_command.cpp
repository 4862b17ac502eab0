// rulelab render: a picture of the desk world after some random actions.
#include <cstdio>
#include <memory>

#include "api/json_mapping.h"
#include "api/world_spec.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "engine/experiment/experiment.h"
#include "engine/world/world_factory.h"
#include "render/renderer.h"

namespace rulelab::cli {

void AddRenderCommand(CLI::App& app) {
  struct Options {
    std::string scenario = "thesis", out, camera = "front";
    uint64_t seed = 1;
    int steps = 0;
    int width = 640, height = 480;
    bool labels = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("render", "render the desk world to a PNG after some random actions");
  cmd->add_option("--scenario", opt->scenario, "thesis, tower, balls, or a scenario file")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "seed (the same streams a session with this seed uses)")->capture_default_str();
  cmd->add_option("--steps", opt->steps, "random actions before the picture")->capture_default_str()->check(CLI::Range(0, 1000000));
  cmd->add_option("--width", opt->width, "pixels, 64 to 1920")->capture_default_str();
  cmd->add_option("--height", opt->height, "pixels, 64 to 1080")->capture_default_str();
  cmd->add_option("--camera", opt->camera, "front, top or side")->capture_default_str();
  cmd->add_option("--out", opt->out, "the PNG file to write")->required();
  cmd->add_flag("--labels", opt->labels, "print the objects' label anchors as JSON");
  cmd->callback([opt]() {
    const WorldFactory factory = OrExit(MakeWorldFactory(OrExit(api::ParseWorldSpec("desk:" + opt->scenario))));
    std::unique_ptr<World> world = OrExit(factory(), kExitFailure);
    Rng agent(RunSeed(opt->seed, 0)), physics(RunSeed(opt->seed, 1));
    for (int t = 0; t < opt->steps; ++t) OrExit(world->Step(world->RandomAction(agent), physics), kExitFailure);
    const std::optional<Scene> scene = world->SceneNow();
    if (!scene) throw Exit{kExitBadInput, "this world has no picture"};
    render::RenderOptions options;
    options.width = opt->width;
    options.height = opt->height;
    options.camera = OrExit(render::CameraPreset(opt->camera, *scene));
    OrExit(render::ValidateOptions(options));
    auto renderer = OrExit(render::Renderer::Create(), kExitFailure);
    const render::Frame frame = OrExit(renderer->Render(*scene, options), kExitFailure);
    WriteTextFile(opt->out, OrExit(render::EncodePng(frame.image), kExitFailure));
    if (opt->labels) {
      api::Json list = api::Json::array();
      for (const auto& a : frame.anchors) list.push_back({{"id", a.id}, {"x", a.x}, {"y", a.y}, {"visible", a.visible}});
      std::printf("%s\n", list.dump().c_str());
    } else {
      std::printf("wrote %dx%d %s view to %s\n", opt->width, opt->height, opt->camera.c_str(), opt->out.c_str());
    }
  });
}

}  // namespace rulelab::cli
