#include "firmware/app/command_line.hpp"

#include <charconv>
#include <cstring>
#include <string_view>

#include "firmware/app/profile_registry.hpp"

namespace pickline {

namespace {

enum class Flag { kConfig, kReplay, kProfile, kSegmenter, kFrames, kTargetsOut, kProfileOut,
                  kSerial, kCandumpOut, kPaced, kFast, kLoop, kCheck, kHelp, kInjectFaults, kFaultRate,
                  kWaitForFix, kRetryMs };

struct FlagSpec {
    const char* name;
    Flag flag;
    bool takesValue;
};

constexpr FlagSpec kFlags[] = {
    {"--config", Flag::kConfig, true},       {"--replay", Flag::kReplay, true},
    {"--profile", Flag::kProfile, true},     {"--segmenter", Flag::kSegmenter, true},
    {"--frames", Flag::kFrames, true},       {"--targets-out", Flag::kTargetsOut, true},
    {"--profile-out", Flag::kProfileOut, true}, {"--paced", Flag::kPaced, false},
    {"--fast", Flag::kFast, false},          {"--loop", Flag::kLoop, false},
    {"--check", Flag::kCheck, false},        {"--help", Flag::kHelp, false},
    {"--serial", Flag::kSerial, true},       {"--candump-out", Flag::kCandumpOut, true},
    {"--inject-faults", Flag::kInjectFaults, true}, {"--fault-rate", Flag::kFaultRate, true},
    {"--wait-for-fix", Flag::kWaitForFix, false}, {"--retry-ms", Flag::kRetryMs, true},
};

Status setValue(CommandLine& out, Flag flag, const std::string& value) {
    if (value.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "an empty value is not allowed");
    }
    switch (flag) {
        case Flag::kConfig: out.configPath = value; break;
        case Flag::kReplay: out.replayDir = value; break;
        case Flag::kProfile: out.profile = value; break;
        case Flag::kTargetsOut: out.targetsOut = value; break;
        case Flag::kProfileOut: out.profileOut = value; break;
        case Flag::kSerial: out.serialDevice = value; break;
        case Flag::kCandumpOut: out.candumpOut = value; break;
        case Flag::kSegmenter:
            if (value == "dnn") out.segmenter = SegmenterKind::kDnn;
            else if (value == "gmm") out.segmenter = SegmenterKind::kGmm;
            else if (value == "truth") out.segmenter = SegmenterKind::kTruth;
            else return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "'%s' is not dnn, gmm or truth", value.c_str());
            break;
        case Flag::kFrames: {
            std::uint64_t n = 0;
            const char* end = value.data() + value.size();
            const auto r = std::from_chars(value.data(), end, n);
            if (r.ec != std::errc() || r.ptr != end || n == 0) {
                return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "'%s' is not a positive whole number",
                                     value.c_str());
            }
            out.frames = n;
            break;
        }
        case Flag::kInjectFaults: {
            std::uint64_t n = 0;
            const char* end = value.data() + value.size();
            const auto r = std::from_chars(value.data(), end, n);
            if (r.ec != std::errc() || r.ptr != end) {
                return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "'%s' is not a whole number (the seed)",
                                     value.c_str());
            }
            out.injectSeed = n;
            break;
        }
        case Flag::kRetryMs: {
            int n = 0;
            const char* end = value.data() + value.size();
            const auto r = std::from_chars(value.data(), end, n);
            if (r.ec != std::errc() || r.ptr != end || n < 10 || n > 600000) {
                return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "'%s' is not a whole number of ms from 10 to 600000",
                                     value.c_str());
            }
            out.retry_ms = n;
            break;
        }
        case Flag::kFaultRate: {
            double r = 0.0;
            const char* end = value.data() + value.size();
            const auto parsed = std::from_chars(value.data(), end, r);
            if (parsed.ec != std::errc() || parsed.ptr != end || !(r >= 0.0 && r <= 1.0)) {
                return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "'%s' is not a probability from 0 to 1",
                                     value.c_str());
            }
            out.faultRate = r;
            break;
        }
        default: break;
    }
    return {};
}

void setSwitch(CommandLine& out, Flag flag) {
    switch (flag) {
        case Flag::kPaced: out.paced = true; break;
        case Flag::kFast: out.paced = false; break;
        case Flag::kLoop: out.loop = true; break;
        case Flag::kCheck: out.check = true; break;
        case Flag::kWaitForFix: out.waitForFix = true; break;
        case Flag::kHelp: out.help = true; break;
        default: break;
    }
}

}  // namespace

Expected<CommandLine> parseCommandLine(int argc, const char* const* argv) {
    CommandLine out;
    for (int i = 1; i < argc; ++i) {
        const std::string_view arg = argv[i];
        const std::size_t eq = arg.find('=');
        const std::string_view name = arg.substr(0, eq);
        const FlagSpec* spec = nullptr;
        for (const FlagSpec& f : kFlags) {
            if (name == f.name) spec = &f;
        }
        if (spec == nullptr) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "unknown argument '%s'", argv[i]);
        }
        if (!spec->takesValue) {
            if (eq != std::string_view::npos) {
                return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s takes no value", spec->name);
            }
            setSwitch(out, spec->flag);
            continue;
        }
        std::string value;
        if (eq != std::string_view::npos) {
            value = std::string(arg.substr(eq + 1));
        } else if (i + 1 < argc) {
            value = argv[++i];
        } else {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s needs a value", spec->name);
        }
        auto set = setValue(out, spec->flag, value);
        if (!set) {
            Error e = set.error();
            e.prefix("%s: ", spec->name);
            return std::unexpected(e);
        }
    }
    if (!out.help && out.configPath.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "--config FILE is required");
    }
    return out;
}

Status applyCommandLine(const CommandLine& line, Config& config) {
    // Through the configuration's own checks, so that later messages name the flag ("--replay").
    if (!line.replayDir.empty()) {
        PICKLINE_TRY(applyOverride(config, "camera.source", "replay", "--replay"));
        PICKLINE_TRY(applyOverride(config, "camera.replay_dir", line.replayDir, "--replay"));
    }
    if (!line.profile.empty()) PICKLINE_TRY(applyOverride(config, "pipeline.profile", line.profile, "--profile"));
    if (line.segmenter) {
        PICKLINE_TRY(applyOverride(config, "pipeline.segmenter", segmenterName(*line.segmenter), "--segmenter"));
    }
    if (!line.targetsOut.empty()) {
        PICKLINE_TRY(applyOverride(config, "output.targets_out", line.targetsOut, "--targets-out"));
    }
    if (!line.profileOut.empty()) {
        PICKLINE_TRY(applyOverride(config, "output.profile_out", line.profileOut, "--profile-out"));
    }
    if (line.paced) {
        PICKLINE_TRY(applyOverride(config, "camera.paced", *line.paced ? "true" : "false",
                                   *line.paced ? "--paced" : "--fast"));
    }
    if (line.loop) PICKLINE_TRY(applyOverride(config, "camera.loop", "true", "--loop"));
    if (!line.serialDevice.empty()) {
        PICKLINE_TRY(applyOverride(config, "link.kind", "serial", "--serial"));
        PICKLINE_TRY(applyOverride(config, "link.serial_device", line.serialDevice, "--serial"));
    }
    if (!line.candumpOut.empty()) {
        if (!line.serialDevice.empty()) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                                 "--serial and --candump-out both name the link; give one");
        }
        PICKLINE_TRY(applyOverride(config, "link.kind", "can_log", "--candump-out"));
        PICKLINE_TRY(applyOverride(config, "link.can_log_path", line.candumpOut, "--candump-out"));
    }
    return {};
}

const char* segmenterName(SegmenterKind kind) noexcept {
    switch (kind) {
        case SegmenterKind::kTruth: return "truth";
        case SegmenterKind::kDnn: return "dnn";
        case SegmenterKind::kGmm: return "gmm";
    }
    return "unknown";
}

std::string usageText() {
    std::string text =
        "usage: pickline --config FILE [--replay DIR] [--profile NAME] [--segmenter dnn|gmm|truth]\n"
        "                [--frames N] [--targets-out FILE] [--profile-out FILE] [--paced|--fast]\n"
        "                [--serial DEV | --candump-out FILE] [--loop] [--check] [--help]\n"
        "                [--wait-for-fix [--retry-ms N]] [--inject-faults SEED [--fault-rate R]]\n"
        "\n"
        "  --config FILE       the firmware configuration (TOML)\n"
        "  --replay DIR        replay a recorded or generated folder as the camera\n"
        "  --profile NAME      what runs on every frame (see below)\n"
        "  --segmenter KIND    dnn, gmm, or truth (the replay folder's labels.png)\n"
        "  --frames N          stop after N frames\n"
        "  --targets-out FILE  one JSON line of targets per frame\n"
        "  --profile-out FILE  per-stage timing summary as JSON, written at exit\n"
        "  --serial DEV        send the targets to the controller over this serial line (or pty)\n"
        "  --candump-out FILE  encode the messages as CAN frames into a candump log ('-': stdout)\n"
        "  --paced, --fast     replay at the recorded rate, or as fast as possible\n"
        "  --loop              replay again after the last frame\n"
        "  --check             start up, print the configuration and exit\n"
        "  --wait-for-fix      a configuration or model file that fails at start-up is reported to the\n"
        "                      controller (FAULT, heartbeats, fault line) and retried until it works\n"
        "  --retry-ms N        how often --wait-for-fix tries again (default 2000)\n"
        "  --inject-faults SEED  soak and test runs: seeded random camera stalls, corrupt and short\n"
        "                      frames, camera losses and link write failures (docs/soak.md)\n"
        "  --fault-rate R      injected camera faults per grab (default 0.01; link: R/4 per message)\n"
        "\n"
        "profiles:\n";
    for (const ProfileEntry& e : profileRegistry()) {
        text += "  ";
        text += e.name;
        text += std::string(e.name != nullptr && std::strlen(e.name) < 18 ? 18 - std::strlen(e.name) : 1, ' ');
        text += e.summary;
        text += "\n";
    }
    text += "\nexit status: 0 ok, 1 start-up error, 2 usage error\n";
    return text;
}

}  // namespace pickline
