#include "drivers/camera/v4l2_rgbd_source.hpp"

#include <linux/videodev2.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "drivers/camera/frame_pairing.hpp"
#include "drivers/camera/yuyv_to_rgb.hpp"

namespace pickline {

namespace {

constexpr std::int64_t kNsPerMs = 1000000;
constexpr std::int64_t kNsPerUs = 1000;

std::uint32_t colourFourcc(ColourPixelFormat f) noexcept {
    return f == ColourPixelFormat::kYuyv ? V4L2_PIX_FMT_YUYV : V4L2_PIX_FMT_RGB24;
}

// Bytes a frame must carry: every row up to the last one's pixels.
std::size_t neededBytes(std::size_t bytesPerLine, int width, int height, std::size_t bytesPerPixel) noexcept {
    return bytesPerLine * static_cast<std::size_t>(height - 1) + static_cast<std::size_t>(width) * bytesPerPixel;
}

}  // namespace

V4l2RgbdSource::V4l2RgbdSource(const V4l2RgbdOptions& options, VideoDeviceOps& ops, const CaptureClock& clock)
    : options_(options), ops_(ops), clock_(clock) {
    const char* colourName = options_.colourFormat == ColourPixelFormat::kYuyv ? "YUYV" : "RGB3";
    char text[640];
    std::snprintf(text, sizeof text,
                  "v4l2 depth %s Z16 %dx%d (%g mm per count), colour %s %s %dx%d, %d fps, %d buffers, "
                  "pairs within %lld us",
                  options_.depthDevice.c_str(), options_.depthWidth, options_.depthHeight, options_.depthUnit_mm,
                  options_.colourDevice.c_str(), colourName, options_.colourWidth, options_.colourHeight,
                  options_.fps, options_.bufferCount, static_cast<long long>(options_.pairingTolerance_us));
    description_ = text;
    backoff_ms_ = options_.reconnectMin_ms;
}

Status V4l2RgbdSource::openBoth() noexcept {
    depth_.bind(ops_, V4l2StreamRequest{"depth", options_.depthDevice.c_str(), V4L2_PIX_FMT_Z16,
                                        options_.depthWidth, options_.depthHeight, options_.fps,
                                        options_.bufferCount});
    colour_.bind(ops_, V4l2StreamRequest{"colour", options_.colourDevice.c_str(),
                                         colourFourcc(options_.colourFormat), options_.colourWidth,
                                         options_.colourHeight, options_.fps, options_.bufferCount});
    depthHeld_ = Held{};
    colourHeld_ = Held{};
    Status s = depth_.open();
    if (s) s = colour_.open();
    if (!s) {
        depth_.close();
        colour_.close();
    }
    return s;
}

Status V4l2RgbdSource::startBoth() noexcept {
    Status s = depth_.start();
    if (s) s = colour_.start();
    return s;
}

Expected<CameraFormat> V4l2RgbdSource::configure(Arena& arena) noexcept {
    (void)arena;  // the frame buffers are the driver's (mmap) and the caller's (ring)
    state_ = State::kUnconfigured;
    if (options_.colourFormat == ColourPixelFormat::kYuyv && options_.colourWidth % 2 != 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "v4l2: YUYV colour width %d is odd; it carries pixel pairs",
                             options_.colourWidth);
    }
    const Intrinsics& c = options_.calibration.colour.intrinsics;
    const Intrinsics& d = options_.calibration.depth.intrinsics;
    if (c.width != options_.colourWidth || c.height != options_.colourHeight || d.width != options_.depthWidth ||
        d.height != options_.depthHeight) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "v4l2: the calibration is for colour %dx%d and depth %dx%d, the camera is set to "
                             "colour %dx%d and depth %dx%d; calibrate this mode or change camera.*_width/height",
                             c.width, c.height, d.width, d.height, options_.colourWidth, options_.colourHeight,
                             options_.depthWidth, options_.depthHeight);
    }
    PICKLINE_TRY(openBoth());
    format_ = CameraFormat{};
    format_.colourWidth = options_.colourWidth;
    format_.colourHeight = options_.colourHeight;
    format_.depthWidth = options_.depthWidth;
    format_.depthHeight = options_.depthHeight;
    format_.calibration = options_.calibration;
    format_.calibration.depth.depthUnit_mm = options_.depthUnit_mm;
    state_ = State::kReady;
    backoff_ms_ = options_.reconnectMin_ms;
    sequence_ = 0;
    stats_ = V4l2RgbdStats{};
    return format_;
}

GrabResult V4l2RgbdSource::failFrame(RgbdFrame& frame, const Error& reason) noexcept {
    const std::int64_t now_us = clock_.now_ns() / kNsPerUs;
    frame.frameId = -1;
    frame.sequence = sequence_++;
    frame.colourTimestamp_us = now_us;
    frame.depthTimestamp_us = now_us;
    frame.status = FrameStatus::kError;
    frame.hasLabels = false;
    frame.hasInstances = false;
    return GrabResult::failed(reason);
}

GrabResult V4l2RgbdSource::lose(RgbdFrame& frame, const Error& reason) noexcept {
    depth_.close();
    colour_.close();
    depthHeld_ = Held{};
    colourHeld_ = Held{};
    state_ = State::kLost;
    ++stats_.disconnects;
    backoff_ms_ = options_.reconnectMin_ms;
    nextAttempt_ns_ = clock_.now_ns() + backoff_ms_ * kNsPerMs;
    return failFrame(frame, Error::make(ErrorCode::kDevice, "%s; camera lost, reconnecting in %d ms",
                                        reason.message(), backoff_ms_));
}

GrabResult V4l2RgbdSource::reconnect(RgbdFrame& frame, int timeout_ms, std::int64_t deadline_ns) noexcept {
    (void)timeout_ms;
    if (clock_.now_ns() < nextAttempt_ns_) {
        if (nextAttempt_ns_ > deadline_ns) {
            clock_.sleepUntil_ns(deadline_ns);
            const std::int64_t left_ms = (nextAttempt_ns_ - clock_.now_ns() + kNsPerMs - 1) / kNsPerMs;
            return failFrame(frame, Error::make(ErrorCode::kDevice,
                                                "v4l2: camera lost (%s, %s); next reconnect attempt in %lld ms",
                                                options_.depthDevice.c_str(), options_.colourDevice.c_str(),
                                                static_cast<long long>(left_ms)));
        }
        clock_.sleepUntil_ns(nextAttempt_ns_);
    }
    Status s = openBoth();
    if (s) s = startBoth();
    if (!s) {
        depth_.close();
        colour_.close();
        ++stats_.reconnectFailures;
        backoff_ms_ = backoff_ms_ > options_.reconnectMax_ms / 2 ? options_.reconnectMax_ms : backoff_ms_ * 2;
        nextAttempt_ns_ = clock_.now_ns() + backoff_ms_ * kNsPerMs;
        return failFrame(frame, Error::make(ErrorCode::kDevice, "v4l2: reconnect failed: %s; next attempt in %d ms",
                                            s.error().message(), backoff_ms_));
    }
    ++stats_.reconnects;
    state_ = State::kStreaming;
    backoff_ms_ = options_.reconnectMin_ms;
    return GrabResult::frame();  // connected again: grab in the time left
}

void V4l2RgbdSource::countSequence(Held& held, std::uint64_t& drops) noexcept {
    const std::uint32_t seq = held.frame.sequence;
    if (held.seenSequence && seq > held.lastSequence + 1) drops += seq - held.lastSequence - 1;
    held.lastSequence = seq;
    held.seenSequence = true;
}

void V4l2RgbdSource::release(Held& held, V4l2Stream& stream) noexcept {
    held.valid = false;
    // A failed requeue shows as a lost node at the next poll; the frame itself is fine.
    (void)stream.requeue(held.frame.index);
}

Status V4l2RgbdSource::checkFrame(const V4l2Frame& f, const V4l2Stream& s, const char* role) noexcept {
    const V4l2StreamRequest& r = s.request();
    if (f.driverError) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "v4l2 %s %s: frame %u flagged corrupt by the driver", role, r.device,
                             f.sequence);
    }
    const std::size_t bpp = r.pixelFormat == V4L2_PIX_FMT_RGB24 ? 3 : 2;
    const std::size_t needed = neededBytes(s.bytesPerLine(), r.width, r.height, bpp);
    if (f.bytesUsed < needed) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "v4l2 %s %s: frame %u has %zu bytes, %zu expected for %dx%d (truncated)",
                             role, r.device, f.sequence, f.bytesUsed, needed, r.width, r.height);
    }
    return {};
}

GrabResult V4l2RgbdSource::deliver(RgbdFrame& frame) noexcept {
    const V4l2Frame& d = depthHeld_.frame;
    const V4l2Frame& c = colourHeld_.frame;
    frame.frameId = static_cast<std::int64_t>(d.sequence);
    frame.sequence = sequence_++;
    frame.depthTimestamp_us = d.timestamp_us;
    frame.colourTimestamp_us = c.timestamp_us;
    frame.hasLabels = false;
    frame.hasInstances = false;
    if (options_.colourFormat == ColourPixelFormat::kYuyv) {
        yuyvToRgb8(c.data, colour_.bytesPerLine(), frame.colour);
    } else {
        const std::size_t rowBytes = static_cast<std::size_t>(frame.colour.width()) * sizeof(Rgb8);
        for (int y = 0; y < frame.colour.height(); ++y) {
            std::memcpy(frame.colour.row(y), c.data + static_cast<std::size_t>(y) * colour_.bytesPerLine(), rowBytes);
        }
    }
    std::uint16_t any = 0;
    const std::size_t depthRow = static_cast<std::size_t>(frame.depth.width()) * sizeof(std::uint16_t);
    for (int y = 0; y < frame.depth.height(); ++y) {
        std::uint16_t* out = frame.depth.row(y);
        std::memcpy(out, d.data + static_cast<std::size_t>(y) * depth_.bytesPerLine(), depthRow);
        for (int x = 0; x < frame.depth.width(); ++x) any = static_cast<std::uint16_t>(any | out[x]);
    }
    const std::uint32_t depthSequence = d.sequence;
    release(depthHeld_, depth_);
    release(colourHeld_, colour_);
    ++stats_.paired;
    if (any == 0) {
        ++stats_.corrupt;
        frame.status = FrameStatus::kError;
        return GrabResult::failed(Error::make(ErrorCode::kFormat,
                                              "v4l2 depth %s: frame %u is all zero (no valid depth: nothing in "
                                              "range, lens covered or projector off)",
                                              options_.depthDevice.c_str(), depthSequence));
    }
    frame.status = FrameStatus::kOk;
    return GrabResult::frame();
}

GrabResult V4l2RgbdSource::grab(RgbdFrame& frame, int timeout_ms) noexcept {
    if (state_ == State::kUnconfigured) {
        return GrabResult::failed(Error::make(ErrorCode::kInternal, "v4l2: grab() before configure()"));
    }
    if (frame.colour.width() != format_.colourWidth || frame.colour.height() != format_.colourHeight ||
        frame.depth.width() != format_.depthWidth || frame.depth.height() != format_.depthHeight ||
        frame.colour.empty() || frame.depth.empty()) {
        return GrabResult::failed(
            Error::make(ErrorCode::kInternal, "v4l2: frame buffers do not match the configured format"));
    }
    const std::int64_t deadline_ns = clock_.now_ns() + static_cast<std::int64_t>(timeout_ms) * kNsPerMs;
    if (state_ == State::kLost) {
        const GrabResult r = reconnect(frame, timeout_ms, deadline_ns);
        if (r.outcome() != GrabOutcome::kFrame) return r;
    }
    if (state_ == State::kReady) {
        if (auto s = startBoth(); !s) return lose(frame, s.error());
        state_ = State::kStreaming;
    }
    while (true) {
        if (depthHeld_.valid && colourHeld_.valid) {
            switch (decidePair(depthHeld_.frame.timestamp_us, colourHeld_.frame.timestamp_us,
                               options_.pairingTolerance_us)) {
                case PairDecision::kPair: return deliver(frame);
                case PairDecision::kDropDepth:
                    ++stats_.unpairedDepth;
                    release(depthHeld_, depth_);
                    break;
                case PairDecision::kDropColour:
                    ++stats_.unpairedColour;
                    release(colourHeld_, colour_);
                    break;
            }
            continue;
        }
        V4l2Stream* streams[2] = {};
        Held* helds[2] = {};
        std::uint64_t* drops[2] = {};
        pollfd fds[2] = {};
        nfds_t n = 0;
        if (!depthHeld_.valid) {
            streams[n] = &depth_;
            helds[n] = &depthHeld_;
            drops[n] = &stats_.driverDropsDepth;
            fds[n++] = pollfd{depth_.fd(), POLLIN, 0};
        }
        if (!colourHeld_.valid) {
            streams[n] = &colour_;
            helds[n] = &colourHeld_;
            drops[n] = &stats_.driverDropsColour;
            fds[n++] = pollfd{colour_.fd(), POLLIN, 0};
        }
        const std::int64_t left_ns = deadline_ns - clock_.now_ns();
        const int wait_ms = left_ns <= 0 ? 0 : static_cast<int>((left_ns + kNsPerMs - 1) / kNsPerMs);
        const int ready = ops_.poll(fds, n, wait_ms);
        if (ready < 0) {
            if (errno == EINTR) continue;
            return lose(frame, Error::fromErrno(ErrorCode::kDevice, errno, "v4l2: poll"));
        }
        if (ready == 0) {
            ++stats_.timeouts;
            return GrabResult::timeout();
        }
        for (nfds_t i = 0; i < n; ++i) {
            const V4l2StreamRequest& r = streams[i]->request();
            if ((fds[i].revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
                return lose(frame, Error::make(ErrorCode::kDevice,
                                               "v4l2 %s %s: the node reports an error (unplugged or reset)",
                                               r.role, r.device));
            }
            if ((fds[i].revents & POLLIN) == 0) continue;
            Error error = Error::make(ErrorCode::kInternal, "v4l2: no error");
            V4l2Frame f;
            const DequeueResult got = streams[i]->dequeue(f, error);
            if (got == DequeueResult::kNotReady) continue;
            if (got == DequeueResult::kFailed) return lose(frame, error);
            helds[i]->frame = f;
            countSequence(*helds[i], *drops[i]);
            if (auto bad = checkFrame(f, *streams[i], r.role); !bad) {
                ++stats_.corrupt;
                (void)streams[i]->requeue(f.index);
                GrabResult result = failFrame(frame, bad.error());
                frame.frameId = static_cast<std::int64_t>(f.sequence);
                return result;
            }
            helds[i]->valid = true;
        }
    }
}

std::size_t V4l2RgbdSource::formatStats(char* out, std::size_t size) const noexcept {
    const int n = std::snprintf(
        out, size,
        "v4l2: %llu pairs, unpaired %llu depth / %llu colour, driver drops %llu depth / %llu colour, "
        "%llu corrupt, %llu timeouts, %llu disconnects, %llu reconnects (%llu failed attempts)",
        static_cast<unsigned long long>(stats_.paired), static_cast<unsigned long long>(stats_.unpairedDepth),
        static_cast<unsigned long long>(stats_.unpairedColour),
        static_cast<unsigned long long>(stats_.driverDropsDepth),
        static_cast<unsigned long long>(stats_.driverDropsColour), static_cast<unsigned long long>(stats_.corrupt),
        static_cast<unsigned long long>(stats_.timeouts), static_cast<unsigned long long>(stats_.disconnects),
        static_cast<unsigned long long>(stats_.reconnects),
        static_cast<unsigned long long>(stats_.reconnectFailures));
    return n < 0 ? 0 : (static_cast<std::size_t>(n) < size ? static_cast<std::size_t>(n) : size - 1);
}

}  // namespace pickline
