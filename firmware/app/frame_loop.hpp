// The per-frame loop, as two halves that two threads drive (pickline_app.cpp), or one test:
//
//   captureStep()  capture thread: grab into the slot it owns, hand it over for an empty one.
//   processStep()  pipeline thread: take a filled slot, run the profile, write the targets line,
//                  the console line and the profiler samples, give the slot back.
//
// Neither allocates, throws or takes a lock after configure(). When the ring is full the capture
// either drops the frame it just grabbed (dropWhenFull: a live camera, or paced replay, which
// behave like a camera that keeps its rate) or keeps it and waits for a slot (replay as fast as
// possible, where every frame should be scored). Dropped frames are counted and reported.
//
//   serviceControl()  pipeline thread, between frames: the controller's commands (TRIGGER,
//                  SELECT_PROFILE, PAUSE, RESUME, CLEAR_FAULTS, PING, SURVEY, CLOSE_SHOT, each
//                  answered with an ACK), the GPIO trigger edge, the heartbeat, the fault line,
//                  the link's health, and the deadline of pending SURVEY / CLOSE_SHOT requests.
//
// The two-stage protocol: SURVEY is a trigger whose frame bunch_survey processes; its FRAME
// carries a new survey id and its BUNCH messages (survey id, index) name each bunch. CLOSE_SHOT
// names one bunch of the last survey sent; its frame is processed by stem_close and goes out with
// that survey id and bunch index. A bunch the last survey did not send is refused at once (NACK,
// FAULT unknown_bunch); a request still without its frame after requestTimeout_ms is dropped
// (FAULT request_timeout).
//
// Trigger modes: free_run processes every frame; gpio and command process one frame per trigger.
// A live source (dropWhenFull) then skips frames grabbed before the trigger, so the frame
// processed is one taken after it; a replay keeps its frames in the ring until triggers take them
// in order. Paused, no frame is processed (live frames are skipped, replay frames wait). Skipped
// frames are counted. A link that fails is not waited for: messages are dropped and counted
// while it is down, reported on the console at most once a second, and a FAULT message tells the
// controller how many were lost once the link takes messages again.
//
// Faults clear themselves when their cause goes (each clear is a FAULT with active = 0 and a
// console line; the fault line drops with the last one): camera faults (timeout, lost, bad
// frame) with the next frame captured whole, PIPELINE with the next frame the profile
// processes, the link's faults when it takes messages again (or, after a hung-up peer, once it
// is reopened and polled), BAD_COMMAND with the next valid command, UNKNOWN_BUNCH with the next
// CLOSE_SHOT accepted, REQUEST_TIMEOUT with the next survey or close shot answered. CLEAR_FAULTS
// clears all.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>

#include "algorithms/segmentation/segmenter.hpp"
#include "drivers/camera/camera_source.hpp"
#include "firmware/link/controller_link.hpp"
#include "drivers/gpio/gpio_lines.hpp"
#include "firmware/app/frame_ring.hpp"
#include "firmware/app/frame_targets.hpp"
#include "firmware/app/profile.hpp"
#include "firmware/app/stage_profiler.hpp"
#include "firmware/app/stage_timer.hpp"
#include "firmware/config/config.hpp"

namespace pickline {

struct FrameLoopOptions {
    SegmenterKind segmenter = SegmenterKind::kTruth;
    // The segmenter that makes each frame's label map (borrowed; null with `truth`, or when the
    // profile reads no labels).
    Segmenter* segmenterImpl = nullptr;
    bool dropWhenFull = true;       // see the header comment
    int ringSlots = 4;              // limits.frame_ring
    int maxLines = 32;              // limits: sizes of the target lists
    int maxFruits = 256;
    int maxBunches = 64;
    int reportEvery = 1;            // console line every N processed frames; 0: none
    int consoleFd = -1;             // where console lines go; -1: nowhere
    int targetsFd = -1;             // where targets lines go; -1: nowhere
    std::uint64_t maxFrames = 0;    // capture stops after this many frames handed over; 0: never
    // Where each frame's targets go besides the targets file: the end-effector controller
    // (borrowed; null: nowhere). Camera-frame messages, and base-frame ones too when
    // baseFromCamera is set.
    ControllerLink* link = nullptr;
    const RigidTransform* baseFromCamera = nullptr;
    TriggerKind trigger = TriggerKind::kFreeRun;
    GpioLines* gpio = nullptr;      // ready/fault outputs, trigger input (borrowed; null: none)
    int heartbeat_ms = 0;           // HEARTBEAT period on the link; 0: none
    int frameTimeout_ms = 1000;     // camera.frame_timeout_ms, for the console's stall message
    int requestTimeout_ms = 0;      // link.request_timeout_ms: SURVEY / CLOSE_SHOT deadline; 0: none
};

struct ControlCounts {
    std::uint64_t commands = 0;       // commands acted on and acknowledged OK
    std::uint64_t refused = 0;        // well-formed commands answered with a NACK
    std::uint64_t badCommands = 0;    // commands the link's intake refused, and broken frames
    std::uint64_t heartbeats = 0;
    std::uint64_t linkFailures = 0;   // messages the link did not take (failed or dropped while down)
    std::uint64_t linkOutages = 0;    // times the link went down
};

enum class CaptureStep : std::uint8_t {
    kHandedOver,      // a frame (good or failed) went to the pipeline
    kDropped,         // a frame was grabbed but the ring was full
    kWaitingForSlot,  // the frame is kept; call again once the pipeline frees a slot
    kTimeout,         // the source had no frame in time
    kEndOfStream,     // the source ended, or maxFrames were handed over
};

class FrameLoop {
public:
    FrameLoop() = default;
    FrameLoop(const FrameLoop&) = delete;
    FrameLoop& operator=(const FrameLoop&) = delete;

    // Configures the source, the ring, the profile, the target lists, the line buffers and the
    // profiler from `arena`. Run on a sizing arena first, then on the real one.
    Status configure(const Config& config, const FrameLoopOptions& options, CameraSource& source,
                     Profile& profile, Arena& arena);
    // Several profiles, all configured into the arena; profiles[0] runs first, SELECT_PROFILE
    // switches between them (by their pl_profile number) without allocating.
    Status configure(const Config& config, const FrameLoopOptions& options, CameraSource& source,
                     std::span<Profile* const> profiles, Arena& arena);
    static constexpr int kMaxProfiles = 8;

    CaptureStep captureStep(int timeout_ms) noexcept;   // capture thread only
    bool processStep() noexcept;                        // pipeline thread only; false: nothing waits
    // At shutdown (capture thread): a frame kept while waiting for a slot counts as dropped.
    void abandonPending() noexcept;
    // Pipeline thread, between frames (never blocks: polls with zero timeouts).
    void serviceControl() noexcept;
    // At shutdown (pipeline thread): frames still waiting for a trigger count as skipped.
    void abandonWaiting() noexcept;
    // Frames in the ring waiting for the pipeline.
    std::size_t waiting() const noexcept { return ring_.filled().size(); }
    bool paused() const noexcept { return paused_; }
    const Profile& activeProfile() const noexcept { return *profiles_[active_]; }
    std::uint16_t faultBits() const noexcept { return faultBits_; }
    pl_heartbeat heartbeat() const noexcept;
    ControlCounts controlCounts() const noexcept { return control_; }
    // 2 (error) for faults that stop the harvest (camera lost, link down, configuration, model),
    // 1 (warning) for the rest.
    static std::uint8_t faultSeverity(std::uint16_t code) noexcept;

    FrameCounts counts() const noexcept;
    std::uint64_t timeouts() const noexcept { return timeouts_.load(std::memory_order_relaxed); }
    std::uint64_t writeFailures() const noexcept { return writeFailures_; }
    const StageProfiler& profiler() const noexcept { return profiler_; }
    const CameraFormat& format() const noexcept { return format_; }
    const FrameRing& ring() const noexcept { return ring_; }
    // The last targets line written (for tests), without its newline.
    std::span<const char> lastTargetsLine() const noexcept { return {lineBuffer_.data(), lastLineBytes_}; }

private:
    const char* segmentFrame(const RgbdFrame& frame, ConstLabelView& labels) noexcept;
    void resetControl() noexcept;
    static void onCommand(void* self, const pl_command& command, std::uint8_t seq);
    void handleCommand(const pl_command& command) noexcept;
    void answer(const pl_command& command, std::uint8_t result) noexcept;
    // What a pending trigger asks for: a plain frame, a survey's, or a close shot of one bunch.
    enum class Request : std::uint8_t { kFrame, kSurvey, kCloseShot };
    struct PendingTrigger {
        Request request = Request::kFrame;
        std::uint16_t survey = 0;            // kCloseShot: the survey the bunch belongs to
        std::uint8_t bunch = 0;              // kCloseShot: its index in that survey
        std::int64_t at_ns = 0;              // when it was accepted
    };
    static constexpr std::uint32_t kMaxPendingTriggers = 8;
    // TRIGGER's rules (command trigger mode, not paused, at most kMaxPendingTriggers): the ack
    // result; on PL_ACK_OK one more frame is asked for, of the kind `t` says.
    std::uint8_t queueTrigger(const PendingTrigger& t) noexcept;
    PendingTrigger popTrigger() noexcept;    // the oldest pending trigger
    void closeShot(const pl_command& command) noexcept;
    // Bunches a frame sends: at most 255, indexed 0..254 by a byte.
    std::size_t sentBunches() const noexcept {
        return targets_.bunches.size() > 255 ? 255 : targets_.bunches.size();
    }
    // A SURVEY or CLOSE_SHOT that waited longer than requestTimeout_ms: dropped, FAULT sent.
    void expireRequests(std::int64_t now_ns) noexcept;
    int profileIndex(std::uint8_t id) const noexcept;  // of profiles_, -1 when not configured
    void raiseFault(std::uint16_t code, std::uint32_t frameId, std::uint16_t detail) noexcept;
    // Latches `code` without a FAULT message (the caller sends one); the console hears of it
    // when it was not latched yet.
    void latchFault(std::uint16_t code, const char* why) noexcept;
    // A latched fault whose cause went away: FAULT with active = 0 (detail: what the caller
    // counted), console line, fault line low when it was the last one.
    void clearFault(std::uint16_t code, std::uint16_t detail) noexcept;
    // The FAULT message of `code` (its severity and count) to the controller.
    void sendFault(std::uint16_t code, bool active, std::uint32_t frameId, std::uint16_t detail) noexcept;
    void clearFaults() noexcept;
    void linkBack(std::int64_t now_ns) noexcept;
    bool mayProcess() const noexcept;
    void skipStale() noexcept;
    void setReady(bool ready) noexcept;
    void updateFaultLine() noexcept;
    bool sendToLink(const pl_message& message) noexcept;
    void reportLink(std::int64_t now_ns, bool force) noexcept;
    void writeText(const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));
    void writeLines(const FrameSlot& slot, const char* error) noexcept;
    void sendToController(const FrameSlot& slot, const char* error) noexcept;
    void writeConsole(const FrameSlot& slot, const char* error) noexcept;
    void writeAll(int fd, const char* data, std::size_t size) noexcept;

    FrameLoopOptions options_;
    CameraSource* source_ = nullptr;
    Profile* profiles_[kMaxProfiles] = {};
    std::uint8_t profileIds_[kMaxProfiles] = {};
    int profileCount_ = 0;
    int active_ = 0;
    CameraFormat format_;
    FrameRing ring_;
    FrameTargets targets_;
    StageTimer timer_;
    StageProfiler profiler_;
    std::span<std::uint8_t> predicted_;
    Status segmentStatus_;               // keeps the last segmenter error's message alive  // the segmenter's label map, colour resolution
    std::span<char> lineBuffer_;
    std::size_t lastLineBytes_ = 0;
    char console_[1024] = {};

    // Capture thread.
    std::uint32_t current_ = 0;   // the slot the capture owns
    bool pending_ = false;        // current_ holds a grabbed frame not yet handed over
    std::uint64_t handedOver_ = 0;
    std::atomic<std::uint64_t> captured_{0};
    std::atomic<std::uint64_t> dropped_{0};
    std::atomic<std::uint64_t> timeouts_{0};
    // Pipeline thread.
    std::atomic<std::uint64_t> processed_{0};
    std::atomic<std::uint64_t> errors_{0};
    std::atomic<std::uint64_t> skipped_{0};
    std::uint64_t writeFailures_ = 0;
    // Pipeline thread: control state.
    bool paused_ = false;
    std::uint32_t triggers_ = 0;            // triggers not yet given a frame
    std::int64_t triggerAt_ns_ = 0;         // when the oldest of them came
    PendingTrigger pendingTriggers_[kMaxPendingTriggers];  // [0] oldest, triggers_ of them
    std::uint16_t lastSurveyId_ = 0;        // the last survey id given (1..65535, then 1 again)
    std::uint16_t frameSurveyId_ = 0;       // the frame being processed answers this survey (or is
                                            // a close shot of its bunch); 0 none
    bool frameCloseShot_ = false;           // the frame being processed is a close shot ...
    std::uint8_t frameBunch_ = 0;           // ... of this bunch of survey frameSurveyId_
    std::uint16_t answeredSurvey_ = 0;      // the last survey whose bunch list was sent; 0 none
    std::uint8_t answeredBunches_ = 0;      // how many bunches it sent
    bool ready_ = false;                    // last value set on the ready line
    bool faultLine_ = false;
    bool linesSet_ = false;                 // the lines were set at least once
    std::uint16_t faultBits_ = 0;
    std::uint16_t faultCounts_[16] = {};
    std::uint32_t lastFrameId_ = 0;
    std::int64_t start_ns_ = 0;
    std::int64_t nextHeartbeat_ns_ = 0;
    std::uint64_t seenReceiveErrors_ = 0;   // link receive errors + refused commands seen so far
    std::uint64_t seenTimeouts_ = 0;        // capture timeouts seen so far
    ControlCounts control_;
    // Link health (pipeline thread).
    bool linkDown_ = false;
    bool downByPoll_ = false;               // the outage began with a failed poll (peer gone)
    std::int64_t retryAt_ns_ = 0;
    std::int64_t lastReport_ns_ = 0;
    std::uint64_t failuresUnreported_ = 0;
    std::uint64_t failuresThisOutage_ = 0;
    std::uint16_t lastLinkFault_ = 0;
    char linkError_[Error::kMaxMessage] = {};
};

}  // namespace pickline
