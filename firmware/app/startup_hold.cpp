#include "firmware/app/startup_hold.hpp"

#include <unistd.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "firmware/app/monotonic_clock.hpp"
#include "firmware/app/text_buffer.hpp"
#include "firmware/protocol/message_text.hpp"

namespace pickline {

namespace {

pl_message faultMessage(std::uint16_t code, std::uint8_t active, std::uint16_t detail) noexcept {
    pl_message m{};
    m.type = PL_MSG_FAULT;
    m.u.fault.code = code;
    m.u.fault.active = active;
    m.u.fault.severity = 2;
    m.u.fault.count = 1;
    m.u.fault.detail = detail;
    return m;
}

void sleepMs(int ms) noexcept {
    timespec ts{ms / 1000, static_cast<long>(ms % 1000) * 1000000L};
    while (nanosleep(&ts, &ts) != 0) {
    }
}

}  // namespace

void StartupHold::say(const char* format, ...) noexcept {
    if (options_.consoleFd < 0) return;
    char text[Error::kMaxMessage + 200];
    va_list args;
    va_start(args, format);
    const std::size_t size = formatTruncated(text, sizeof text, format, args);
    va_end(args);
    if (size > 0) (void)!::write(options_.consoleFd, text, size);
}

void StartupHold::send(const pl_message& message) noexcept {
    if (options_.link == nullptr) return;
    if (!options_.link->send(message) && options_.link->stats().peerLost) (void)options_.link->reconnect();
}

void StartupHold::onCommand(void* self, const pl_command& c, std::uint8_t) {
    auto* h = static_cast<StartupHold*>(self);
    pl_message m{};
    m.type = PL_MSG_ACK;
    m.u.ack.command = c.command;
    m.u.ack.token = c.token;
    if (c.command == PL_CMD_PING) {
        m.u.ack.result = PL_ACK_OK;
        ++h->counts_.pings;
    } else {
        m.u.ack.result = PL_ACK_REFUSED;  // nothing runs until start-up succeeds
        ++h->counts_.refused;
    }
    h->send(m);
}

Status StartupHold::hold(std::uint16_t code, const Error& why, Attempt attempt, void* context,
                         const std::atomic<bool>& stop) noexcept {
    counts_ = {};
    Error last = why;
    say("pickline: fault %s (error): %s; trying again every %d ms\n", faultCodeName(code), why.message(),
        options_.retry_ms);
    send(faultMessage(code, 1, 0));
    if (options_.gpio != nullptr) {
        (void)options_.gpio->setReady(false);
        (void)options_.gpio->setFault(true);
    }
    if (options_.notifier != nullptr) {
        (void)options_.notifier->ready();
        char text[320];  // STATUS= keeps what fits one datagram
        std::snprintf(text, sizeof text, "waiting for a fix: %s: %s", faultCodeName(code), why.message());
        (void)options_.notifier->status(text);
    }
    const std::int64_t start = monotonicNs();
    std::int64_t nextBeat = start;
    std::int64_t nextTry = start + static_cast<std::int64_t>(options_.retry_ms) * 1000000;
    while (!stop.load(std::memory_order_relaxed)) {
        const std::int64_t now = monotonicNs();
        if (options_.notifier != nullptr) (void)options_.notifier->feedIfDue(now);
        if (options_.link != nullptr && options_.heartbeat_ms > 0 && now >= nextBeat) {
            nextBeat = now + static_cast<std::int64_t>(options_.heartbeat_ms) * 1000000;
            pl_message m{};
            m.type = PL_MSG_HEARTBEAT;
            m.u.heartbeat.uptime_ms = static_cast<std::uint32_t>((now - start) / 1000000);
            m.u.heartbeat.state = PL_STATE_FAULT;
            m.u.heartbeat.active_fault = code;
            m.u.heartbeat.fault_bits = static_cast<std::uint16_t>(PL_FAULT_BIT(code));
            send(m);
            ++counts_.heartbeats;
        }
        if (now >= nextTry) {
            nextTry = now + static_cast<std::int64_t>(options_.retry_ms) * 1000000;
            ++counts_.attempts;
            Status s = attempt(context);
            if (s) {
                say("pickline: fault %s cleared: start-up succeeded on attempt %llu\n", faultCodeName(code),
                    static_cast<unsigned long long>(counts_.attempts + 1));
                send(faultMessage(code, 0, static_cast<std::uint16_t>(counts_.attempts > 0xFFFF ? 0xFFFF
                                                                                             : counts_.attempts)));
                if (options_.gpio != nullptr) (void)options_.gpio->setFault(false);
                return {};
            }
            if (std::strcmp(s.error().message(), last.message()) != 0) {
                say("pickline: fault %s (error): %s\n", faultCodeName(code), s.error().message());
            }
            last = s.error();
        }
        if (options_.link != nullptr) {
            if (!options_.link->poll(&StartupHold::onCommand, this, options_.poll_ms) &&
                options_.link->stats().peerLost) {
                (void)options_.link->reconnect();
                sleepMs(options_.poll_ms);
            }
        } else {
            sleepMs(options_.poll_ms);
        }
    }
    return std::unexpected(last);
}

}  // namespace pickline
