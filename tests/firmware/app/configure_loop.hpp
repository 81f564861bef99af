// Configures a FrameLoop in a test as the firmware does at start-up: once on a sizing arena, then
// on one arena of exactly that size, which `arena` keeps for the loop's lifetime.
#pragma once

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/arena.hpp"
#include "firmware/app/frame_loop.hpp"

namespace pickline::test {

inline ::testing::AssertionResult configureLoop(FrameLoop& loop, const Config& config, const FrameLoopOptions& options,
                                                CameraSource& source, const std::vector<Profile*>& profiles,
                                                std::unique_ptr<Arena>& arena) {
    Arena sizing = Arena::sizing();
    if (auto s = loop.configure(config, options, source, profiles, sizing); !s) {
        return ::testing::AssertionFailure() << "sizing: " << s.error().message();
    }
    auto a = Arena::create(sizing.used());
    if (!a) return ::testing::AssertionFailure() << a.error().message();
    arena = std::make_unique<Arena>(std::move(*a));
    if (auto s = loop.configure(config, options, source, profiles, *arena); !s) {
        return ::testing::AssertionFailure() << s.error().message();
    }
    return ::testing::AssertionSuccess();
}

}  // namespace pickline::test
