#include "firmware/app/fault_injection.hpp"

#include <time.h>

#include <cstdio>

namespace pickline {

namespace {

constexpr std::uint32_t kMaxGoneGrabs = 8;
constexpr std::uint32_t kMaxRefusedSends = 16;

// True with probability p (0 <= p <= 1), from the top 53 bits of one draw.
bool chance(Random& random, double p) noexcept { return random.uniform() < p; }

void sleepMs(int ms) noexcept {
    if (ms <= 0) return;
    timespec ts{ms / 1000, static_cast<long>(ms % 1000) * 1000000L};
    while (nanosleep(&ts, &ts) != 0) {
    }
}

}  // namespace

FaultyCamera::FaultyCamera(CameraSource& inner, const FaultInjectionOptions& options) noexcept
    : inner_(inner), options_(options), random_(options.seed) {}

Expected<CameraFormat> FaultyCamera::configure(Arena& arena) noexcept {
    goneFor_ = 0;
    sequence_ = 0;
    injected_ = {};
    random_ = Random(options_.seed);
    return inner_.configure(arena);
}

GrabResult FaultyCamera::grab(RgbdFrame& frame, int timeout_ms) noexcept {
    if (goneFor_ > 0) {
        --goneFor_;
        ++injected_.lostGrabs;
        frame.frameId = -1;
        frame.sequence = sequence_++;
        frame.status = FrameStatus::kError;
        return GrabResult::failed(
            Error::make(ErrorCode::kDevice, "injected fault: camera gone (%u more grabs)", goneFor_));
    }
    const bool fault = chance(random_, options_.rate);
    const std::uint32_t kind = fault ? random_.below(4) : 0;
    if (fault && kind == 0) {
        ++injected_.stalls;
        sleepMs(timeout_ms >= 0 && timeout_ms < options_.stall_ms ? timeout_ms : options_.stall_ms);
        return GrabResult::timeout();
    }
    if (fault && kind == 3) {
        ++injected_.vanishings;
        goneFor_ = random_.below(kMaxGoneGrabs);  // this grab and 0 to 7 more
        ++injected_.lostGrabs;
        frame.frameId = -1;
        frame.sequence = sequence_++;
        frame.status = FrameStatus::kError;
        return GrabResult::failed(Error::make(ErrorCode::kDevice, "injected fault: camera gone"));
    }
    GrabResult r = inner_.grab(frame, timeout_ms);
    if (r.outcome() == GrabOutcome::kFrame) frame.sequence = sequence_++;
    if (!fault || r.outcome() != GrabOutcome::kFrame) return r;
    frame.status = FrameStatus::kError;
    if (kind == 1) {
        ++injected_.corrupt;
        return GrabResult::failed(
            Error::make(ErrorCode::kFormat, "frame %lld: injected fault: corrupt buffer",
                        static_cast<long long>(frame.frameId)));
    }
    ++injected_.shortFrames;
    return GrabResult::failed(Error::make(ErrorCode::kFormat,
                                          "frame %lld: injected fault: short buffer (%d of %d depth rows)",
                                          static_cast<long long>(frame.frameId), frame.depth.height() / 2,
                                          frame.depth.height()));
}

std::size_t FaultyCamera::formatStats(char* out, std::size_t size) const noexcept {
    if (size == 0) return 0;
    std::size_t n = inner_.formatStats(out, size);
    const char* sep = n > 0 ? "; " : "";
    const int m = std::snprintf(out + n, size - n,
                                "%sfaults injected: %llu stalls, %llu corrupt, %llu short, %llu vanishings "
                                "(%llu grabs lost)",
                                sep, static_cast<unsigned long long>(injected_.stalls),
                                static_cast<unsigned long long>(injected_.corrupt),
                                static_cast<unsigned long long>(injected_.shortFrames),
                                static_cast<unsigned long long>(injected_.vanishings),
                                static_cast<unsigned long long>(injected_.lostGrabs));
    if (m <= 0) return n;
    n += static_cast<std::size_t>(m);
    return n < size ? n : size - 1;
}

FaultyLink::FaultyLink(ControllerLink& inner, const FaultInjectionOptions& options) noexcept
    : inner_(inner), options_(options), random_(options.seed ^ 0x6c696e6bULL) {
    mirror();
}

void FaultyLink::mirror() noexcept {
    stats_ = inner_.stats();
    stats_.sendFailures += failures_;
}

Status FaultyLink::send(const pl_message& message) noexcept {
    if (refuseFor_ == 0 && chance(random_, options_.rate / 4.0)) {
        refuseFor_ = 1 + random_.below(kMaxRefusedSends);
        ++outages_;
    }
    if (refuseFor_ > 0) {
        --refuseFor_;
        ++failures_;
        mirror();
        return PICKLINE_FAIL(ErrorCode::kIo, "%s: injected fault: write failed", inner_.name());
    }
    Status s = inner_.send(message);
    mirror();
    return s;
}

Status FaultyLink::poll(CommandHandler handler, void* context, int timeout_ms) noexcept {
    Status s = inner_.poll(handler, context, timeout_ms);
    mirror();
    return s;
}

Status FaultyLink::reconnect() noexcept {
    Status s = inner_.reconnect();
    mirror();
    return s;
}

}  // namespace pickline
