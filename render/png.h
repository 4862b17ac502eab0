// Images and their PNG encoding (libpng).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/result.h"

namespace rulelab::render {

// An 8-bit RGB image, rows from the top, no padding: pixel (x, y) is at rgb[3 * (y * width + x)].
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;

  bool operator==(const Image&) const = default;
};

// The image as a PNG file's bytes, with settings chosen for speed over size: zlib level 1 and
// the SUB filter on every row (about 2 ms at 640x480; docs/design.md §5.4). The output depends
// only on the pixels (no time stamp), so equal images give equal bytes.
// Fails with InvalidArgument when the dimensions are not positive or rgb.size() does not match.
// Thread-safe: shares no state between calls.
Result<std::string> EncodePng(const Image& image);

// Decodes a PNG file's bytes (any colour type or bit depth libpng reads) into 8-bit RGB,
// dropping alpha by compositing on black as libpng's simplified API does.
// Fails with ParseError when the bytes are not a PNG libpng can read or a side exceeds 16384
// pixels. Thread-safe.
Result<Image> DecodePng(const std::string& png);

}  // namespace rulelab::render
