// Shared by the configuration tests: parse a text and get its message.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "firmware/config/config.hpp"

namespace pickline::test {

// The message of a parse that must fail with `code`; the test fails if it succeeds.
inline std::string parseFailure(std::string_view text, ErrorCode code) {
    const auto parsed = parseConfig(text, "pickline.toml");
    EXPECT_FALSE(parsed.has_value()) << "parsed but should not:\n" << text;
    if (parsed.has_value()) {
        return {};
    }
    EXPECT_EQ(parsed.error().code(), code)
        << errorCodeName(parsed.error().code()) << ": " << parsed.error().message();
    return parsed.error().message();
}

// A parse that must succeed.
inline Config parseOk(std::string_view text) {
    auto parsed = parseConfig(text, "pickline.toml");
    EXPECT_TRUE(parsed.has_value()) << parsed.error().message();
    return parsed.has_value() ? *parsed : Config{};
}

}  // namespace pickline::test
