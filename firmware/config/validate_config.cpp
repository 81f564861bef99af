// validateConfig: the checks between keys, run after command-line overrides. Each message points
// at the key that makes the requirement ("camera.source at line 3 says replay, so ...") or at the
// flag that set it; a key left at its default points at the file.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "firmware/config/config.hpp"

namespace pickline {

namespace {

std::string where(const Config& config, std::string_view key) {
    const char* origin = originOf(config, key);
    if (origin != nullptr) {
        return origin;
    }
    const std::string section(key.substr(0, key.find('.')));
    origin = originOf(config, section);
    if (origin != nullptr) {
        return origin;
    }
    return config.sourceName.empty() ? std::string("configuration") : config.sourceName;
}

std::unexpected<Error> fail(ErrorCode code, const Config& config, std::string_view key,
                            const char* format, ...) __attribute__((format(printf, 4, 5)));

std::unexpected<Error> fail(ErrorCode code, const Config& config, std::string_view key,
                            const char* format, ...) {
    char problem[Error::kMaxMessage];
    va_list args;
    va_start(args, format);
    std::vsnprintf(problem, sizeof problem, format, args);
    va_end(args);
    return std::unexpected(Error::make(code, "%s: %s", where(config, key).c_str(), problem));
}

Status checkV4l2(const Config& c) {
    const CameraConfig& k = c.camera;
    if (k.depthDevice == k.colourDevice) {
        return fail(ErrorCode::kInvalidArgument, c, "camera.colour_device",
                    "camera.depth_device and camera.colour_device are both %s; a UVC RGB-D camera has "
                    "one node for each (v4l2-ctl --list-devices)",
                    k.depthDevice.c_str());
    }
    if (k.calibrationFile.empty()) {
        return fail(ErrorCode::kNotFound, c, "camera.source",
                    "missing required key camera.calibration_file (camera.source = \"v4l2\"); name the "
                    "camera pair's calibration.json");
    }
    if (k.colourFormat == ColourFormatKind::kYuyv && k.colourWidth % 2 != 0) {
        return fail(ErrorCode::kInvalidArgument, c, "camera.colour_width",
                    "camera.colour_width = %d is odd; yuyv carries pixel pairs", k.colourWidth);
    }
    if (k.reconnectMin_ms > k.reconnectMax_ms) {
        return fail(ErrorCode::kOutOfRange, c, "camera.reconnect_min_ms",
                    "camera.reconnect_min_ms (%d ms) must not exceed camera.reconnect_max_ms (%d ms)",
                    k.reconnectMin_ms, k.reconnectMax_ms);
    }
    // Past half a period a frame could pair with the wrong neighbour (frame_pairing.hpp).
    const long long halfPeriod_us = 500000LL / k.fps;
    if (k.pairingTolerance_us >= halfPeriod_us) {
        return fail(ErrorCode::kOutOfRange, c, "camera.pairing_tolerance_us",
                    "camera.pairing_tolerance_us = %d must be below half the frame period (%lld us at "
                    "%d fps)",
                    k.pairingTolerance_us, halfPeriod_us, k.fps);
    }
    return {};
}

Status checkCamera(const Config& c) {
    if (c.camera.source == CameraSourceKind::kReplay && c.camera.replayDir.empty()) {
        return fail(ErrorCode::kNotFound, c, "camera.source",
                    "missing required key camera.replay_dir (camera.source = \"replay\"); "
                    "set replay_dir in [camera] or pass --replay DIR");
    }
    if (c.camera.source == CameraSourceKind::kV4l2 &&
        (c.camera.depthDevice.empty() || c.camera.colourDevice.empty())) {
        return fail(ErrorCode::kNotFound, c, "camera.source",
                    "camera.source = \"v4l2\" needs camera.depth_device and camera.colour_device");
    }
    if (c.camera.source == CameraSourceKind::kV4l2) {
        PICKLINE_TRY(checkV4l2(c));
    }
    return {};
}

Status checkRegistration(const Config& c) {
    const RegistrationConfig& r = c.registration;
    if (r.minDepth_mm >= r.maxDepth_mm) {
        const std::string maxAt = where(c, "registration.max_depth_mm");
        return fail(ErrorCode::kOutOfRange, c, "registration.min_depth_mm",
                    "registration.min_depth_mm (%g mm) must be less than "
                    "registration.max_depth_mm (%g mm, %s)",
                    r.minDepth_mm, r.maxDepth_mm, maxAt.c_str());
    }
    return {};
}

Status checkPipeline(const Config& c) {
    if (c.pipeline.segmenter == SegmenterKind::kDnn && c.pipeline.modelPath.empty()) {
        return fail(ErrorCode::kNotFound, c, "pipeline.segmenter",
                    "missing required key pipeline.model_path (pipeline.segmenter = \"dnn\"); "
                    "name the ONNX model or choose gmm");
    }
    if (c.pipeline.segmenter == SegmenterKind::kTruth &&
        c.camera.source != CameraSourceKind::kReplay) {
        return fail(ErrorCode::kInvalidArgument, c, "pipeline.segmenter",
                    "pipeline.segmenter = \"truth\" reads a replay folder's label maps; it needs "
                    "camera.source = \"replay\" (or --segmenter dnn|gmm)");
    }
    return {};
}

Status checkLink(const Config& c) {
    if (c.link.kind == LinkKind::kSerial && c.link.serialDevice.empty()) {
        return fail(ErrorCode::kNotFound, c, "link.kind",
                    "missing required key link.serial_device (link.kind = \"serial\")");
    }
    if (c.link.kind == LinkKind::kCan && c.link.canInterface.empty()) {
        return fail(ErrorCode::kNotFound, c, "link.kind",
                    "missing required key link.can_interface (link.kind = \"can\")");
    }
    if (c.link.kind == LinkKind::kCanLog && c.link.canLogPath.empty()) {
        return fail(ErrorCode::kNotFound, c, "link.kind",
                    "missing required key link.can_log_path (link.kind = \"can_log\"), or pass "
                    "--candump-out FILE");
    }
    return {};
}

Status checkHandEye(const Config& c) {
    const HandEyeConfig& h = c.handEye;
    const double norm = std::sqrt(h.qw * h.qw + h.qx * h.qx + h.qy * h.qy + h.qz * h.qz);
    if (h.to != HandEyeKind::kNone && std::fabs(norm - 1.0) > 1e-3) {
        return fail(ErrorCode::kInvalidArgument, c, "hand_eye.qw",
                    "hand_eye quaternion (qw %g, qx %g, qy %g, qz %g) has norm %.6f; a rotation "
                    "needs a unit quaternion (within 0.001)",
                    h.qw, h.qx, h.qy, h.qz, norm);
    }
    return {};
}

struct WiredLine {
    const char* key;
    int line;
};

Status checkGpio(const Config& c) {
    const GpioConfig& g = c.gpio;
    const WiredLine lines[] = {{"gpio.trigger_line", g.triggerLine},
                               {"gpio.ready_line", g.readyLine},
                               {"gpio.fault_line", g.faultLine}};
    for (std::size_t i = 0; i < std::size(lines); ++i) {
        if (lines[i].line < 0) {
            continue;
        }
        if (g.chip.empty()) {
            return fail(ErrorCode::kNotFound, c, lines[i].key,
                        "%s = %d needs gpio.chip (the GPIO chip, e.g. \"gpiochip0\")", lines[i].key,
                        lines[i].line);
        }
        for (std::size_t j = 0; j < i; ++j) {
            if (lines[j].line == lines[i].line) {
                return fail(ErrorCode::kInvalidArgument, c, lines[i].key,
                            "%s and %s are both line %d; each signal needs its own line",
                            lines[j].key, lines[i].key, lines[i].line);
            }
        }
    }
    return {};
}

Status checkTrigger(const Config& c) {
    if (c.trigger == TriggerKind::kGpio && (c.gpio.chip.empty() || c.gpio.triggerLine < 0)) {
        return fail(ErrorCode::kNotFound, c, "trigger.mode",
                    "trigger.mode = \"gpio\" needs gpio.chip and gpio.trigger_line");
    }
    if (c.trigger == TriggerKind::kCommand && c.link.kind == LinkKind::kNone) {
        return fail(ErrorCode::kInvalidArgument, c, "trigger.mode",
                    "trigger.mode = \"command\" needs a link (link.kind = \"serial\" or \"can\")");
    }
    if (c.trigger == TriggerKind::kCommand && c.link.kind == LinkKind::kCanLog) {
        return fail(ErrorCode::kInvalidArgument, c, "trigger.mode",
                    "trigger.mode = \"command\" needs a link that carries commands; link.kind = "
                    "\"can_log\" only writes a log");
    }
    return {};
}

}  // namespace

Status validateConfig(const Config& config) {
    PICKLINE_TRY(checkCamera(config));
    PICKLINE_TRY(checkRegistration(config));
    PICKLINE_TRY(checkPipeline(config));
    PICKLINE_TRY(checkLink(config));
    PICKLINE_TRY(checkGpio(config));
    PICKLINE_TRY(checkTrigger(config));
    PICKLINE_TRY(checkHandEye(config));
    return {};
}

}  // namespace pickline
