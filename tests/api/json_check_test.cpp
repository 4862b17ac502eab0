// The limits every JSON text is parsed under (api/json_check.h): depth and size are refused
// before a value is built, strings do not count as nesting, and trailing bytes are refused.
#include <gtest/gtest.h>

#include <string>

#include "api/json_check.h"
#include "api/session_json.h"

namespace rulelab::api {
namespace {

std::string Nested(size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(JsonLimitsTest, DepthIsRefusedBeforeParsing) {
  EXPECT_TRUE(check::ParseText(Nested(check::kMaxJsonDepth)).ok());
  auto deep = check::ParseText(Nested(check::kMaxJsonDepth + 1));
  ASSERT_FALSE(deep.ok());
  EXPECT_NE(deep.error().message().find("nested deeper than 64 levels"), std::string::npos) << deep.error().message();
  EXPECT_TRUE(check::ParseStored(Nested(100000)).is_discarded());
}

TEST(JsonLimitsTest, BracketsInStringsAndEscapesAreNotNesting) {
  const std::string text = "{\"a\":\"" + std::string(1000, '[') + "\\\"{\"}";
  EXPECT_EQ(check::LimitViolation(text), "");
  EXPECT_TRUE(check::ParseText(text).ok());
}

TEST(JsonLimitsTest, SizeIsALimitToo) {
  EXPECT_EQ(check::LimitViolation("[1,2,3]", 64, 6), "longer than 6 bytes");
}

// Issue 13, item 1: experiences nested ~70,000 deep inside a data world's request overflowed
// the stack when the array was copied into the request; now the body is refused.
TEST(JsonLimitsTest, ADeepDataWorldUploadIsABadRequest) {
  const size_t d = 100000;
  const std::string body = "{\"world\":{\"kind\":\"data\",\"symbols\":\"x\",\"experiences\":[" +
                           [&] {
                             std::string s;
                             for (size_t i = 0; i < d; ++i) s += "{\"pre\":";
                             s += "1";
                             s += std::string(d, '}');
                             return s;
                           }() +
                           "]}}";
  auto r = SessionRequestFromBody(body);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find("nested deeper"), std::string::npos) << r.error().message();
}

TEST(JsonLimitsTest, TrailingBytesAfterTheValueAreRefused) {
  EXPECT_FALSE(check::ParseText(std::string("{}\0garbage", 10)).ok());
  EXPECT_FALSE(check::ParseText("{} {}").ok());
  EXPECT_TRUE(check::ParseText("{} \n").ok());
}

}  // namespace
}  // namespace rulelab::api
