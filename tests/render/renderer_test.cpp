// The renderer: option and scene validation (errors, never crashes), determinism, what a frame
// shows, and label anchors.
#include "render/renderer.h"

#include <climits>
#include <limits>

#include "tests/render/render_test_support.h"
#include "tests/render/scenes.h"

namespace rulelab::render {
namespace {

using testing::AddBlock;
using testing::AddBox;
using testing::AddTable;
using testing::Cuboid;
using testing::Pixel;
using testing::SharedRenderer;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

RenderOptions Options(const Scene& scene, const std::string& preset, int width = 320, int height = 240) {
  RenderOptions o;
  o.width = width;
  o.height = height;
  o.camera = CameraPreset(preset, scene).value();
  return o;
}

const LabelAnchor& AnchorOf(const Frame& frame, ObjectId id) {
  for (const LabelAnchor& a : frame.anchors)
    if (a.id == id) return a;
  ADD_FAILURE() << "no anchor for object " << id;
  static const LabelAnchor kNone;
  return kNone;
}

// A table with one block at (x, y) in the palette's blue (0, 0.447, 0.698).
Scene OneBlock(float x = 0, float y = 0) {
  Scene s;
  AddTable(s, 60);
  AddBlock(s, 61, x, y, 0, PaletteColour(4));
  return s;
}

bool IsBlue(const std::array<int, 3>& p) { return p[2] > p[0] + 60 && p[2] > p[1] + 20; }

// ---- Validation ----------------------------------------------------------------------------

TEST(RendererTest, SizesOutsideTheRangeAreErrorsNamingTheField) {
  Renderer& r = SharedRenderer();
  const Scene scene = OneBlock();
  const auto field = [&](int w, int h) {
    RenderOptions o = Options(scene, "front", w, h);
    auto f = r.Render(scene, o);
    EXPECT_FALSE(f.ok()) << w << "x" << h;
    if (f.ok()) return std::string();
    EXPECT_EQ(f.error().code(), ErrorCode::kInvalidArgument);
    return f.error().field();
  };
  EXPECT_EQ(field(63, 240), "width");
  EXPECT_EQ(field(1921, 240), "width");
  EXPECT_EQ(field(0, 240), "width");
  EXPECT_EQ(field(-640, 240), "width");
  EXPECT_EQ(field(INT_MAX, 240), "width");
  EXPECT_EQ(field(320, 63), "height");
  EXPECT_EQ(field(320, 1081), "height");
  EXPECT_EQ(field(320, INT_MIN), "height");
  // Bad camera values come back as errors too, and the renderer still works afterwards.
  RenderOptions o = Options(scene, "front");
  o.camera.distance = 0;
  auto f = r.Render(scene, o);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().field(), "camera.distance");
  o.camera.distance = 2;
  o.camera.elevation_deg = kNaN;
  EXPECT_FALSE(r.Render(scene, o).ok());
  ASSERT_OK(r.Render(scene, Options(scene, "front")));
}

TEST(RendererTest, RendersTheSmallestAndLargestSizes) {
  Renderer& r = SharedRenderer();
  const Scene scene = testing::ThesisScene();
  for (auto [w, h] : {std::pair{64, 64}, {1920, 1080}, {1920, 64}, {64, 1080}}) {
    ASSERT_OK_AND_ASSIGN(const Frame f, r.Render(scene, Options(scene, "front", w, h)));
    EXPECT_EQ(f.image.width, w);
    EXPECT_EQ(f.image.height, h);
    EXPECT_EQ(f.image.rgb.size(), size_t(w) * h * 3);
  }
}

TEST(RendererTest, InvalidScenesAreErrors) {
  Renderer& r = SharedRenderer();
  const Scene good = OneBlock();
  const RenderOptions o = Options(good, "front");
  const auto expect_scene_error = [&](const Scene& s, const char* what) {
    auto f = r.Render(s, o);
    ASSERT_FALSE(f.ok()) << what;
    EXPECT_EQ(f.error().code(), ErrorCode::kInvalidArgument) << what;
    EXPECT_EQ(f.error().field(), "scene") << what;
  };
  Scene s = good;
  s.parts[1].position[2] = kNaN;
  expect_scene_error(s, "NaN position");
  s = good;
  s.parts.back().size[0] = -0.06f;
  expect_scene_error(s, "negative size");
  s = good;
  s.parts.back().rotation = {0, 0, 0, 0};
  expect_scene_error(s, "zero rotation");
  s = good;
  s.parts.back().colour = {kNaN, 0, 0};
  expect_scene_error(s, "NaN colour");
  s = good;
  s.objects.back().anchor = {0, std::numeric_limits<float>::infinity(), 0};
  expect_scene_error(s, "infinite anchor");
  s = good;
  s.parts.resize(kMaxSceneParts + 1, good.parts.back());
  expect_scene_error(s, "too many parts");
  s.parts.resize(kMaxSceneParts);
  ASSERT_OK(r.Render(s, o));
}

TEST(RendererTest, EmptySceneShowsGroundAndBackground) {
  Scene empty;
  RenderOptions o;
  o.camera.elevation_deg = 5;  // the top of the view is 15 degrees above the horizon
  ASSERT_OK_AND_ASSIGN(const Frame f, SharedRenderer().Render(empty, o));
  EXPECT_TRUE(f.anchors.empty());
  // The top-left corner is sky: the background colour (0.86, 0.88, 0.91).
  const auto sky = Pixel(f.image, 0, 0);
  EXPECT_NEAR(sky[0], 219, 1);
  EXPECT_NEAR(sky[1], 224, 1);
  EXPECT_NEAR(sky[2], 232, 1);
  // The bottom middle is the ground plane, darker and warmer than the sky.
  const auto ground = Pixel(f.image, f.image.width / 2, f.image.height - 1);
  EXPECT_LT(ground[2], sky[2] - 20);
  EXPECT_GE(ground[0], ground[2]);
}

// ---- Determinism ---------------------------------------------------------------------------

TEST(RendererTest, SameSceneAndOptionsGiveIdenticalImages) {
  Renderer& r = SharedRenderer();
  const Scene desk = testing::ThesisScene();
  const Scene boxes = testing::BoxesScene();
  ASSERT_OK_AND_ASSIGN(const Frame first, r.Render(desk, Options(desk, "front")));
  // Another scene and size in between leave nothing behind.
  ASSERT_OK(r.Render(boxes, Options(boxes, "top", 640, 480)));
  ASSERT_OK_AND_ASSIGN(const Frame second, r.Render(desk, Options(desk, "front")));
  EXPECT_EQ(first.image, second.image);
  EXPECT_EQ(first.anchors, second.anchors);
  // A second renderer (another context) gives the same image.
  ASSERT_OK_AND_ASSIGN(auto other, Renderer::Create());
  ASSERT_OK_AND_ASSIGN(const Frame third, other->Render(desk, Options(desk, "front")));
  EXPECT_EQ(first.image, third.image);
}

TEST(RendererTest, RotationsAreNormalised) {
  Scene scene = testing::TowerScene();
  ASSERT_OK_AND_ASSIGN(const Frame unit, SharedRenderer().Render(scene, Options(scene, "front")));
  for (ScenePart& p : scene.parts)
    for (float& c : p.rotation) c *= 3.0f;
  ASSERT_OK_AND_ASSIGN(const Frame scaled, SharedRenderer().Render(scene, Options(scene, "front")));
  const auto d = testing::CompareImages(unit.image, scaled.image, 2);
  EXPECT_EQ(d.differing_pixels, 0u);
}

// ---- What a frame shows --------------------------------------------------------------------

TEST(RendererTest, ObjectsCastShadowsAwayFromTheSun) {
  // Probe points on the table on either side of a 6 cm block at the origin. The sun is at the
  // front left (-x, -y) about 55 degrees up, so the shadow falls 3 to 6 cm to the back right.
  // The probes are objects of their own: their anchors say where they are in the picture.
  Scene scene = OneBlock();
  scene.objects.push_back({901, "probe", {0.045f, 0.05f, 0.0f}});
  scene.objects.push_back({902, "probe", {-0.045f, -0.05f, 0.0f}});
  ASSERT_OK_AND_ASSIGN(const Frame f, SharedRenderer().Render(scene, Options(scene, "top", 640, 480)));
  const LabelAnchor& shadowed = AnchorOf(f, 901);
  const LabelAnchor& lit = AnchorOf(f, 902);
  ASSERT_TRUE(shadowed.visible && lit.visible);
  const auto dark = Pixel(f.image, int(shadowed.x), int(shadowed.y));
  const auto bright = Pixel(f.image, int(lit.x), int(lit.y));
  for (int c = 0; c < 3; ++c) EXPECT_LT(dark[c], bright[c] - 40) << "channel " << c;
}

TEST(RendererTest, AFloorPartReplacesTheGroundPlane) {
  Scene scene = OneBlock();
  const RenderOptions o = Options(scene, "front");
  ASSERT_OK_AND_ASSIGN(const Frame plain, SharedRenderer().Render(scene, o));
  scene.parts.push_back(Cuboid(-1, "floor", {8, 8, 0.02f}, {0, 0, -0.75f}, {0.1f, 0.6f, 0.2f}));
  ASSERT_OK_AND_ASSIGN(const Frame floored, SharedRenderer().Render(scene, o));
  // Below the table, between its legs, the floor shows: green instead of the default grey.
  const auto was = Pixel(plain.image, o.width / 2, o.height - 3);
  const auto now = Pixel(floored.image, o.width / 2, o.height - 3);
  EXPECT_LT(std::abs(was[0] - was[1]), 10);
  EXPECT_GT(now[1], now[0] + 40);
}

// ---- Label anchors -------------------------------------------------------------------------

TEST(RendererTest, AnchorsFollowTheSceneObjects) {
  const Scene scene = testing::ThesisScene();
  ASSERT_OK_AND_ASSIGN(const Frame f, SharedRenderer().Render(scene, Options(scene, "front")));
  ASSERT_EQ(f.anchors.size(), scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) EXPECT_EQ(f.anchors[i].id, scene.objects[i].id);
}

TEST(RendererTest, AnchorInViewIsVisibleWhereItsObjectIsDrawn) {
  // From the top, a block under the camera's target is labelled at the image centre, and the
  // pixel there is the block's top face.
  const Scene centred = OneBlock();
  ASSERT_OK_AND_ASSIGN(const Frame top, SharedRenderer().Render(centred, Options(centred, "top")));
  const LabelAnchor& a = AnchorOf(top, 61);
  EXPECT_TRUE(a.visible);
  EXPECT_NEAR(a.x, 160.0f, 1.0f);
  EXPECT_NEAR(a.y, 120.0f, 1.0f);
  EXPECT_TRUE(IsBlue(Pixel(top.image, int(a.x), int(a.y))));
  // From the front, off-centre: still on the block, and left of and below the centre.
  const Scene aside = OneBlock(-0.2f, -0.15f);
  ASSERT_OK_AND_ASSIGN(const Frame front, SharedRenderer().Render(aside, Options(aside, "front")));
  const LabelAnchor& b = AnchorOf(front, 61);
  EXPECT_TRUE(b.visible);
  EXPECT_LT(b.x, 150.0f);
  EXPECT_GT(b.y, 120.0f);
  EXPECT_TRUE(IsBlue(Pixel(front.image, int(b.x), int(b.y) + 1)));
}

TEST(RendererTest, AnchorInsideAClosedBoxIsHidden) {
  const Scene scene = testing::BoxesScene();
  ASSERT_OK_AND_ASSIGN(const Frame f, SharedRenderer().Render(scene, Options(scene, "top")));
  EXPECT_TRUE(AnchorOf(f, 70).visible);   // the open box
  EXPECT_TRUE(AnchorOf(f, 71).visible);   // the block in it
  EXPECT_FALSE(AnchorOf(f, 72).visible);  // the closed box: its top is under the ball
  EXPECT_FALSE(AnchorOf(f, 73).visible);  // the block in the closed box
  EXPECT_TRUE(AnchorOf(f, 74).visible);   // the ball on its lid
  // Hidden is not off-screen: the hidden block projects inside the image.
  const LabelAnchor& hidden = AnchorOf(f, 73);
  EXPECT_GE(hidden.x, 0);
  EXPECT_LT(hidden.x, 320);
}

TEST(RendererTest, AnchorBehindAWallIsHidden) {
  Scene scene = OneBlock();
  const RenderOptions o = Options(scene, "front");
  ASSERT_OK_AND_ASSIGN(const Frame open, SharedRenderer().Render(scene, o));
  EXPECT_TRUE(AnchorOf(open, 61).visible);
  // A board between the camera and the block, on the table 15 cm in front of it.
  scene.parts.push_back(Cuboid(99, "block", {0.4f, 0.02f, 0.3f}, {0, -0.15f, 0.15f}, PaletteColour(5)));
  ASSERT_OK_AND_ASSIGN(const Frame walled, SharedRenderer().Render(scene, o));
  const LabelAnchor& a = AnchorOf(walled, 61);
  EXPECT_FALSE(a.visible);
  EXPECT_EQ(a.x, AnchorOf(open, 61).x);  // the projection itself does not change
}

TEST(RendererTest, AnchorsOutOfViewOrBehindTheCameraAreNotVisible) {
  const Scene scene = testing::TowerScene();
  RenderOptions o = Options(scene, "front");
  o.camera.target = {3, 0, 0};  // looking well to the right of the table
  o.camera.distance = 1;
  ASSERT_OK_AND_ASSIGN(const Frame away, SharedRenderer().Render(scene, o));
  for (const LabelAnchor& a : away.anchors) {
    EXPECT_FALSE(a.visible) << a.id;
    EXPECT_LT(a.x, 0) << a.id;
  }
  // The eye 0.8 m beyond the table's back edge, looking away from the table (+y).
  o.camera = Camera{};
  o.camera.target = {0, 1.5f, 0.3f};
  o.camera.elevation_deg = 0;
  o.camera.distance = 0.3f;
  ASSERT_OK_AND_ASSIGN(const Frame behind, SharedRenderer().Render(scene, o));
  for (const LabelAnchor& a : behind.anchors) {
    EXPECT_FALSE(a.visible) << a.id;
    EXPECT_EQ(a.x, 0) << a.id;
    EXPECT_EQ(a.y, 0) << a.id;
  }
}

}  // namespace
}  // namespace rulelab::render
