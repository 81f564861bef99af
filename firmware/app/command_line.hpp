// The `pickline` command line (DESIGN.md "Commands"). Flags override the configuration file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "algorithms/core/error.hpp"
#include "firmware/config/config.hpp"

namespace pickline {

struct CommandLine {
    std::string configPath;                 // --config FILE (required unless --help)
    std::string replayDir;                  // --replay DIR: replay this folder as the camera
    std::string profile;                    // --profile NAME
    std::optional<SegmenterKind> segmenter; // --segmenter dnn|gmm|truth
    std::uint64_t frames = 0;               // --frames N: stop after N frames; 0: no limit
    std::string targetsOut;                 // --targets-out FILE
    std::string profileOut;                 // --profile-out FILE
    std::string serialDevice;               // --serial DEV: targets to the controller over this line
    std::string candumpOut;                 // --candump-out FILE: the CAN frames into a candump log
    std::optional<bool> paced;              // --paced / --fast: replay pacing
    bool loop = false;                      // --loop: replay again after the last frame
    std::optional<std::uint64_t> injectSeed; // --inject-faults SEED: seeded camera and link faults
    double faultRate = 0.01;                // --fault-rate R: injected camera faults per grab
    bool waitForFix = false;                // --wait-for-fix: a bad configuration or model holds, not exits
    int retry_ms = 2000;                    // --retry-ms N: how often --wait-for-fix tries again
    bool check = false;                     // --check: start up, report, exit without running
    bool help = false;                      // --help
};

// Accepts "--flag value" and "--flag=value". Any error is a usage error (exit code 2).
Expected<CommandLine> parseCommandLine(int argc, const char* const* argv);

// Applies the flags to the configuration read from the file, with the file's checks per key.
Status applyCommandLine(const CommandLine& line, Config& config);

// The --help text, with the built-in profiles.
std::string usageText();

const char* segmenterName(SegmenterKind kind) noexcept;

}  // namespace pickline
