// Configures a stage the way the firmware does: a sizing pass to learn the arena size, then the
// real arena. Keeps the arena alive beside the stage.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "algorithms/core/arena.hpp"

namespace pickline::test {

template <typename Stage>
struct Configured {
    std::unique_ptr<Arena> arena;
    Stage stage;
};

template <typename Stage, typename Params>
Configured<Stage> configureStage(const Params& params, int maxWidth, int maxHeight) {
    Configured<Stage> result;
    Arena sizing = Arena::sizing();
    {
        Stage probe;
        auto status = probe.configure(params, maxWidth, maxHeight, sizing);
        EXPECT_TRUE(status.has_value()) << (status ? "" : status.error().message());
    }
    auto arena = Arena::create(sizing.used());
    EXPECT_TRUE(arena.has_value());
    result.arena = std::make_unique<Arena>(std::move(*arena));
    auto status = result.stage.configure(params, maxWidth, maxHeight, *result.arena);
    EXPECT_TRUE(status.has_value()) << (status ? "" : status.error().message());
    return result;
}

}  // namespace pickline::test
