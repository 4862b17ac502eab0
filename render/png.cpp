#include "render/png.h"

#include <png.h>

#include <csetjmp>

namespace rulelab::render {
namespace {

// Guards DecodePng's allocation against a header that claims an absurd size.
constexpr png_uint_32 kMaxDecodeSide = 16384;

void AppendToString(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void NoFlush(png_structp) {}

// libpng reports errors by longjmp to the setjmp in this function. Everything it owns that
// needs destroying lives outside (in `out` and the row pointers of the caller), so the jump
// skips no C++ destructor. Returns false on a libpng error.
bool WritePng(const Image& image, std::vector<png_bytep>& rows, std::string& out) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, AppendToString, NoFlush);
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

Result<std::string> EncodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0)
    return Error::InvalidArgument("image dimensions must be positive", "image");
  if (image.rgb.size() != size_t(image.width) * size_t(image.height) * 3)
    return Error::InvalidArgument("image pixel buffer does not match width x height x 3", "image");
  std::vector<png_bytep> rows(image.height);
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>(image.rgb.data() + size_t(y) * image.width * 3);  // libpng only reads
  std::string out;
  // Level-1 deflate of rendered frames comes to roughly a fifth of the raw size.
  out.reserve(image.rgb.size() / 4);
  if (!WritePng(image, rows, out)) return Error::Internal("libpng failed to encode the image");
  return out;
}

Result<Image> DecodePng(const std::string& png) {
  png_image decoder{};
  decoder.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&decoder, png.data(), png.size())) {
    const std::string message = decoder.message;
    png_image_free(&decoder);
    return Error::Parse("not a readable PNG: " + message);
  }
  if (decoder.width > kMaxDecodeSide || decoder.height > kMaxDecodeSide) {
    png_image_free(&decoder);
    return Error::Parse("PNG larger than 16384 x 16384 pixels");
  }
  decoder.format = PNG_FORMAT_RGB;
  Image image;
  image.width = int(decoder.width);
  image.height = int(decoder.height);
  image.rgb.resize(PNG_IMAGE_SIZE(decoder));
  if (!png_image_finish_read(&decoder, nullptr, image.rgb.data(), 0, nullptr)) {
    const std::string message = decoder.message;
    png_image_free(&decoder);
    return Error::Parse("not a readable PNG: " + message);
  }
  return image;
}

}  // namespace rulelab::render
