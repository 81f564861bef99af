#include "algorithms/core/error.hpp"

#include <cerrno>
#include <string>

#include <gtest/gtest.h>

namespace pickline {
namespace {

Expected<int> parsePositive(int v) {
    if (v <= 0) return PICKLINE_FAIL(ErrorCode::kOutOfRange, "value %d must be positive", v);
    return v;
}

Status chain(int v) {
    PICKLINE_TRY(parsePositive(v));
    return {};
}

TEST(Error, CarriesCodeAndFormattedMessage) {
    auto r = parsePositive(-3);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code(), ErrorCode::kOutOfRange);
    EXPECT_STREQ(r.error().message(), "value -3 must be positive");
    EXPECT_STREQ(errorCodeName(r.error().code()), "out of range");
}

TEST(Error, TryPropagates) {
    EXPECT_TRUE(chain(2));
    auto s = chain(0);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code(), ErrorCode::kOutOfRange);
}

TEST(Error, KeepsErrnoAndExplainsIt) {
    Error e = Error::fromErrno(ErrorCode::kIo, ENOENT, "open %s", "/nope");
    EXPECT_EQ(e.savedErrno(), ENOENT);
    const std::string m = e.message();
    EXPECT_NE(m.find("open /nope"), std::string::npos);
    EXPECT_NE(m.find("No such file"), std::string::npos) << m;
}

TEST(Error, LongMessagesAreTruncatedVisibly) {
    const std::string longText(1000, 'a');
    Error e = Error::make(ErrorCode::kParse, "%s", longText.c_str());
    const std::string m = e.message();
    EXPECT_EQ(m.size(), Error::kMaxMessage - 1);
    EXPECT_EQ(m.substr(m.size() - 3), "...");
}

TEST(Error, PrefixAddsContext) {
    Error e = Error::make(ErrorCode::kFormat, "bad width");
    e.prefix("%s: ", "calibration.json");
    EXPECT_STREQ(e.message(), "calibration.json: bad width");
}

}  // namespace
}  // namespace pickline
