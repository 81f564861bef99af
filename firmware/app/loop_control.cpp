// The frame loop's control half (frame_loop.hpp): commands from the controller, trigger modes,
// heartbeat, faults and the GPIO lines, and the link's health. Pipeline thread only.
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "firmware/app/frame_loop.hpp"
#include "firmware/app/monotonic_clock.hpp"
#include "firmware/app/text_buffer.hpp"
#include "firmware/protocol/message_text.hpp"

namespace pickline {

namespace {

// A link that failed is tried again after this long; meanwhile its messages are dropped.
constexpr std::int64_t kLinkRetryNs = 100'000'000;
// Link failures reach the console at most this often.
constexpr std::int64_t kLinkReportNs = 1'000'000'000;

}  // namespace

std::uint8_t FrameLoop::faultSeverity(std::uint16_t code) noexcept {
    switch (code) {
        case PL_FAULT_CAMERA_LOST:
        case PL_FAULT_LINK_WRITE:
        case PL_FAULT_LINK_BUS_OFF:
        case PL_FAULT_LINK_PEER_LOST:
        case PL_FAULT_CONFIG:
        case PL_FAULT_MODEL: return 2;
        default: return 1;
    }
}

namespace {

std::uint8_t severityOf(std::uint16_t code) noexcept { return FrameLoop::faultSeverity(code); }

std::uint16_t saturate16(std::uint64_t v) noexcept {
    return static_cast<std::uint16_t>(v > 0xFFFF ? 0xFFFF : v);
}

std::uint32_t saturate32(std::uint64_t v) noexcept {
    return static_cast<std::uint32_t>(v > 0xFFFFFFFFu ? 0xFFFFFFFFu : v);
}

}  // namespace

void FrameLoop::resetControl() noexcept {
    paused_ = false;
    triggers_ = 0;
    lastSurveyId_ = 0;
    frameSurveyId_ = 0;
    frameCloseShot_ = false;
    frameBunch_ = 0;
    answeredSurvey_ = 0;
    answeredBunches_ = 0;
    triggerAt_ns_ = 0;
    ready_ = faultLine_ = linesSet_ = false;
    faultBits_ = 0;
    std::memset(faultCounts_, 0, sizeof faultCounts_);
    lastFrameId_ = 0;
    start_ns_ = monotonicNs();
    nextHeartbeat_ns_ = start_ns_;
    seenReceiveErrors_ =
        options_.link != nullptr ? options_.link->stats().receiveErrors + options_.link->stats().commandsRejected : 0;
    seenTimeouts_ = 0;
    control_ = {};
    linkDown_ = downByPoll_ = false;
    retryAt_ns_ = lastReport_ns_ = 0;
    failuresUnreported_ = failuresThisOutage_ = 0;
    lastLinkFault_ = 0;
    linkError_[0] = '\0';
}

bool FrameLoop::mayProcess() const noexcept {
    if (paused_) return false;
    return options_.trigger == TriggerKind::kFreeRun || triggers_ > 0;
}

// A live source keeps its rate: frames nobody asked for go back to the capture at once, so the
// one a trigger takes is fresh. A replay keeps them in order for the triggers to come.
void FrameLoop::skipStale() noexcept {
    if (!options_.dropWhenFull) return;
    std::uint32_t index = 0;
    while (ring_.filled().pop(index)) {
        skipped_.fetch_add(1, std::memory_order_relaxed);
        ring_.empty().push(index);
    }
}

void FrameLoop::abandonWaiting() noexcept {
    std::uint32_t index = 0;
    while (ring_.filled().pop(index)) {
        skipped_.fetch_add(1, std::memory_order_relaxed);
        ring_.empty().push(index);
    }
}

void FrameLoop::setReady(bool ready) noexcept {
    if (options_.gpio == nullptr || (linesSet_ && ready == ready_)) return;
    ready_ = ready;
    (void)options_.gpio->setReady(ready);  // a failing line cannot stop the loop; the fault line says
}

void FrameLoop::updateFaultLine() noexcept {
    const bool fault = faultBits_ != 0;
    if (options_.gpio == nullptr || (linesSet_ && fault == faultLine_)) return;
    faultLine_ = fault;
    (void)options_.gpio->setFault(fault);
}

pl_heartbeat FrameLoop::heartbeat() const noexcept {
    const FrameCounts n = counts();
    pl_heartbeat h{};
    h.uptime_ms = saturate32(static_cast<std::uint64_t>((monotonicNs() - start_ns_) / 1000000));
    std::uint16_t worst = 0;
    for (std::uint16_t c = 1; c < 16; ++c) {
        if ((faultBits_ & PL_FAULT_BIT(c)) != 0 && (worst == 0 || severityOf(c) > severityOf(worst))) worst = c;
    }
    h.state = paused_ ? PL_STATE_PAUSED : (worst != 0 && severityOf(worst) >= 2 ? PL_STATE_FAULT : PL_STATE_RUNNING);
    h.profile = profileIds_[active_];
    h.frames_processed = saturate32(n.processed);
    h.active_fault = worst;
    h.frames_captured = saturate32(n.captured);
    h.frame_errors = saturate16(n.errors);
    h.frames_dropped = saturate32(n.dropped);
    h.fault_bits = faultBits_;
    return h;
}

void FrameLoop::serviceControl() noexcept {
    if (!linesSet_) {
        setReady(!paused_);
        updateFaultLine();
        linesSet_ = true;
    }
    const std::int64_t now = monotonicNs();
    // A camera that gives no frame in time (a stall): latched and told once per stall; the next
    // whole frame clears it.
    const std::uint64_t timeouts = timeouts_.load(std::memory_order_relaxed);
    if (timeouts != seenTimeouts_) {
        seenTimeouts_ = timeouts;
        if ((faultBits_ & PL_FAULT_BIT(PL_FAULT_CAMERA_TIMEOUT)) == 0) {
            writeText("pickline: fault camera_timeout (warning): no frame from %s in %d ms\n",
                      source_->description(), options_.frameTimeout_ms);
            raiseFault(PL_FAULT_CAMERA_TIMEOUT, lastFrameId_, saturate16(timeouts));
        }
    }
    ControllerLink* link = options_.link;
    if (link != nullptr && (!linkDown_ || now >= retryAt_ns_)) {
        bool reopened = true;
        if (linkDown_ && link->stats().peerLost) {
            // A hung-up peer (found by a read or a write): reopen the line before reading it.
            auto r = link->reconnect();
            if (!r) {
                reopened = false;
                retryAt_ns_ = now + kLinkRetryNs;
                std::snprintf(linkError_, sizeof linkError_, "%s", r.error().message());
            }
        }
        auto polled = reopened ? link->poll(&FrameLoop::onCommand, this, 0) : Status{};
        if (reopened && !polled) {
            // A controller that hung up: its commands are gone until the link comes back.
            if (!linkDown_) {
                ++control_.linkOutages;
                downByPoll_ = true;
                lastLinkFault_ = link->stats().peerLost ? std::uint16_t{PL_FAULT_LINK_PEER_LOST}
                                                        : std::uint16_t{PL_FAULT_LINK_WRITE};
                std::snprintf(linkError_, sizeof linkError_, "%s", polled.error().message());
                latchFault(lastLinkFault_, linkError_);
            }
            linkDown_ = true;
            retryAt_ns_ = now + kLinkRetryNs;
            std::snprintf(linkError_, sizeof linkError_, "%s", polled.error().message());
        } else if (reopened && linkDown_ && downByPoll_) {
            linkBack(now);  // reopened and read again: the peer is back
        }
        // The link's intake has answered broken frames (one FAULT per poll) and refused
        // commands (a NACK each) already; the loop counts them and latches the fault.
        const LinkStats& ls = link->stats();
        const std::uint64_t bad = ls.receiveErrors + ls.commandsRejected;
        if (bad != seenReceiveErrors_) {
            control_.badCommands += bad - seenReceiveErrors_;
            seenReceiveErrors_ = bad;
            latchFault(PL_FAULT_BAD_COMMAND, "a broken or refused command from the controller");
        }
    }
    if (options_.trigger == TriggerKind::kGpio && options_.gpio != nullptr) {
        auto edge = options_.gpio->waitTrigger(0);
        if (edge && *edge == TriggerWait::kTriggered && !paused_ && triggers_ < kMaxPendingTriggers) {
            // never a survey or a close shot: those need the command trigger mode
            PendingTrigger t;
            t.at_ns = now;
            pendingTriggers_[triggers_] = t;
            if (triggers_++ == 0) triggerAt_ns_ = now;
        }
    }
    expireRequests(now);
    if (link != nullptr && options_.heartbeat_ms > 0 && now >= nextHeartbeat_ns_) {
        nextHeartbeat_ns_ = now + static_cast<std::int64_t>(options_.heartbeat_ms) * 1000000;
        pl_message m{};
        m.type = PL_MSG_HEARTBEAT;
        m.u.heartbeat = heartbeat();
        if (sendToLink(m)) ++control_.heartbeats;
    }
    reportLink(now, false);
}

void FrameLoop::onCommand(void* self, const pl_command& command, std::uint8_t) {
    static_cast<FrameLoop*>(self)->handleCommand(command);
}

void FrameLoop::handleCommand(const pl_command& c) noexcept {
    // A valid command: the controller speaks the protocol again.
    clearFault(PL_FAULT_BAD_COMMAND, 0);
    switch (c.command) {
        case PL_CMD_TRIGGER:
            answer(c, queueTrigger(PendingTrigger{}));
            return;
        case PL_CMD_SURVEY: {
            // SELECT_PROFILE bunch_survey + TRIGGER, the frame marked as this survey's answer.
            const int survey = profileIndex(PL_PROFILE_BUNCH_SURVEY);
            if (survey < 0) {
                answer(c, PL_ACK_REFUSED);  // no bunch_survey profile configured
                raiseFault(PL_FAULT_BAD_COMMAND, lastFrameId_, c.command);
                return;
            }
            PendingTrigger t;
            t.request = Request::kSurvey;
            const std::uint8_t result = queueTrigger(t);
            if (result == PL_ACK_OK) active_ = survey;
            answer(c, result);
            return;
        }
        case PL_CMD_CLOSE_SHOT:
            closeShot(c);
            return;
        case PL_CMD_SELECT_PROFILE:
            if (const int i = c.arg != PL_PROFILE_NONE ? profileIndex(c.arg) : -1; i >= 0) {
                active_ = i;
                answer(c, PL_ACK_OK);
                return;
            }
            answer(c, PL_ACK_BAD_ARGUMENT);
            raiseFault(PL_FAULT_BAD_COMMAND, lastFrameId_, c.arg);
            return;
        case PL_CMD_PAUSE:
            paused_ = true;
            triggers_ = 0;  // pending surveys and close shots go with the triggers
            setReady(false);
            answer(c, PL_ACK_OK);
            return;
        case PL_CMD_RESUME:
            paused_ = false;
            setReady(true);
            answer(c, PL_ACK_OK);
            return;
        case PL_CMD_CLEAR_FAULTS:
            clearFaults();
            answer(c, PL_ACK_OK);
            return;
        case PL_CMD_PING:
            answer(c, PL_ACK_OK);
            return;
        default:
            ++control_.badCommands;
            answer(c, PL_ACK_UNKNOWN_COMMAND);
            raiseFault(PL_FAULT_BAD_COMMAND, lastFrameId_, c.command);
            return;
    }
}

int FrameLoop::profileIndex(std::uint8_t id) const noexcept {
    for (int i = 0; i < profileCount_; ++i) {
        if (profileIds_[i] == id) return i;
    }
    return -1;
}

std::uint8_t FrameLoop::queueTrigger(const PendingTrigger& t) noexcept {
    if (options_.trigger != TriggerKind::kCommand || paused_) {
        return PL_ACK_REFUSED;  // free_run or gpio mode, or paused: not acted on
    }
    if (triggers_ >= kMaxPendingTriggers) return PL_ACK_BUSY;
    const std::int64_t now = monotonicNs();
    pendingTriggers_[triggers_] = t;
    pendingTriggers_[triggers_].at_ns = now;
    if (triggers_++ == 0) triggerAt_ns_ = now;
    return PL_ACK_OK;
}

FrameLoop::PendingTrigger FrameLoop::popTrigger() noexcept {
    const PendingTrigger t = pendingTriggers_[0];
    for (std::uint32_t i = 1; i < triggers_; ++i) pendingTriggers_[i - 1] = pendingTriggers_[i];
    --triggers_;
    return t;
}

// SELECT_PROFILE stem_close + TRIGGER for one bunch of the last survey sent: the frame goes out
// with that survey id and bunch index. A bunch that survey did not send (another survey, an
// index past its list) is refused with FAULT unknown_bunch, never left waiting.
void FrameLoop::closeShot(const pl_command& c) noexcept {
    if (profileIndex(PL_PROFILE_STEM_CLOSE) < 0) {
        answer(c, PL_ACK_REFUSED);  // no stem_close profile configured
        raiseFault(PL_FAULT_BAD_COMMAND, lastFrameId_, c.command);
        return;
    }
    if (answeredSurvey_ == 0 || c.survey_id != answeredSurvey_ || c.arg >= answeredBunches_) {
        answer(c, PL_ACK_BAD_ARGUMENT);
        writeText("pickline: CLOSE_SHOT of bunch %u of survey %u refused: the last survey sent is %u "
                  "with %u bunches\n",
                  c.arg, c.survey_id, answeredSurvey_, answeredBunches_);
        raiseFault(PL_FAULT_UNKNOWN_BUNCH, lastFrameId_, c.survey_id);
        return;
    }
    clearFault(PL_FAULT_UNKNOWN_BUNCH, 0);
    PendingTrigger t;
    t.request = Request::kCloseShot;
    t.survey = c.survey_id;
    t.bunch = c.arg;
    answer(c, queueTrigger(t));
}

void FrameLoop::expireRequests(std::int64_t now_ns) noexcept {
    if (options_.requestTimeout_ms <= 0) return;
    const std::int64_t limit = static_cast<std::int64_t>(options_.requestTimeout_ms) * 1000000;
    std::uint32_t kept = 0;
    for (std::uint32_t i = 0; i < triggers_; ++i) {
        const PendingTrigger& t = pendingTriggers_[i];
        if (t.request == Request::kFrame || now_ns - t.at_ns <= limit) {
            pendingTriggers_[kept++] = t;
            continue;
        }
        const bool survey = t.request == Request::kSurvey;
        writeText("pickline: fault request_timeout (warning): %s got no frame in %d ms; dropped\n",
                  survey ? "a SURVEY" : "a CLOSE_SHOT", options_.requestTimeout_ms);
        // detail: the command; the controller knows which of its requests is still unanswered
        raiseFault(PL_FAULT_REQUEST_TIMEOUT, lastFrameId_,
                   survey ? std::uint16_t{PL_CMD_SURVEY} : std::uint16_t{PL_CMD_CLOSE_SHOT});
    }
    if (kept != triggers_ && kept > 0 && pendingTriggers_[0].at_ns > triggerAt_ns_) {
        triggerAt_ns_ = pendingTriggers_[0].at_ns;
    }
    triggers_ = kept;
}

void FrameLoop::answer(const pl_command& c, std::uint8_t result) noexcept {
    if (result == PL_ACK_OK) {
        ++control_.commands;
    } else if (result != PL_ACK_UNKNOWN_COMMAND) {
        ++control_.refused;
    }
    pl_message m{};
    m.type = PL_MSG_ACK;
    m.u.ack.command = c.command;
    m.u.ack.result = result;
    m.u.ack.token = c.token;
    (void)sendToLink(m);
}

void FrameLoop::latchFault(std::uint16_t code, const char* why) noexcept {
    if (code >= 16) return;
    if ((faultBits_ & PL_FAULT_BIT(code)) == 0) {
        writeText("pickline: fault %s (%s): %s\n", faultCodeName(code), severityOf(code) >= 2 ? "error" : "warning",
                  why != nullptr ? why : "-");
    }
    faultBits_ = static_cast<std::uint16_t>(faultBits_ | PL_FAULT_BIT(code));
    if (faultCounts_[code] < 0xFFFF) ++faultCounts_[code];
    updateFaultLine();
}

void FrameLoop::clearFault(std::uint16_t code, std::uint16_t detail) noexcept {
    if (code >= 16 || (faultBits_ & PL_FAULT_BIT(code)) == 0) return;
    faultBits_ = static_cast<std::uint16_t>(faultBits_ & ~PL_FAULT_BIT(code));
    updateFaultLine();
    writeText("pickline: fault %s cleared (%u times since start)\n", faultCodeName(code), faultCounts_[code]);
    sendFault(code, false, lastFrameId_, detail);
}

void FrameLoop::sendFault(std::uint16_t code, bool active, std::uint32_t frameId, std::uint16_t detail) noexcept {
    pl_message m{};
    m.type = PL_MSG_FAULT;
    m.u.fault.code = code;
    m.u.fault.active = active ? 1 : 0;
    m.u.fault.severity = severityOf(code);
    m.u.fault.count = faultCounts_[code];
    m.u.fault.frame_id = frameId;
    m.u.fault.detail = detail;
    (void)sendToLink(m);
}

void FrameLoop::raiseFault(std::uint16_t code, std::uint32_t frameId, std::uint16_t detail) noexcept {
    if (code >= 16) return;
    faultBits_ = static_cast<std::uint16_t>(faultBits_ | PL_FAULT_BIT(code));
    if (faultCounts_[code] < 0xFFFF) ++faultCounts_[code];
    updateFaultLine();
    sendFault(code, true, frameId, detail);
}

void FrameLoop::clearFaults() noexcept {
    for (std::uint16_t c = 1; c < 16; ++c) {
        if ((faultBits_ & PL_FAULT_BIT(c)) == 0) continue;
        pl_message m{};
        m.type = PL_MSG_FAULT;
        m.u.fault.code = c;
        m.u.fault.active = 0;
        m.u.fault.severity = severityOf(c);
        m.u.fault.count = faultCounts_[c];
        m.u.fault.frame_id = lastFrameId_;
        faultBits_ = static_cast<std::uint16_t>(faultBits_ & ~PL_FAULT_BIT(c));
        (void)sendToLink(m);
    }
    updateFaultLine();
}

bool FrameLoop::sendToLink(const pl_message& message) noexcept {
    ControllerLink* link = options_.link;
    if (link == nullptr) return false;
    const std::int64_t now = monotonicNs();
    if (linkDown_ && now < retryAt_ns_) {
        ++control_.linkFailures;
        ++failuresUnreported_;
        ++failuresThisOutage_;
        return false;
    }
    if (linkDown_ && link->stats().peerLost) {
        auto reopened = link->reconnect();
        if (!reopened) {
            retryAt_ns_ = now + kLinkRetryNs;
            ++control_.linkFailures;
            ++failuresUnreported_;
            ++failuresThisOutage_;
            std::snprintf(linkError_, sizeof linkError_, "%s", reopened.error().message());
            return false;
        }
    }
    auto sent = link->send(message);
    if (!sent) {
        if (!linkDown_) ++control_.linkOutages;
        linkDown_ = true;
        retryAt_ns_ = now + kLinkRetryNs;
        ++control_.linkFailures;
        ++failuresUnreported_;
        ++failuresThisOutage_;
        const bool can = std::strcmp(link->name(), "can") == 0;
        lastLinkFault_ = !link->stats().peerLost ? std::uint16_t{PL_FAULT_LINK_WRITE}
                         : can                   ? std::uint16_t{PL_FAULT_LINK_BUS_OFF}
                                                 : std::uint16_t{PL_FAULT_LINK_PEER_LOST};
        downByPoll_ = false;
        std::snprintf(linkError_, sizeof linkError_, "%s", sent.error().message());
        latchFault(lastLinkFault_, linkError_);
        reportLink(now, false);
        return false;
    }
    if (linkDown_) linkBack(now);
    return true;
}

// The link takes messages again: tell the controller what it missed (the link's faults, each
// with active = 0 and the number of messages lost as detail), then carry on.
void FrameLoop::linkBack(std::int64_t now_ns) noexcept {
    ControllerLink* link = options_.link;
    linkDown_ = downByPoll_ = false;
    const std::uint64_t lost = failuresThisOutage_;
    failuresThisOutage_ = 0;
    reportLink(now_ns, true);
    writeText("pickline: link %s is back; %llu messages were lost while it was down\n", link->name(),
              static_cast<unsigned long long>(lost));
    for (const std::uint16_t code : {std::uint16_t{PL_FAULT_LINK_WRITE}, std::uint16_t{PL_FAULT_LINK_BUS_OFF},
                                     std::uint16_t{PL_FAULT_LINK_PEER_LOST}}) {
        clearFault(code, saturate16(lost));  // if this send fails, the link is down again
        if (linkDown_) return;
    }
}

void FrameLoop::reportLink(std::int64_t now_ns, bool force) noexcept {
    if (failuresUnreported_ == 0 || (!force && now_ns - lastReport_ns_ < kLinkReportNs && lastReport_ns_ != 0)) {
        return;
    }
    writeText("pickline: link %s: %llu messages not sent (%llu in all): %s\n",
              options_.link != nullptr ? options_.link->name() : "none",
              static_cast<unsigned long long>(failuresUnreported_),
              static_cast<unsigned long long>(control_.linkFailures), linkError_);
    failuresUnreported_ = 0;
    lastReport_ns_ = now_ns;
}

void FrameLoop::writeText(const char* format, ...) noexcept {
    if (options_.consoleFd < 0) return;
    char text[Error::kMaxMessage + 160];
    va_list args;
    va_start(args, format);
    const std::size_t size = formatTruncated(text, sizeof text, format, args);
    va_end(args);
    if (size > 0) writeAll(options_.consoleFd, text, size);
}

}  // namespace pickline
