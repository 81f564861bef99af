#include "drivers/replay/replay_source.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace pickline {

namespace {

constexpr std::int64_t kNsPerUs = 1000;
constexpr std::int64_t kNsPerMs = 1000 * 1000;
constexpr std::int64_t kNsPerS = 1000 * 1000 * 1000;
// A one-frame replay that loops repeats at 30 Hz, the rate of the sensors we replay.
constexpr std::int64_t kSingleFramePeriod_us = 33333;

std::int64_t monotonicNs() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void sleepUntilNs(std::int64_t t_ns) noexcept {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(t_ns / kNsPerS);
    ts.tv_nsec = static_cast<long>(t_ns % kNsPerS);
    // Absolute time: a signal that interrupts the sleep does not stretch it when resumed.
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

// Copies a view's rows to or from a packed buffer of width * height pixels.
template <typename Pixel>
void copyRows(const ImageView<Pixel>& view, std::uint8_t* packed, bool toView) noexcept {
    const std::size_t rowBytes = static_cast<std::size_t>(view.width()) * sizeof(Pixel);
    for (int y = 0; y < view.height(); ++y) {
        auto* row = reinterpret_cast<std::uint8_t*>(view.row(y));
        std::uint8_t* cached = packed + rowBytes * static_cast<std::size_t>(y);
        if (toView) {
            std::memcpy(row, cached, rowBytes);
        } else {
            std::memcpy(cached, row, rowBytes);
        }
    }
}

std::string resolve(const std::string& dir, const std::string& relative) {
    if (relative.empty() || relative.front() == '/') return relative;
    return dir.empty() || dir.back() == '/' ? dir + relative : dir + "/" + relative;
}

}  // namespace

Expected<std::unique_ptr<ReplaySource>> ReplaySource::open(const std::string& dir,
                                                           const ReplayOptions& options) {
    auto manifest = readManifest(dir);
    if (!manifest) return std::unexpected(manifest.error());
    auto calibration = readCalibration(resolve(dir, manifest->calibration));
    if (!calibration) return std::unexpected(calibration.error());

    std::unique_ptr<ReplaySource> s(new ReplaySource());
    s->manifest_ = std::move(*manifest);
    s->calibration_ = *calibration;
    s->options_ = options;
    s->paths_.reserve(s->manifest_.frames.size());
    s->cache_.reserve(s->manifest_.frames.size());
    for (const ReplayFrameEntry& e : s->manifest_.frames) {
        s->paths_.push_back({resolve(dir, e.colour), resolve(dir, e.depth), resolve(dir, e.labels),
                             resolve(dir, e.instances)});
        s->format_.labels = s->format_.labels || !e.labels.empty();
        s->format_.instances = s->format_.instances || !e.instances.empty();
    }
    const auto& frames = s->manifest_.frames;
    const std::int64_t span_us = frames.back().t_us - frames.front().t_us;
    // One mean frame interval after the last frame, then the first again.
    s->loopPeriod_us_ = frames.size() > 1
                            ? span_us + span_us / static_cast<std::int64_t>(frames.size() - 1)
                            : kSingleFramePeriod_us;

    const Intrinsics& c = s->calibration_.colour.intrinsics;
    const Intrinsics& d = s->calibration_.depth.intrinsics;
    s->format_.colourWidth = c.width;
    s->format_.colourHeight = c.height;
    s->format_.depthWidth = d.width;
    s->format_.depthHeight = d.height;
    s->format_.calibration = s->calibration_;

    char text[512];
    std::snprintf(text, sizeof text, "replay %s (%zu frames, colour %dx%d, depth %dx%d%s, %s%s)",
                  dir.c_str(), frames.size(), c.width, c.height, d.width, d.height,
                  s->format_.labels ? ", truth labels" : "", options.paced ? "paced" : "as fast as possible",
                  options.loop ? ", loop" : "");
    s->description_ = text;
    return s;
}

Expected<CameraFormat> ReplaySource::configure(Arena& arena) noexcept {
    const int widest = format_.colourWidth > format_.depthWidth ? format_.colourWidth
                                                                : format_.depthWidth;
    auto reader = PngReader::create(arena, options_.maxPngBytes, PngReader::scratchBytesFor(widest));
    if (!reader) return std::unexpected(reader.error());
    reader_ = *reader;
    cache_.clear();  // capacity reserved by open(): no allocation here
    cacheHits_ = 0;
    const std::size_t entry = cacheEntryBytes();
    if (options_.loop && entry > 0) {
        const std::size_t slots = std::min(options_.cacheBytes / entry, manifest_.frames.size());
        const std::size_t colour = static_cast<std::size_t>(format_.colourWidth) * static_cast<std::size_t>(format_.colourHeight);
        const std::size_t depth = static_cast<std::size_t>(format_.depthWidth) * static_cast<std::size_t>(format_.depthHeight);
        for (std::size_t i = 0; i < slots; ++i) {
            CachedFrame c;
            auto a = arena.allocate<std::uint8_t>(colour * sizeof(Rgb8), "replay.cache.colour");
            if (!a) return std::unexpected(a.error());
            auto b = arena.allocate<std::uint8_t>(depth * sizeof(std::uint16_t), "replay.cache.depth");
            if (!b) return std::unexpected(b.error());
            c.colour = *a;
            c.depth = *b;
            if (format_.labels) {
                auto l = arena.allocate<std::uint8_t>(colour, "replay.cache.labels");
                if (!l) return std::unexpected(l.error());
                c.labels = *l;
            }
            cache_.push_back(c);
        }
    }
    configured_ = !arena.isSizing();
    next_ = 0;
    sequence_ = 0;
    loopOffset_us_ = 0;
    start_ns_ = -1;
    return format_;
}

std::size_t ReplaySource::cacheEntryBytes() const noexcept {
    const std::size_t colour = static_cast<std::size_t>(format_.colourWidth) * static_cast<std::size_t>(format_.colourHeight);
    const std::size_t depth = static_cast<std::size_t>(format_.depthWidth) * static_cast<std::size_t>(format_.depthHeight);
    return colour * sizeof(Rgb8) + depth * sizeof(std::uint16_t) + (format_.labels ? colour : 0);
}

bool ReplaySource::fromCache(std::size_t index, RgbdFrame& frame) noexcept {
    if (index >= cache_.size() || !cache_[index].filled || frame.hasInstances) return false;
    const CachedFrame& c = cache_[index];
    if (frame.hasLabels && !c.hasLabels) return false;
    copyRows(frame.colour, c.colour.data(), true);
    copyRows(frame.depth, c.depth.data(), true);
    if (frame.hasLabels) copyRows(frame.labels, c.labels.data(), true);
    ++cacheHits_;
    return true;
}

void ReplaySource::toCache(std::size_t index, const RgbdFrame& frame) noexcept {
    if (index >= cache_.size()) return;
    CachedFrame& c = cache_[index];
    copyRows(frame.colour, c.colour.data(), false);
    copyRows(frame.depth, c.depth.data(), false);
    c.hasLabels = frame.hasLabels && !c.labels.empty();
    if (c.hasLabels) copyRows(frame.labels, c.labels.data(), false);
    c.filled = true;
}

std::size_t ReplaySource::formatStats(char* out, std::size_t size) const noexcept {
    if (cache_.empty() || size == 0) return 0;
    const int n = std::snprintf(out, size, "replay cache: %zu of %zu frames kept (%.1f MiB), %llu grabs served from it",
                                cache_.size(), manifest_.frames.size(),
                                static_cast<double>(cache_.size() * cacheEntryBytes()) / (1024.0 * 1024.0),
                                static_cast<unsigned long long>(cacheHits_));
    return n <= 0 ? 0 : (static_cast<std::size_t>(n) < size ? static_cast<std::size_t>(n) : size - 1);
}

bool ReplaySource::waitUntilDue(const ReplayFrameEntry& entry, int timeout_ms) noexcept {
    const std::int64_t now = monotonicNs();
    const std::int64_t fromFirst_us = entry.t_us - manifest_.frames.front().t_us + loopOffset_us_;
    if (start_ns_ < 0) {
        start_ns_ = now - fromFirst_us * kNsPerUs;  // the first grab is due at once
    }
    const std::int64_t due = start_ns_ + fromFirst_us * kNsPerUs;
    if (timeout_ms >= 0 && due - now > timeout_ms * kNsPerMs) {
        sleepUntilNs(now + timeout_ms * kNsPerMs);
        return false;
    }
    if (due > now) {
        sleepUntilNs(due);
    }
    return true;
}

Status ReplaySource::decode(const FramePaths& paths, RgbdFrame& frame) noexcept {
    PICKLINE_TRY(reader_.readRgb8(paths.colour.c_str(), frame.colour));
    PICKLINE_TRY(reader_.readGrey16(paths.depth.c_str(), frame.depth));
    if (frame.hasLabels) {
        PICKLINE_TRY(reader_.readGrey8(paths.labels.c_str(), frame.labels));
    }
    if (frame.hasInstances) {
        PICKLINE_TRY(reader_.readGrey16(paths.instances.c_str(), frame.instances));
    }
    return {};
}

GrabResult ReplaySource::grab(RgbdFrame& frame, int timeout_ms) noexcept {
    if (!configured_) {
        return GrabResult::failed(Error::make(ErrorCode::kInternal, "replay: grab() before configure()"));
    }
    // Sizes were fixed by configure(); a mismatch is a bug in the caller, not a bad file.
    const auto colourSized = [&](const auto& view) {
        return view.empty() || (view.width() == format_.colourWidth && view.height() == format_.colourHeight);
    };
    if (frame.colour.width() != format_.colourWidth || frame.colour.height() != format_.colourHeight ||
        frame.depth.width() != format_.depthWidth || frame.depth.height() != format_.depthHeight ||
        !colourSized(frame.labels) || !colourSized(frame.instances)) {
        return GrabResult::failed(Error::make(
            ErrorCode::kInternal, "replay: frame buffers do not match the configured format"));
    }
    if (next_ >= manifest_.frames.size()) {
        if (!options_.loop) return GrabResult::endOfStream();
        next_ = 0;
        loopOffset_us_ += loopPeriod_us_;
    }
    const ReplayFrameEntry& entry = manifest_.frames[next_];
    if (options_.paced && !waitUntilDue(entry, timeout_ms)) {
        return GrabResult::timeout();
    }
    const FramePaths& paths = paths_[next_];
    const std::size_t index = next_;
    ++next_;

    frame.frameId = entry.index;
    frame.sequence = sequence_++;
    frame.colourTimestamp_us = entry.t_us + loopOffset_us_;
    frame.depthTimestamp_us = frame.colourTimestamp_us;  // replayed pairs are registered in time
    // Truth is decoded only into the buffers the caller gave: no buffer, no decoding time.
    frame.hasLabels = !paths.labels.empty() && !frame.labels.empty();
    frame.hasInstances = !paths.instances.empty() && !frame.instances.empty();
    frame.status = FrameStatus::kError;
    if (fromCache(index, frame)) {
        frame.status = FrameStatus::kOk;
        return GrabResult::frame();
    }
    auto decoded = decode(paths, frame);
    if (!decoded) {
        Error e = decoded.error();
        e.prefix("frame %d: ", entry.index);
        return GrabResult::failed(e);
    }
    if (!frame.hasInstances) toCache(index, frame);
    frame.status = FrameStatus::kOk;
    return GrabResult::frame();
}

}  // namespace pickline
