// Response compression that costs less than it saves (issue 13, item 11).
//
// httplib 0.11.4 compresses every compressible body with brotli at its default quality (11)
// whenever the client accepts "br", as every browser does: a 10,000-step history took 3.3 s
// instead of 0.04 s. The server therefore hides Accept-Encoding from httplib and compresses
// here: bodies of at least kMinCompressBytes of a text type, with brotli at a low quality when
// accepted, else gzip; smaller bodies and PNGs go as they are. Figures: docs/reliability.md.
#pragma once

#include <httplib.h>

#include <cstddef>
#include <string>

namespace rulelab::server {

inline constexpr size_t kMinCompressBytes = 1024;
inline constexpr int kBrotliQuality = 4;   // 0..11; 4 is ~gzip's speed with a smaller result
inline constexpr int kGzipLevel = 6;       // zlib's default

// The header the client's Accept-Encoding is moved to before routing (App's request setup).
inline constexpr const char* kAcceptEncodingHeader = "X-Rulelab-Accept-Encoding";

// Compresses res.body in place per `accept_encoding` (the client's Accept-Encoding) when that
// pays, setting Content-Encoding and Vary. Leaves streamed (content provider) responses alone.
void CompressResponse(const std::string& accept_encoding, httplib::Response& res);

}  // namespace rulelab::server
