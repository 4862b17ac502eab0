// Helpers for the renderer's tests: a renderer shared by the tests of one process, files, and
// image comparison with a tolerance.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "render/png.h"
#include "render/renderer.h"
#include "test_support.h"

namespace rulelab::render::testing {

// One renderer for every test of the process: creating one costs a context, shader
// compilation and two warm-up frames. gtest runs the tests of a process one at a time, so
// sharing it keeps to the renderer's one-thread-at-a-time contract.
inline Renderer& SharedRenderer() {
  static std::unique_ptr<Renderer> renderer = [] {
    auto r = Renderer::Create();
    if (!r.ok()) {
      ADD_FAILURE() << "Renderer::Create: " << r.error().message();
      std::abort();  // every test of this binary needs it
    }
    return std::move(r).value();
  }();
  return *renderer;
}

inline std::optional<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline bool WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  return bool(out);
}

inline bool UpdateGoldens() {
  const char* v = std::getenv("RULELAB_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

// How two images of the same size differ: the pixels whose largest channel difference exceeds
// `threshold`, and the largest channel difference of all.
struct ImageDiff {
  size_t differing_pixels = 0;
  int max_channel_difference = 0;
};

inline ImageDiff CompareImages(const Image& a, const Image& b, int threshold) {
  ImageDiff d;
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  if (a.rgb.size() != b.rgb.size()) {
    d.differing_pixels = size_t(-1);
    return d;
  }
  for (size_t i = 0; i < a.rgb.size(); i += 3) {
    int worst = 0;
    for (size_t c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c])));
    d.max_channel_difference = std::max(d.max_channel_difference, worst);
    if (worst > threshold) ++d.differing_pixels;
  }
  return d;
}

// The golden tolerance: llvmpipe gives bit-identical frames on one machine; on another CPU its
// code generator may round a little differently along edges. A pixel counts as different when
// a channel is off by more than 8 levels, and at most 0.1 % of the pixels may be different
// (77 at 320x240). That is tight enough that moving a block by 1 cm or changing one object's
// colour fails (GoldenTest.ToleranceCatchesSmallChanges).
inline constexpr int kGoldenThreshold = 8;
inline constexpr double kGoldenMaxFraction = 0.001;

inline bool WithinGoldenTolerance(const ImageDiff& d, const Image& image) {
  return double(d.differing_pixels) <= kGoldenMaxFraction * double(image.width) * double(image.height);
}

// The pixel at (x, y) of an image, as (r, g, b).
inline std::array<int, 3> Pixel(const Image& image, int x, int y) {
  const size_t i = (size_t(y) * image.width + x) * 3;
  return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

}  // namespace rulelab::render::testing
