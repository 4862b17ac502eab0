#include "api/json_check.h"

#include <cmath>

namespace rulelab::api::check {

std::string Member(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string Index(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

Error Bad(const std::string& path, const std::string& what, const char* whole) {
  return Error::InvalidArgument((path.empty() ? std::string(whole) : path) + ": " + what, path);
}

Status CheckObject(const Json& j, const std::string& path, std::initializer_list<const char*> allowed,
                   std::initializer_list<const char*> required, const char* whole) {
  if (!j.is_object()) return Bad(path, "expected an object", whole);
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* a : allowed) known = known || it.key() == a;
    if (!known) return Bad(Member(path, it.key()), "unknown member '" + it.key() + "'");
  }
  for (const char* r : required) {
    if (!j.contains(r)) return Bad(Member(path, r), "missing");
  }
  return Status::Ok();
}

Result<std::string> GetString(const Json& j, const std::string& path) {
  if (!j.is_string()) return Bad(path, "expected a string");
  return j.get<std::string>();
}

Result<bool> GetBool(const Json& j, const std::string& path) {
  if (!j.is_boolean()) return Bad(path, "expected true or false");
  return j.get<bool>();
}

Result<double> GetNumber(const Json& j, const std::string& path) {
  if (!j.is_number()) return Bad(path, "expected a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) return Bad(path, "expected a finite number");
  return x;
}

Result<long long> GetInteger(const Json& j, const std::string& path, long long lo, long long hi) {
  if (!j.is_number_integer()) return Bad(path, "expected an integer");
  // nlohmann keeps non-negative integers unsigned: compare them as such, so that one above
  // LLONG_MAX is too large, not wrapped around.
  if (j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(hi)) {
    return Bad(path, "must be at most " + std::to_string(hi));
  }
  const long long x = j.get<long long>();
  if (x < lo || x > hi) return Bad(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

Result<uint64_t> GetUnsigned(const Json& j, const std::string& path, uint64_t max) {
  if (!j.is_number_integer() || (!j.is_number_unsigned() && j.get<long long>() < 0)) {
    return Bad(path, "expected a non-negative integer");
  }
  const uint64_t x = j.get<uint64_t>();
  if (x > max) return Bad(path, "must be at most " + std::to_string(max));
  return x;
}

Result<const Json*> GetArray(const Json& j, const std::string& path) {
  if (!j.is_array()) return Bad(path, "expected an array");
  return &j;
}

std::string LimitViolation(std::string_view text, size_t max_depth, size_t max_bytes) {
  if (text.size() > max_bytes) return "longer than " + std::to_string(max_bytes) + " bytes";
  // nlohmann's lexer takes a NUL for the end of the input: "{}\0garbage" would parse as {}.
  // JSON has no raw NUL anywhere (in strings it must be escaped).
  if (text.find('\0') != std::string_view::npos) return "contains a NUL byte (not JSON)";
  size_t depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character cannot end the string
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return "nested deeper than " + std::to_string(max_depth) + " levels";
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return "";
}

Result<Json> ParseText(std::string_view text, const char* whole) {
  if (std::string violation = LimitViolation(text); !violation.empty()) {
    return Error::InvalidArgument(std::string(whole) + ": " + violation, "");
  }
  Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Error::InvalidArgument(std::string(whole) + ": not valid JSON", "");
  return j;
}

Json ParseStored(std::string_view text) {
  if (!LimitViolation(text).empty()) return Json(Json::value_t::discarded);
  return Json::parse(text, nullptr, /*allow_exceptions=*/false);
}

}  // namespace rulelab::api::check
