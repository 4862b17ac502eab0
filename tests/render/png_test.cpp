// PNG encoding and decoding: round trips, determinism, errors.
#include "render/png.h"

#include "test_support.h"

namespace rulelab::render {
namespace {

// An image with every channel varying, so that a swapped channel or a flipped row shows.
Image Pattern(int width, int height) {
  Image image{width, height, std::vector<uint8_t>(size_t(width) * height * 3)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      uint8_t* p = image.rgb.data() + (size_t(y) * width + x) * 3;
      p[0] = uint8_t(x * 7 + y);
      p[1] = uint8_t(y * 5);
      p[2] = uint8_t((x * y) ^ 0x5a);
    }
  return image;
}

TEST(PngTest, RoundTripKeepsEveryPixel) {
  for (auto [w, h] : {std::pair{1, 1}, {64, 64}, {333, 17}, {17, 333}}) {
    const Image image = Pattern(w, h);
    ASSERT_OK_AND_ASSIGN(const std::string png, EncodePng(image));
    ASSERT_OK_AND_ASSIGN(const Image decoded, DecodePng(png));
    EXPECT_EQ(decoded, image) << w << "x" << h;
    // Encode, decode, encode again: the same bytes.
    ASSERT_OK_AND_ASSIGN(const std::string again, EncodePng(decoded));
    EXPECT_EQ(again, png);
  }
}

TEST(PngTest, WritesAnEightBitRgbPngWithNoTimestamp) {
  ASSERT_OK_AND_ASSIGN(const std::string png, EncodePng(Pattern(40, 30)));
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(uint8_t(png[24]), 8);  // bit depth
  EXPECT_EQ(uint8_t(png[25]), 2);  // colour type: RGB
  EXPECT_EQ(png.find("tIME"), std::string::npos);
}

TEST(PngTest, RejectsInconsistentImages) {
  Image image = Pattern(10, 10);
  image.rgb.pop_back();
  auto r = EncodePng(image);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code(), ErrorCode::kInvalidArgument);
  EXPECT_FALSE(EncodePng(Image{0, 10, {}}).ok());
  EXPECT_FALSE(EncodePng(Image{-3, -3, {}}).ok());
}

TEST(PngTest, DecodeRejectsWhatIsNotAPng) {
  for (const std::string& bytes : {std::string(), std::string("not a png at all"), std::string("\x89PNG\r\n\x1a\n", 8)}) {
    auto r = DecodePng(bytes);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code(), ErrorCode::kParseError);
  }
  ASSERT_OK_AND_ASSIGN(const std::string png, EncodePng(Pattern(50, 50)));
  EXPECT_FALSE(DecodePng(png.substr(0, png.size() / 2)).ok());  // truncated in the image data
}

}  // namespace
}  // namespace rulelab::render
