// Golden images: three desk scenes rendered at 320x240 and compared with the PNGs committed in
// tests/render/golden/ within a small tolerance (render_test_support.h).
//
// To accept a deliberate change of the look, regenerate them and review the new images:
//   RULELAB_UPDATE_GOLDEN=1 build-render/tests/render/rulelab_render_tests --gtest_filter='GoldenTest.*'
// A failing comparison writes the image it got next to the test binary (golden_actual_*.png).
#include <functional>
#include <ostream>

#include "tests/render/render_test_support.h"
#include "tests/render/scenes.h"

namespace rulelab::render {
namespace {

using testing::CompareImages;
using testing::ImageDiff;
using testing::SharedRenderer;

struct GoldenCase {
  const char* name;
  std::function<Scene()> scene;
  Camera camera;
};

// Names the case in test output instead of dumping its bytes.
void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

// Cameras close enough that the objects fill the picture: at 320x240 a block is 20 to 30
// pixels wide, so that a small change to one object shows in hundreds of pixels.
const GoldenCase kCases[] = {
    {"tower_front", testing::TowerScene, Camera{0.0f, 25.0f, 0.9f, {0.0f, 0.05f, 0.08f}, 40.0f}},
    // From the front left, looking down into the open box.
    {"boxes_closeup", testing::BoxesScene, Camera{-35.0f, 45.0f, 1.0f, {0.0f, 0.0f, 0.05f}, 40.0f}},
    // Low and from the front, between the fingers.
    {"gripper_front", testing::GripperScene, Camera{-25.0f, 15.0f, 0.8f, {0.0f, 0.0f, 0.15f}, 40.0f}},
};

std::string GoldenPath(const std::string& name) {
  return std::string(RULELAB_SOURCE_DIR) + "/tests/render/golden/" + name + ".png";
}

Image RenderCase(const GoldenCase& c, const Scene& scene) {
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.camera = c.camera;
  auto frame = SharedRenderer().Render(scene, o);
  EXPECT_TRUE(frame.ok()) << frame.error().message();
  return frame.ok() ? std::move(frame->image) : Image{};
}

// The golden image of `name`, or nullopt (with a test failure) when it is missing or unreadable.
std::optional<Image> LoadGolden(const std::string& name) {
  const auto bytes = testing::ReadFile(GoldenPath(name));
  if (!bytes) {
    ADD_FAILURE() << "missing golden image " << GoldenPath(name) << "; create it with RULELAB_UPDATE_GOLDEN=1";
    return std::nullopt;
  }
  auto image = DecodePng(*bytes);
  if (!image.ok()) {
    ADD_FAILURE() << GoldenPath(name) << ": " << image.error().message();
    return std::nullopt;
  }
  return std::move(image).value();
}

class GoldenTest : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(GoldenTest, MatchesTheCommittedImage) {
  const GoldenCase& c = GetParam();
  const Image image = RenderCase(c, c.scene());
  ASSERT_FALSE(image.rgb.empty());
  ASSERT_OK_AND_ASSIGN(const std::string png, EncodePng(image));
  if (testing::UpdateGoldens()) {
    ASSERT_TRUE(testing::WriteFile(GoldenPath(c.name), png)) << GoldenPath(c.name);
    GTEST_SKIP() << "wrote " << GoldenPath(c.name);
  }
  const std::optional<Image> golden = LoadGolden(c.name);
  ASSERT_TRUE(golden.has_value());
  const ImageDiff d = CompareImages(image, *golden, testing::kGoldenThreshold);
  if (!testing::WithinGoldenTolerance(d, image)) {
    const std::string actual = std::string(RULELAB_RENDER_TEST_OUTPUT_DIR) + "/golden_actual_" + c.name + ".png";
    testing::WriteFile(actual, png);
    ADD_FAILURE() << c.name << ": " << d.differing_pixels << " pixels differ by more than "
                  << testing::kGoldenThreshold << " levels (largest difference " << d.max_channel_difference
                  << "); got " << actual;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenTest, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<GoldenCase>& info) { return std::string(info.param.name); });

// The tolerance is not so loose that real regressions pass: small changes to a golden scene
// fail the comparison.
TEST(GoldenToleranceTest, CatchesSmallChanges) {
  if (testing::UpdateGoldens()) GTEST_SKIP() << "goldens are being rewritten";
  const GoldenCase& c = kCases[0];
  const std::optional<Image> golden = LoadGolden(c.name);
  ASSERT_TRUE(golden.has_value());
  const auto fails = [&](const Scene& changed, const char* what) {
    const Image image = RenderCase(c, changed);
    const ImageDiff d = CompareImages(image, *golden, testing::kGoldenThreshold);
    EXPECT_FALSE(testing::WithinGoldenTolerance(d, image)) << what << ": only " << d.differing_pixels << " pixels differ";
  };
  Scene moved = c.scene();
  moved.parts.back().position[0] += 0.01f;  // the lone block, 1 cm to the right
  fails(moved, "block moved by 1 cm");
  Scene recoloured = c.scene();
  for (ScenePart& p : recoloured.parts)
    if (p.object == 64) p.colour = PaletteColour(0);  // the yellow ball turns orange
  fails(recoloured, "ball recoloured");
  Scene turned = c.scene();
  turned.parts.back().rotation = testing::AxisAngle(0, 0, 1, 30);  // the lone block turned 10 degrees more
  fails(turned, "block turned by 10 degrees");
}

}  // namespace
}  // namespace rulelab::render
