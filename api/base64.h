// Base64 (RFC 4648, with padding): how binary data, e.g. the PNG frames of a replay, travels
// inside JSON.
#pragma once

#include <string>
#include <string_view>

namespace rulelab::api {

std::string Base64(std::string_view bytes);

}  // namespace rulelab::api
