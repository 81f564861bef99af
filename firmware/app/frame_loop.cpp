#include "firmware/app/frame_loop.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "firmware/protocol/message_text.hpp"
#include "firmware/protocol/target_encoding.hpp"
#include "firmware/app/monotonic_clock.hpp"
#include "firmware/app/targets_json.hpp"
#include "firmware/app/text_buffer.hpp"

namespace pickline {

namespace {

// Room for one targets line: the fixed keys and every stage, an escaped error message, and
// each list entry at its longest (every number printed with its full width).
std::size_t lineBytesFor(const FrameLoopOptions& o) noexcept {
    return 1024 + 64 * StageTimer::kMaxStages + 6 * Error::kMaxMessage +
           512 * static_cast<std::size_t>(o.maxLines) + 384 * static_cast<std::size_t>(o.maxFruits) +
           384 * static_cast<std::size_t>(o.maxBunches);
}

const char* const kNoLabels =
    "no label map for this frame: the profile needs one (--segmenter truth needs labels.png)";
const char* const kNoColour = "no colour image in this frame: the segmenter needs one";

}  // namespace

Status FrameLoop::configure(const Config& config, const FrameLoopOptions& options, CameraSource& source,
                            Profile& profile, Arena& arena) {
    Profile* const one[] = {&profile};
    return configure(config, options, source, one, arena);
}

Status FrameLoop::configure(const Config& config, const FrameLoopOptions& options, CameraSource& source,
                            std::span<Profile* const> profiles, Arena& arena) {
    if (profiles.empty() || profiles.size() > static_cast<std::size_t>(kMaxProfiles)) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "frame loop: %zu profiles, 1 to %d allowed",
                             profiles.size(), kMaxProfiles);
    }
    options_ = options;
    source_ = &source;
    profileCount_ = static_cast<int>(profiles.size());
    active_ = 0;
    for (int i = 0; i < profileCount_; ++i) {
        profiles_[i] = profiles[static_cast<std::size_t>(i)];
        profileIds_[i] = profileIdOf(profiles_[i]->name());
        for (int j = 0; j < i; ++j) {
            if (profileIds_[j] == profileIds_[i]) {
                return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "frame loop: profile %s is listed twice",
                                     profiles_[i]->name());
            }
        }
    }
    auto format = source.configure(arena);
    if (!format) return std::unexpected(format.error());
    format_ = *format;
    if (format_.colourWidth > config.limits.maxColourWidth || format_.colourHeight > config.limits.maxColourHeight ||
        format_.depthWidth > config.limits.maxDepthWidth || format_.depthHeight > config.limits.maxDepthHeight) {
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "%s: colour %dx%d / depth %dx%d exceed limits max_colour %dx%d / max_depth %dx%d",
                             source.description(), format_.colourWidth, format_.colourHeight,
                             format_.depthWidth, format_.depthHeight, config.limits.maxColourWidth,
                             config.limits.maxColourHeight, config.limits.maxDepthWidth,
                             config.limits.maxDepthHeight);
    }
    FrameRingOptions ring;
    ring.slots = options.ringSlots;
    // Truth labels are decoded only when they are the label map the profile gets.
    ring.labels = options.segmenter == SegmenterKind::kTruth && format_.labels;
    ring.instances = false;  // no profile reads truth instances
    PICKLINE_TRY(ring_.configure(ring, format_, arena));
    predicted_ = {};
    if (options.segmenterImpl != nullptr) {
        PICKLINE_TRY(options.segmenterImpl->configure(format_.colourWidth, format_.colourHeight, arena));
        auto predicted = arena.allocate<std::uint8_t>(
            static_cast<std::size_t>(format_.colourWidth) * static_cast<std::size_t>(format_.colourHeight),
            "segmenter.labels");
        if (!predicted) return std::unexpected(predicted.error());
        predicted_ = *predicted;
    }
    for (int i = 0; i < profileCount_; ++i) {
        PICKLINE_TRY(profiles_[i]->configure(config, format_.calibration, arena));
    }
    PICKLINE_TRY(targets_.lines.configure(static_cast<std::size_t>(options.maxLines), arena, "targets.lines"));
    PICKLINE_TRY(targets_.fruits.configure(static_cast<std::size_t>(options.maxFruits), arena, "targets.fruits"));
    PICKLINE_TRY(targets_.bunches.configure(static_cast<std::size_t>(options.maxBunches), arena, "targets.bunches"));
    auto line = arena.allocate<char>(lineBytesFor(options), "targets.line_buffer");
    if (!line) return std::unexpected(line.error());
    lineBuffer_ = *line;
    lastLineBytes_ = 0;
    PICKLINE_TRY(profiler_.configure(arena));
    pending_ = false;
    handedOver_ = 0;
    captured_ = dropped_ = timeouts_ = processed_ = errors_ = skipped_ = 0;
    writeFailures_ = 0;
    resetControl();
    if (!arena.isSizing() && !ring_.empty().pop(current_)) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "frame ring: no empty slot at start");
    }
    return {};
}

CaptureStep FrameLoop::captureStep(int timeout_ms) noexcept {
    if (!pending_) {
        if (options_.maxFrames != 0 && handedOver_ >= options_.maxFrames) return CaptureStep::kEndOfStream;
        FrameSlot& slot = ring_.slot(current_);
        const std::int64_t start = monotonicNs();
        const GrabResult r = source_->grab(slot.frame, timeout_ms);
        slot.grabbed_ns = monotonicNs();
        slot.grab_us = (slot.grabbed_ns - start + 500) / 1000;
        switch (r.outcome()) {
            case GrabOutcome::kTimeout:
                timeouts_.fetch_add(1, std::memory_order_relaxed);
                return CaptureStep::kTimeout;
            case GrabOutcome::kEndOfStream:
                return CaptureStep::kEndOfStream;
            case GrabOutcome::kFrame:
                slot.error.reset();
                break;
            case GrabOutcome::kError:
                slot.error = *r.error();
                break;
        }
        slot.outcome = r.outcome();
        pending_ = true;
        captured_.fetch_add(1, std::memory_order_relaxed);
    }
    std::uint32_t next = 0;
    if (ring_.empty().pop(next)) {
        // Cannot fail: there are as many cells as slots, and this slot is in neither queue.
        ring_.filled().push(current_);
        current_ = next;
        pending_ = false;
        ++handedOver_;
        return CaptureStep::kHandedOver;
    }
    if (options_.dropWhenFull) {
        pending_ = false;
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return CaptureStep::kDropped;
    }
    return CaptureStep::kWaitingForSlot;
}

void FrameLoop::abandonPending() noexcept {
    if (!pending_) return;
    pending_ = false;
    dropped_.fetch_add(1, std::memory_order_relaxed);
}

bool FrameLoop::processStep() noexcept {
    if (!mayProcess()) {
        skipStale();
        return false;
    }
    std::uint32_t index = 0;
    if (!ring_.filled().pop(index)) return false;
    FrameSlot& slot = ring_.slot(index);
    if (options_.trigger != TriggerKind::kFreeRun) {
        if (options_.dropWhenFull && slot.grabbed_ns < triggerAt_ns_) {
            // Grabbed before the trigger: not the frame the controller asked for.
            skipped_.fetch_add(1, std::memory_order_relaxed);
            ring_.empty().push(index);
            return true;
        }
        const PendingTrigger t = popTrigger();
        triggerAt_ns_ = monotonicNs();  // a further trigger waits for a frame after this one
        frameSurveyId_ = 0;
        frameCloseShot_ = false;
        frameBunch_ = 0;
        if (t.request == Request::kSurvey) {
            lastSurveyId_ = static_cast<std::uint16_t>(lastSurveyId_ == 0xFFFF ? 1 : lastSurveyId_ + 1);
            frameSurveyId_ = lastSurveyId_;
            if (const int i = profileIndex(PL_PROFILE_BUNCH_SURVEY); i >= 0) active_ = i;
        } else if (t.request == Request::kCloseShot) {
            frameSurveyId_ = t.survey;
            frameCloseShot_ = true;
            frameBunch_ = t.bunch;
            if (const int i = profileIndex(PL_PROFILE_STEM_CLOSE); i >= 0) active_ = i;
        }
    } else {
        frameSurveyId_ = 0;
        frameCloseShot_ = false;
        frameBunch_ = 0;
    }
    Profile* const profile = profiles_[active_];
    setReady(false);
    const std::int64_t start = monotonicNs();
    timer_.reset();
    targets_.clear();
    timer_.record("capture", slot.grab_us);

    const char* error = nullptr;
    Status status;
    if (slot.outcome == GrabOutcome::kError) {
        error = slot.error ? slot.error->message() : "capture failed";
    } else {
        ConstLabelView labels;
        if (options_.segmenterImpl != nullptr) {
            error = segmentFrame(slot.frame, labels);
        } else if (options_.segmenter == SegmenterKind::kTruth && slot.frame.hasLabels) {
            labels = slot.frame.labels;
        }
        if (error != nullptr) {
            // reported below
        } else if (profile->needsLabels() && labels.empty()) {
            error = kNoLabels;
        } else {
            status = profile->process(slot.frame, labels, targets_, timer_);
            if (!status) error = status.error().message();
        }
    }
    if (error != nullptr) targets_.clear();  // no half-made targets from a failed frame
    timer_.record("total", slot.grab_us + (monotonicNs() - start + 500) / 1000);

    const std::int64_t outputStart = monotonicNs();
    writeLines(slot, error);
    sendToController(slot, error);
    profiler_.add(timer_);
    profiler_.add("output", (monotonicNs() - outputStart + 500) / 1000);
    if (error != nullptr) errors_.fetch_add(1, std::memory_order_relaxed);
    processed_.fetch_add(1, std::memory_order_relaxed);
    ring_.empty().push(index);  // last: the slot's error message was in use until here
    setReady(!paused_);
    return true;
}

// The segmenter's label map for this frame, timed as the "segment" stage; the error message, or null.
const char* FrameLoop::segmentFrame(const RgbdFrame& frame, ConstLabelView& labels) noexcept {
    const ConstColourView colour = frame.colour;
    if (colour.empty()) return kNoColour;
    const LabelView out = LabelView::packed(predicted_.data(), colour.width(), colour.height());
    timer_.begin("segment");
    segmentStatus_ = options_.segmenterImpl->segment(colour, out);
    timer_.end();
    if (!segmentStatus_) return segmentStatus_.error().message();
    labels = out;
    return nullptr;
}

void FrameLoop::writeLines(const FrameSlot& slot, const char* error) noexcept {
    TextBuffer line(lineBuffer_.data(), lineBuffer_.size());
    TargetsLine t;
    t.frameId = slot.frame.frameId;
    t.t_us = slot.frame.colourTimestamp_us;
    t.profile = profiles_[active_]->name();
    t.error = error;
    t.targets = &targets_;
    t.outputs = profiles_[active_]->outputs();
    t.stages = &timer_;
    if (!formatTargetsLine(line, t)) {
        line.clear();
        t.error = "targets line does not fit its buffer (limits too small for this frame)";
        t.targets = nullptr;
        formatTargetsLine(line, t);
    }
    lastLineBytes_ = line.size() > 0 ? line.size() - 1 : 0;
    if (options_.targetsFd >= 0) writeAll(options_.targetsFd, line.data(), line.size());
    const std::uint64_t n = processed_.load(std::memory_order_relaxed);
    if (options_.consoleFd >= 0 && options_.reportEvery > 0 &&
        n % static_cast<std::uint64_t>(options_.reportEvery) == 0) {
        writeConsole(slot, error);
    }
}

void FrameLoop::sendToController(const FrameSlot& slot, const char* error) noexcept {
    const auto frameId = static_cast<std::uint32_t>(slot.frame.frameId < 0 ? 0 : slot.frame.frameId);
    lastFrameId_ = frameId;
    if (frameSurveyId_ != 0 && !frameCloseShot_) {
        // A survey's answer: the bunches a CLOSE_SHOT may name from now on (none when it failed).
        answeredSurvey_ = frameSurveyId_;
        answeredBunches_ = static_cast<std::uint8_t>(error != nullptr ? 0 : sentBunches());
    }
    // A camera that vanished (ErrorCode::kDevice from the source) is an error-level fault, a bad
    // frame or a failed profile a warning.
    const std::uint16_t code = slot.outcome != GrabOutcome::kError ? std::uint16_t{PL_FAULT_PIPELINE}
                               : slot.error && slot.error->code() == ErrorCode::kDevice
                                   ? std::uint16_t{PL_FAULT_CAMERA_LOST}
                                   : std::uint16_t{PL_FAULT_BAD_FRAME};
    if (error != nullptr) {
        // The fault is latched for the heartbeat and the fault line, and sent after FRAME.
        latchFault(code, error);
    }
    if (slot.outcome == GrabOutcome::kFrame) {
        // A frame captured whole: whatever kept the camera from giving one has gone.
        clearFault(PL_FAULT_CAMERA_TIMEOUT, 0);
        clearFault(PL_FAULT_CAMERA_LOST, 0);
        clearFault(PL_FAULT_BAD_FRAME, 0);
        if (error == nullptr) clearFault(PL_FAULT_PIPELINE, 0);
    }
    // A survey or close shot answered: the requests work again.
    if (frameSurveyId_ != 0) clearFault(PL_FAULT_REQUEST_TIMEOUT, 0);
    if (options_.link == nullptr) return;
    const int refs = options_.baseFromCamera != nullptr ? 2 : 1;
    pl_message m{};
    m.type = PL_MSG_FRAME;
    m.u.frame.frame_id = frameId;
    m.u.frame.status = error != nullptr ? PL_FRAME_ERROR
                       : (targets_.lines.overflowCount() + targets_.fruits.overflowCount() +
                                      targets_.bunches.overflowCount() > 0
                                  ? PL_FRAME_PARTIAL
                                  : PL_FRAME_OK);
    m.u.frame.profile = profileIds_[active_];
    m.u.frame.t_ms = static_cast<std::uint32_t>(slot.frame.colourTimestamp_us / 1000);
    m.u.frame.line_count = static_cast<std::uint8_t>(targets_.lines.size() > 255 ? 255 : targets_.lines.size());
    m.u.frame.fruit_count = static_cast<std::uint8_t>(targets_.fruits.size() > 255 ? 255 : targets_.fruits.size());
    m.u.frame.bunch_count = static_cast<std::uint8_t>(sentBunches());
    const std::int64_t total_us = timer_.count() > 0 ? timer_.us(timer_.count() - 1) : 0;
    m.u.frame.latency_ms = static_cast<std::uint8_t>(total_us / 1000 > 255 ? 255 : total_us / 1000);
    m.u.frame.survey_id = frameSurveyId_;
    m.u.frame.bunch_index = frameBunch_;
    (void)sendToLink(m);
    if (error != nullptr) {
        pl_message f{};
        f.type = PL_MSG_FAULT;
        f.u.fault.code = code;
        f.u.fault.active = 1;
        f.u.fault.severity = faultSeverity(code);
        f.u.fault.count = faultCounts_[f.u.fault.code];
        f.u.fault.frame_id = frameId;
        (void)sendToLink(f);
        return;
    }
    for (int r = 0; r < refs; ++r) {
        const RigidTransform* t = r == 0 ? nullptr : options_.baseFromCamera;
        for (std::size_t i = 0; i < targets_.lines.size(); ++i) {
            (void)sendToLink(encodeLine(targets_.lines[i], frameId, static_cast<std::uint8_t>(i), t));
        }
        for (std::size_t i = 0; i < targets_.fruits.size(); ++i) {
            (void)sendToLink(encodeFruit(targets_.fruits[i], frameId, static_cast<std::uint8_t>(i), t));
        }
    }
    // Bunches once, in picking order: each message carries the camera and the robot frame.
    const std::size_t bunches = sentBunches();
    for (std::size_t i = 0; i < bunches; ++i) {
        (void)sendToLink(encodeBunch(targets_.bunches[i], frameId, static_cast<std::uint8_t>(i), frameSurveyId_));
    }
}

void FrameLoop::writeConsole(const FrameSlot& slot, const char* error) noexcept {
    TextBuffer out(console_, sizeof console_);
    out.append("frame %lld ", static_cast<long long>(slot.frame.frameId));
    if (error != nullptr) {
        out.append("error: %s", error);
    } else {
        out.append("ok: %s", targets_.summary[0] != '\0' ? targets_.summary : "-");
        if (profiles_[active_]->outputs() & kTargetLines) out.append(", %zu lines", targets_.lines.size());
        if (profiles_[active_]->outputs() & kTargetFruits) out.append(", %zu fruits", targets_.fruits.size());
        if (profiles_[active_]->outputs() & kTargetBunches) out.append(", %zu bunches", targets_.bunches.size());
    }
    out.append(" |");
    for (int i = 0; i < timer_.count(); ++i) {
        out.append(" %s %.2f ms", timer_.name(i), static_cast<double>(timer_.us(i)) / 1000.0);
    }
    std::size_t n = out.size();  // on overflow: what fitted, always < sizeof console_
    if (out.overflow() && n + 4 <= sizeof console_) {
        std::memcpy(console_ + n, "...", 3);
        n += 3;
    }
    console_[n++] = '\n';
    writeAll(options_.consoleFd, console_, n);
}

void FrameLoop::writeAll(int fd, const char* data, std::size_t size) noexcept {
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            ++writeFailures_;
            return;
        }
        data += n;
        size -= static_cast<std::size_t>(n);
    }
}

FrameCounts FrameLoop::counts() const noexcept {
    FrameCounts c;
    c.captured = captured_.load(std::memory_order_relaxed);
    c.processed = processed_.load(std::memory_order_relaxed);
    c.errors = errors_.load(std::memory_order_relaxed);
    c.dropped = dropped_.load(std::memory_order_relaxed);
    c.skipped = skipped_.load(std::memory_order_relaxed);
    return c;
}

}  // namespace pickline
