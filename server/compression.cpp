#include "server/compression.h"

#include <brotli/encode.h>
#include <zlib.h>

#include <optional>
#include <string_view>

namespace rulelab::server {

namespace {

// Whether `coding` is in an Accept-Encoding list with a q other than 0.
bool Accepts(std::string_view list, std::string_view coding) {
  while (!list.empty()) {
    const size_t comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
    const size_t semi = item.find(';');
    std::string_view name = item.substr(0, semi);
    while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
    while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
    if (name != coding) continue;
    if (semi == std::string_view::npos) return true;
    const std::string_view params = item.substr(semi + 1);
    const size_t q = params.find("q=");
    if (q == std::string_view::npos) return true;
    const std::string_view value = params.substr(q + 2);
    return !(value.substr(0, 1) == "0" && value.find_first_of("123456789") == std::string_view::npos);
  }
  return false;
}

bool Compressible(const std::string& type) {
  return type.rfind("text/", 0) == 0 || type.rfind("application/json", 0) == 0 ||
         type.rfind("application/yaml", 0) == 0 || type.rfind("application/javascript", 0) == 0 ||
         type.rfind("image/svg+xml", 0) == 0;
}

std::optional<std::string> Brotli(const std::string& in) {
  std::string out(BrotliEncoderMaxCompressedSize(in.size()), '\0');
  size_t size = out.size();
  if (out.empty() || !BrotliEncoderCompress(kBrotliQuality, BROTLI_DEFAULT_WINDOW, BROTLI_MODE_TEXT, in.size(),
                                            reinterpret_cast<const uint8_t*>(in.data()), &size,
                                            reinterpret_cast<uint8_t*>(out.data()))) {
    return std::nullopt;
  }
  out.resize(size);
  return out;
}

std::optional<std::string> Gzip(const std::string& in) {
  z_stream z{};
  // 15 + 16: a gzip header, not zlib's.
  if (deflateInit2(&z, kGzipLevel, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) return std::nullopt;
  std::string out(deflateBound(&z, static_cast<uLong>(in.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) return std::nullopt;
  return out;
}

}  // namespace

void CompressResponse(const std::string& accept_encoding, httplib::Response& res) {
  if (res.body.size() < kMinCompressBytes || res.has_header("Content-Encoding")) return;
  if (!Compressible(res.get_header_value("Content-Type"))) return;
  std::optional<std::string> packed;
  const char* coding = nullptr;
  if (Accepts(accept_encoding, "br")) {
    packed = Brotli(res.body);
    coding = "br";
  } else if (Accepts(accept_encoding, "gzip")) {
    packed = Gzip(res.body);
    coding = "gzip";
  }
  res.set_header("Vary", "Accept-Encoding");
  if (!packed || packed->size() >= res.body.size()) return;
  res.body = std::move(*packed);
  res.set_header("Content-Encoding", coding);
}

}  // namespace rulelab::server
