#include "firmware/app/pickline_app.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "drivers/gpio/gpio_lines.hpp"
#include "drivers/watchdog/systemd_notify.hpp"
#include "firmware/app/camera_factory.hpp"
#include "firmware/app/command_line.hpp"
#include "firmware/app/fault_injection.hpp"
#include "firmware/app/hand_eye.hpp"
#include "firmware/app/frame_loop.hpp"
#include "firmware/app/monotonic_clock.hpp"
#include "firmware/app/startup_hold.hpp"
#include "firmware/link/controller_link.hpp"
#include "firmware/protocol/message_text.hpp"
#include "firmware/app/profile_registry.hpp"
#include "firmware/app/segmenter_registry.hpp"

namespace pickline {

namespace {

std::atomic<bool> gStop{false};
std::atomic<int> gSignal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "set from a signal handler");

// systemd's service manager (board/systemd/pickline.service: Type=notify, WatchdogSec): a no-op
// outside systemd.
SystemdNotifier gNotifier;

void onSignal(int signal) {
    gSignal.store(signal);
    gStop.store(true);
}

// Both threads poll their queue this often when it is empty or full: short against a frame
// (33 ms at 30 Hz), long against a syscall.
constexpr long kPollNs = 100 * 1000;

void pollPause() noexcept {
    const timespec ts{0, kPollNs};
    nanosleep(&ts, nullptr);
}

int startupError(const Error& e) {
    std::fprintf(stderr, "pickline: %s\n", e.message());
    return kExitStartupError;
}

const char* linkName(LinkKind kind) {
    switch (kind) {
        case LinkKind::kNone: return "none";
        case LinkKind::kSerial: return "serial";
        case LinkKind::kCan: return "can";
        case LinkKind::kCanLog: return "can_log";
    }
    return "unknown";
}

const char* triggerName(TriggerKind kind) {
    switch (kind) {
        case TriggerKind::kFreeRun: return "free_run";
        case TriggerKind::kGpio: return "gpio";
        case TriggerKind::kCommand: return "command";
    }
    return "unknown";
}

struct Program {
    Config config;
    CommandLine line;
    ProfileSettings settings;
    const ProfileEntry* profileEntry = nullptr;
    std::unique_ptr<CameraSource> source;
    std::unique_ptr<Profile> profile;
    std::unique_ptr<Segmenter> segmenter;  // null with `truth`
    std::vector<std::unique_ptr<Profile>> moreProfiles;  // [link] profiles, for SELECT_PROFILE
    std::vector<Profile*> profiles;                      // profile first, then moreProfiles
    RigidTransform handEye;
    std::unique_ptr<GpioLines> gpio;
    FrameLoopOptions options;
    std::unique_ptr<FrameLoop> loop;
    std::unique_ptr<Arena> arena;
    int targetsFd = -1;
    int profileFd = -1;  // output.profile_out, opened at start-up and written when the run ends
    std::unique_ptr<ControllerLink> link;
    // --inject-faults: the camera and the link the loop sees wrap the real ones.
    std::unique_ptr<FaultyCamera> faultyCamera;
    std::unique_ptr<FaultyLink> faultyLink;
    CameraSource& camera() const { return faultyCamera ? *faultyCamera : *source; }
    bool configValid = false;  // the configuration loaded and passed validateConfig()
};

Status chooseSourceAndProfile(Program& p) {
    const Config& c = p.config;
    p.profileEntry = findProfile(c.pipeline.profile);
    if (p.profileEntry == nullptr) {
        std::string known;
        for (const ProfileEntry& e : profileRegistry()) known += (known.empty() ? "" : ", ") + std::string(e.name);
        return PICKLINE_FAIL(ErrorCode::kNotFound, "unknown profile '%s'; this pickline has: %s",
                             c.pipeline.profile.c_str(), known.c_str());
    }
    p.profile = p.profileEntry->make(p.settings);
    // The camera first: on a board, a missing or misconfigured camera is the first thing to fix.
    auto source = makeCameraSource(c);
    if (!source) return std::unexpected(source.error());
    p.source = std::move(*source);
    return {};
}

// The further profiles of link.profiles ("inspect, litchi_branch"), each made and checked like
// pipeline.profile, so that SELECT_PROFILE only switches between objects configured at start-up.
Status makeSelectableProfiles(Program& p) {
    p.profiles = {p.profile.get()};
    const std::string& list = p.config.link.profiles;
    std::size_t from = 0;
    while (from <= list.size()) {
        std::size_t to = list.find(',', from);
        if (to == std::string::npos) to = list.size();
        std::string name = list.substr(from, to - from);
        while (!name.empty() && name.front() == ' ') name.erase(0, 1);
        while (!name.empty() && name.back() == ' ') name.pop_back();
        from = to + 1;
        if (name.empty()) continue;
        const ProfileEntry* entry = findProfile(name);
        if (entry == nullptr) {
            return PICKLINE_FAIL(ErrorCode::kNotFound, "link.profiles: unknown profile '%s'", name.c_str());
        }
        if (profileIdOf(entry->name) == PL_PROFILE_NONE) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                                 "link.profiles: profile %s has no number in the wire protocol, so "
                                 "SELECT_PROFILE cannot name it", entry->name);
        }
        bool listed = false;
        for (const Profile* q : p.profiles) listed = listed || name == q->name();
        if (listed) continue;  // pipeline.profile may be listed too
        if (p.profiles.size() >= static_cast<std::size_t>(FrameLoop::kMaxProfiles)) {
            return PICKLINE_FAIL(ErrorCode::kCapacity, "link.profiles: at most %d profiles in all",
                                 FrameLoop::kMaxProfiles);
        }
        p.moreProfiles.push_back(entry->make(p.settings));
        p.profiles.push_back(p.moreProfiles.back().get());
    }
    return {};
}

// The segmenter, when some profile reads a label map (a profile without one, such as inspect,
// runs whatever the segmenter setting).
Status makeSegmenterIfNeeded(Program& p) {
    bool needed = false;
    for (const Profile* q : p.profiles) needed = needed || q->needsLabels();
    if (!needed) return {};
    auto segmenter = makeSegmenter(p.config, p.settings);
    if (!segmenter) return std::unexpected(segmenter.error());
    p.segmenter = std::move(*segmenter);
    return {};
}

// [hand_eye]: the quaternion and translation as the transform targets are sent through.
Status makeHandEye(Program& p) {
    if (p.config.handEye.to == HandEyeKind::kNone) return {};
    auto t = handEyeTransform(p.config.handEye);
    if (!t) return std::unexpected(t.error());
    p.handEye = *t;
    p.options.baseFromCamera = &p.handEye;
    return {};
}

// [gpio]: the libgpiod lines, or the stand-in that accepts every call when no chip is named.
Status openGpio(Program& p) {
    const GpioConfig& g = p.config.gpio;
    GpioOptions o;
    o.chip = g.chip;
    o.triggerLine = g.triggerLine;
    o.readyLine = g.readyLine;
    o.faultLine = g.faultLine;
    auto lines = openGpioLines(o);
    if (!lines) return std::unexpected(lines.error());
    p.gpio = std::move(*lines);
    p.options.gpio = p.gpio.get();
    return {};
}

void fillLoopOptions(Program& p) {
    const Config& c = p.config;
    FrameLoopOptions& o = p.options;
    o.segmenter = c.pipeline.segmenter;
    o.segmenterImpl = p.segmenter.get();
    // A live camera keeps its rate, and paced replay behaves like one; fast replay scores every frame.
    o.dropWhenFull = c.camera.source != CameraSourceKind::kReplay || c.camera.paced;
    o.ringSlots = c.limits.frameRing;
    o.maxLines = c.limits.maxLines;
    o.maxFruits = c.limits.maxFruits;
    o.maxBunches = c.limits.maxClusters;
    o.reportEvery = c.output.reportEvery;
    o.consoleFd = STDOUT_FILENO;
    o.maxFrames = p.line.frames;
    o.trigger = c.trigger;
    o.heartbeat_ms = c.link.heartbeat_ms;
    o.frameTimeout_ms = c.camera.frameTimeout_ms;
    o.requestTimeout_ms = c.link.request_timeout_ms;
}

// The link to the end-effector controller from [link]; opened before the loop so that a missing
// device is a start-up error.
Status openLink(Program& p) {
    const LinkConfig& l = p.config.link;
    LinkOptions o;
    switch (l.kind) {
        case LinkKind::kNone: return {};
        case LinkKind::kSerial: o.backend = LinkBackend::kSerial; break;
        case LinkKind::kCan: o.backend = LinkBackend::kCan; break;
        case LinkKind::kCanLog: o.backend = LinkBackend::kCanLog; break;
    }
    o.serialDevice = l.serialDevice;
    o.serialBaud = l.serialBaud;
    o.canInterface = l.canInterface;
    o.canBaseId = l.canBaseId;
    o.canFd = l.canFd;
    o.canLogPath = l.canLogPath;
    o.writeTimeout_ms = l.writeTimeout_ms;
    auto link = openControllerLink(o);
    if (!link) return std::unexpected(link.error());
    p.link = std::move(*link);
    p.options.link = p.link.get();
    return {};
}

// --inject-faults SEED: seeded faults from the camera and the link (fault_injection.hpp).
void injectFaults(Program& p) {
    if (!p.line.injectSeed) return;
    FaultInjectionOptions o;
    o.seed = *p.line.injectSeed;
    o.rate = p.line.faultRate;
    p.faultyCamera = std::make_unique<FaultyCamera>(*p.source, o);
    if (p.link) {
        p.faultyLink = std::make_unique<FaultyLink>(*p.link, o);
        p.options.link = p.faultyLink.get();
    }
}

// The sizing pass learns the exact size; then the one allocation, and the real configuration.
Status configureWithOneArena(Program& p) {
    p.loop = std::make_unique<FrameLoop>();
    Arena sizing = Arena::sizing();
    PICKLINE_TRY(p.loop->configure(p.config, p.options, p.camera(), p.profiles, sizing));
    auto arena = Arena::create(sizing.used());
    if (!arena) return std::unexpected(arena.error());
    p.arena = std::make_unique<Arena>(std::move(*arena));
    PICKLINE_TRY(p.loop->configure(p.config, p.options, p.camera(), p.profiles, *p.arena));
    if (p.arena->used() != sizing.used()) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "arena: sizing pass counted %zu bytes, configuration used %zu",
                             sizing.used(), p.arena->used());
    }
    p.arena->freeze();
    return {};
}

void printStartup(const Program& p) {
    const Config& c = p.config;
    const double mib = 1.0 / (1024.0 * 1024.0);
    std::printf("pickline: configuration %s\n", c.sourceName.c_str());
    std::printf("  profile %s, segmenter %s, [registration] range %.0f-%.0f mm\n", p.profile->name(),
                segmenterName(c.pipeline.segmenter), c.registration.minDepth_mm, c.registration.maxDepth_mm);
    std::printf("  limits: colour %dx%d, depth %dx%d, ring %d slots, %d lines, %d fruits, %d clusters\n",
                c.limits.maxColourWidth, c.limits.maxColourHeight, c.limits.maxDepthWidth,
                c.limits.maxDepthHeight, c.limits.frameRing, c.limits.maxLines, c.limits.maxFruits,
                c.limits.maxClusters);
    std::printf("  targets-out %s, profile-out %s, console every %d frames, link %s\n",
                c.output.targetsOut.empty() ? "none" : c.output.targetsOut.c_str(),
                c.output.profileOut.empty() ? "none" : c.output.profileOut.c_str(), c.output.reportEvery,
                linkName(c.link.kind));
    if (p.line.frames != 0) std::printf("  stop after %llu frames\n", static_cast<unsigned long long>(p.line.frames));
    if (p.segmenter) {
        std::printf("  segmenter: %s\n", p.segmenter->description());
        if (const std::string details = p.segmenter->details(); !details.empty()) std::fputs(details.c_str(), stdout);
    } else if (!p.loop->format().labels) {
        std::printf("  note: the replay has no labels.png; profiles get no label map\n");
    }
    for (const Profile* profile : p.profiles) {
        if (const std::string details = profile->details(); !details.empty()) {
            std::printf("  profile %s:\n", profile->name());
            std::fputs(details.c_str(), stdout);
        }
    }
    if (p.link) {
        std::printf("  link %s: FRAME, LINE, FRUIT, BUNCH and FAULT messages per frame (protocol v%u)", p.link->name(),
                    PL_PROTOCOL_VERSION);
        if (c.link.heartbeat_ms > 0) std::printf(", HEARTBEAT every %d ms", c.link.heartbeat_ms);
        std::printf("\n");
    }
    std::printf("  trigger %s", triggerName(c.trigger));
    if (p.profiles.size() > 1) {
        std::printf("; SELECT_PROFILE may choose");
        for (const Profile* q : p.profiles) std::printf(" %s", q->name());
    }
    std::printf("\n");
    if (p.options.baseFromCamera != nullptr) {
        const Eigen::Vector3d& t = p.handEye.translation_mm;
        std::printf("  hand-eye: targets also in the %s frame (camera origin at %.1f, %.1f, %.1f mm)\n",
                    c.handEye.to == HandEyeKind::kFlange ? "flange" : "base", t.x(), t.y(), t.z());
    }
    std::printf("source: %s\n", p.source->description());
    if (p.line.injectSeed) {
        std::printf("  faults injected on purpose: seed %llu, %g camera faults per grab, %g link faults per "
                    "message%s\n",
                    static_cast<unsigned long long>(*p.line.injectSeed), p.line.faultRate, p.line.faultRate / 4.0,
                    p.faultyLink ? "" : " (no link configured)");
    }
    std::printf("arena: %.1f MiB (%zu bytes) in one allocation; %u frame slots of %.1f MiB\n",
                static_cast<double>(p.arena->capacity()) * mib, p.arena->capacity(), p.loop->ring().slotCount(),
                static_cast<double>(p.loop->ring().slotBytes()) * mib);
    std::fflush(stdout);
}

void installSignals() {
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

// Capture on its own thread (created here, at start-up); the pipeline on this one, which also
// serves the controller between frames. The run ends when the capture has ended and no frame is
// left in the ring (in a triggered mode, a replay's frames wait there for their triggers), or on
// a signal.
// The capture thread grabs, this thread processes and serves the controller. systemd's watchdog is
// fed from this thread, and only while the capture thread is still coming back from the camera
// (a frame, a drop or a timeout: every step ends within the frame timeout): a hang in either
// thread stops the feeding and systemd restarts the service.
void runThreads(FrameLoop& loop, int timeout_ms) {
    std::atomic<bool> captureDone{false};
    std::atomic<std::uint64_t> captureSteps{0};
    // The capture thread never takes the signals: they reach this thread, which stops both.
    sigset_t block;
    sigset_t previous;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &block, &previous);
    std::thread capture([&] {
        while (!gStop.load(std::memory_order_relaxed)) {
            const CaptureStep step = loop.captureStep(timeout_ms);
            captureSteps.fetch_add(1, std::memory_order_relaxed);
            if (step == CaptureStep::kEndOfStream) break;
            if (step == CaptureStep::kWaitingForSlot) pollPause();
        }
        loop.abandonPending();
        captureDone.store(true, std::memory_order_release);
    });
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);

    std::uint64_t stepsAtLastFeed = 0;
    while (true) {
        const std::uint64_t steps = captureSteps.load(std::memory_order_relaxed);
        if (steps != stepsAtLastFeed && gNotifier.feedIfDue(monotonicNs())) stepsAtLastFeed = steps;
        loop.serviceControl();
        if (loop.processStep()) continue;
        if (captureDone.load(std::memory_order_acquire)) {
            while (loop.processStep()) {
            }
            if (loop.waiting() == 0 || gStop.load(std::memory_order_relaxed)) break;
        }
        pollPause();
    }
    capture.join();
    loop.abandonWaiting();
    loop.serviceControl();  // a last heartbeat or link report when one is due
}

void printSummary(const FrameLoop& loop) {
    const FrameCounts n = loop.counts();
    if (gSignal.load() != 0) std::printf("pickline: stopped by %s\n", gSignal.load() == SIGINT ? "SIGINT" : "SIGTERM");
    std::printf("pickline: %llu frames captured, %llu processed, %llu errors, %llu dropped (ring full), "
                "%llu timeouts\n",
                static_cast<unsigned long long>(n.captured), static_cast<unsigned long long>(n.processed),
                static_cast<unsigned long long>(n.errors), static_cast<unsigned long long>(n.dropped),
                static_cast<unsigned long long>(loop.timeouts()));
    if (n.skipped != 0) {
        std::printf("pickline: %llu frames skipped (paused, or no trigger asked for them)\n",
                    static_cast<unsigned long long>(n.skipped));
    }
    const ControlCounts cc = loop.controlCounts();
    if (cc.commands + cc.refused + cc.badCommands + cc.heartbeats + cc.linkFailures != 0) {
        std::printf("pickline: controller: %llu commands done, %llu refused, %llu bad; %llu heartbeats; "
                    "%llu messages lost in %llu link outages; faults active 0x%04x\n",
                    static_cast<unsigned long long>(cc.commands), static_cast<unsigned long long>(cc.refused),
                    static_cast<unsigned long long>(cc.badCommands), static_cast<unsigned long long>(cc.heartbeats),
                    static_cast<unsigned long long>(cc.linkFailures), static_cast<unsigned long long>(cc.linkOutages),
                    loop.faultBits());
    }
    if (loop.writeFailures() != 0) {
        std::printf("pickline: %llu writes of targets or console lines failed\n",
                    static_cast<unsigned long long>(loop.writeFailures()));
    }
    const StageProfiler& prof = loop.profiler();
    std::printf("%-20s %8s %10s %10s %10s %10s\n", "stage", "count", "min_us", "median_us", "p99_us", "max_us");
    for (int i = 0; i < prof.stageCount(); ++i) {
        const StageStats s = prof.stats(i);
        std::printf("%-20s %8llu %10lld %10lld %10lld %10lld\n", s.name, static_cast<unsigned long long>(s.count),
                    static_cast<long long>(s.min_us), static_cast<long long>(s.median_us),
                    static_cast<long long>(s.p99_us), static_cast<long long>(s.max_us));
    }
    std::fflush(stdout);
}

// The per-stage summary into the file opened at start-up, then closed.
Status writeProfile(const FrameLoop& loop, int fd, const std::string& path) {
    std::vector<char> text(1024 + 256 * static_cast<std::size_t>(StageProfiler::kMaxStages));
    const std::size_t n = loop.profiler().formatJson(text.data(), text.size(), loop.counts());
    Status status;
    if (n == 0) status = PICKLINE_FAIL(ErrorCode::kInternal, "%s: profile does not fit its buffer", path.c_str());
    for (std::size_t done = 0; status && done < n;) {
        const ssize_t w = ::write(fd, text.data() + done, n - done);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            status = std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s: write failed", path.c_str()));
            break;
        }
        done += static_cast<std::size_t>(w);
    }
    if (::close(fd) != 0 && status) {
        status = std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s: write failed", path.c_str()));
    }
    return status;
}

// Opens an output file of the run (targets, profile) for writing, making its folder first if
// it does not exist yet; `what` names the setting in the error.
Expected<int> openOutputFile(const std::string& path, const char* what) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(parent, ec);
        if (ec) {
            return std::unexpected(Error::fromErrno(ErrorCode::kIo, ec.value(), "%s %s: cannot make its folder",
                                                    what, path.c_str()));
        }
    }
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s %s", what, path.c_str()));
    return fd;
}

}  // namespace

// Start-up up to a configured frame loop. With `check` (--check, or the probe of --wait-for-fix)
// the targets file, the link and the GPIO lines are left alone. A failure says which fault it is:
// CONFIG (the file, the flags, what they name), MODEL (a model file the segmenter or a profile
// reads: not found, unreadable or malformed) or CAMERA_LOST (the camera refused to open).
Status startUp(Program& p, const std::vector<SectionBinding>& sections, std::uint16_t& fault) {
    fault = PL_FAULT_CONFIG;
    auto config = loadConfig(p.line.configPath.c_str(), sections);
    if (!config) return std::unexpected(config.error());
    p.config = std::move(*config);
    PICKLINE_TRY(applyCommandLine(p.line, p.config));
    PICKLINE_TRY(validateConfig(p.config));
    p.configValid = true;
    PICKLINE_TRY(chooseSourceAndProfile(p));
    PICKLINE_TRY(makeSelectableProfiles(p));
    fault = PL_FAULT_MODEL;
    PICKLINE_TRY(makeSegmenterIfNeeded(p));
    fault = PL_FAULT_CONFIG;
    fillLoopOptions(p);
    PICKLINE_TRY(makeHandEye(p));
    if (!p.config.output.targetsOut.empty()) {
        // Opened before configuring so that the loop writes to it; --check leaves it untouched.
        if (!p.line.check) {
            auto fd = openOutputFile(p.config.output.targetsOut, "--targets-out");
            if (!fd) return std::unexpected(fd.error());
            p.targetsFd = *fd;
        }
        p.options.targetsFd = p.targetsFd;
    }
    if (!p.config.output.profileOut.empty() && !p.line.check) {
        // Opened now so that a path that cannot be written is a start-up error, not one found
        // after the whole run.
        auto fd = openOutputFile(p.config.output.profileOut, "output.profile_out");
        if (!fd) return std::unexpected(fd.error());
        p.profileFd = *fd;
    }
    if (!p.line.check) {
        PICKLINE_TRY(openLink(p));
        PICKLINE_TRY(openGpio(p));
    }
    injectFaults(p);
    auto configured = configureWithOneArena(p);
    if (!configured) {
        // The profiles read their model files here (the citrus SVM); the camera opens here too.
        switch (configured.error().code()) {
            case ErrorCode::kDevice: fault = PL_FAULT_CAMERA_LOST; break;
            case ErrorCode::kNotFound:
            case ErrorCode::kParse:
            case ErrorCode::kFormat:
            case ErrorCode::kIo: fault = PL_FAULT_MODEL; break;
            default: break;
        }
        return configured;
    }
    return {};
}

// --wait-for-fix: a start-up that fails on the configuration or a model holds (startup_hold.hpp)
// until a check-mode start-up succeeds. The controller is reached through the link of the
// configuration when it was valid, else through the one the flags name (--serial, --candump-out).
struct FixProbe {
    const CommandLine* line = nullptr;
};

Status probeStartUp(const CommandLine& line, std::uint16_t& fault, std::unique_ptr<Program>* keep) {
    auto p = std::make_unique<Program>();
    p->line = line;
    p->line.check = true;
    const std::vector<SectionBinding> sections = bindProfileSections(p->settings);
    Status s = startUp(*p, sections, fault);
    if (keep != nullptr) *keep = std::move(p);
    return s;
}

Status retryStartUp(void* context) {
    std::uint16_t fault = 0;
    return probeStartUp(*static_cast<FixProbe*>(context)->line, fault, nullptr);
}

int waitForFix(const CommandLine& line) {
    std::uint16_t fault = 0;
    std::unique_ptr<Program> probe;
    Status s = probeStartUp(line, fault, &probe);
    if (s) return kExitOk;
    // The hold's link and lines, opened here and closed before the real start-up opens its own.
    Program devices;
    devices.line = line;
    if (probe->configValid) {
        devices.config = probe->config;
    } else {
        (void)applyCommandLine(line, devices.config);  // the flags' link over the defaults
    }
    probe.reset();
    if (auto l = openLink(devices); !l) std::fprintf(stderr, "pickline: no link while waiting: %s\n", l.error().message());
    if (auto g = openGpio(devices); !g) std::fprintf(stderr, "pickline: no GPIO while waiting: %s\n", g.error().message());
    StartupHoldOptions o;
    o.link = devices.link.get();
    o.gpio = devices.gpio.get();
    o.notifier = &gNotifier;
    o.consoleFd = STDOUT_FILENO;
    o.heartbeat_ms = devices.config.link.heartbeat_ms;
    o.retry_ms = line.retry_ms;
    StartupHold hold(o);
    installSignals();
    FixProbe context{&line};
    Status held = hold.hold(fault, s.error(), &retryStartUp, &context, gStop);
    if (!held) return startupError(held.error());
    return kExitOk;
}

int runPickline(int argc, const char* const* argv) {
    auto line = parseCommandLine(argc, argv);
    if (!line) {
        std::fprintf(stderr, "pickline: %s\n(pickline --help lists the options)\n", line.error().message());
        return kExitUsage;
    }
    if (line->help) {
        std::fputs(usageText().c_str(), stdout);
        return kExitOk;
    }
    if (!line->check) {
        if (auto n = gNotifier.open(); !n) std::fprintf(stderr, "pickline: systemd notification off: %s\n", n.error().message());
    }
    if (line->waitForFix && !line->check) {
        if (const int rc = waitForFix(*line); rc != kExitOk) return rc;
        if (gStop.load()) return kExitOk;
    }
    Program p;
    p.line = *line;
    const std::vector<SectionBinding> sections = bindProfileSections(p.settings);
    std::uint16_t fault = 0;
    if (auto s = startUp(p, sections, fault); !s) return startupError(s.error());
    printStartup(p);
    if (p.line.check) {
        std::printf("effective configuration:\n%s", describeConfig(p.config, sections).c_str());
        std::printf("pickline: configuration OK\n");
        return kExitOk;
    }
    installSignals();
    (void)gNotifier.ready();
    {
        char text[160];
        std::snprintf(text, sizeof text, "running profile %s", p.config.pipeline.profile.c_str());
        (void)gNotifier.status(text);
    }
    runThreads(*p.loop, p.config.camera.frameTimeout_ms);
    (void)gNotifier.stopping();
    printSummary(*p.loop);
    if (char stats[512]; p.camera().formatStats(stats, sizeof stats) != 0) std::printf("pickline: %s\n", stats);
    if (p.faultyLink) {
        std::printf("pickline: link faults injected: %llu outages, %llu sends refused\n",
                    static_cast<unsigned long long>(p.faultyLink->injectedOutages()),
                    static_cast<unsigned long long>(p.faultyLink->injectedFailures()));
    }
    if (p.link) {
        const LinkStats& ls = p.link->stats();
        std::printf("pickline: link %s: %llu messages sent, %llu send failures%s\n", p.link->name(),
                    static_cast<unsigned long long>(ls.messagesSent),
                    static_cast<unsigned long long>(ls.sendFailures), ls.peerLost ? ", peer lost" : "");
    }
    if (p.targetsFd >= 0 && ::close(p.targetsFd) != 0) {
        return startupError(Error::fromErrno(ErrorCode::kIo, errno, "--targets-out %s",
                                             p.config.output.targetsOut.c_str()));
    }
    if (p.profileFd >= 0) {
        const int fd = std::exchange(p.profileFd, -1);
        if (auto s = writeProfile(*p.loop, fd, p.config.output.profileOut); !s) return startupError(s.error());
    }
    return kExitOk;
}

}  // namespace pickline
