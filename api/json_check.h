// The one set of helpers with which api/ reads JSON strictly. For api/*.cpp only: everything
// else reads JSON through the typed FromJson functions of api/.
//
// Paths are JSON paths of members ("rules[2].context[0].symbol"); every error is
// kInvalidArgument with field() = the path, and a message "<path>: <what is wrong>". An error
// about the whole document (empty path) names it `whole` in its message ("body: expected an
// object"), with an empty field().
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/core/result.h"

namespace rulelab::api {

using Json = nlohmann::json;

namespace check {

// "path.key" ("key" for the empty path) and "path[i]".
std::string Member(const std::string& path, const std::string& key);
std::string Index(const std::string& path, size_t i);

Error Bad(const std::string& path, const std::string& what, const char* whole = "body");

// j is an object whose members are all in `allowed` and include every one of `required`.
Status CheckObject(const Json& j, const std::string& path, std::initializer_list<const char*> allowed,
                   std::initializer_list<const char*> required = {}, const char* whole = "body");

Result<std::string> GetString(const Json& j, const std::string& path);
Result<bool> GetBool(const Json& j, const std::string& path);            // "expected true or false"
Result<double> GetNumber(const Json& j, const std::string& path);         // finite
// An integer in [lo, hi] ("must be at most hi" for a larger one, "must be in [lo, hi]" else).
Result<long long> GetInteger(const Json& j, const std::string& path, long long lo, long long hi);
// A non-negative integer of at most `max`.
Result<uint64_t> GetUnsigned(const Json& j, const std::string& path, uint64_t max = UINT64_MAX);
Result<const Json*> GetArray(const Json& j, const std::string& path);

// The limits every JSON text is parsed under (requests and stored records alike). Deeper
// nesting is refused before nlohmann builds anything: its parser is iterative, but copying or
// destroying a value recurses once per level, so ~70,000 levels overflowed the stack.
inline constexpr size_t kMaxJsonDepth = 64;
inline constexpr size_t kMaxJsonBytes = size_t{64} << 20;  // stored records may exceed a request's 8 MiB

// Where a text breaks the limits ("nested deeper than 64 levels", "longer than ... bytes", a
// NUL byte, which nlohmann would take for the end of the text), or empty when it keeps them. One pass over the bytes; strings are skipped, escapes included.
std::string LimitViolation(std::string_view text, size_t max_depth = kMaxJsonDepth, size_t max_bytes = kMaxJsonBytes);

// Parses JSON text under the limits; kInvalidArgument "<whole>: not valid JSON" when it is not
// JSON (trailing bytes after the value included), "<whole>: nested deeper than ..." when it
// breaks a limit.
Result<Json> ParseText(std::string_view text, const char* whole = "body");
// The same for texts the server stored itself: a discarded value (is_discarded()) on any
// failure, as Json::parse(text, nullptr, false) gives.
Json ParseStored(std::string_view text);

}  // namespace check
}  // namespace rulelab::api
