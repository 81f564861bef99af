#include "firmware/link/controller_link.hpp"

#include <array>
#include <chrono>
#include <cstring>
#include <new>

#include "drivers/link/can_socket.hpp"
#include "drivers/link/candump_log.hpp"
#include "drivers/link/serial_port.hpp"

namespace pickline {

const char* linkBackendName(LinkBackend backend) noexcept {
    switch (backend) {
        case LinkBackend::kNone: return "none";
        case LinkBackend::kSerial: return "serial";
        case LinkBackend::kCan: return "can";
        case LinkBackend::kCanLog: return "can-log";
    }
    return "unknown";
}

void ControllerLink::sendAnswers() noexcept {
    for (const pl_message& answer : intake_.answers()) {
        if (!send(answer)) break;  // counted by send(); the rest would fail the same way
    }
    intake_.clearAnswers();
}

namespace {

std::int64_t monotonicMicros() noexcept {
    return std::chrono::duration_cast<std::chrono::microseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

class NullLink final : public ControllerLink {
public:
    const char* name() const noexcept override { return "none"; }
    Status send(const pl_message&) noexcept override {
        ++stats_.messagesSent;
        return {};
    }
    Status poll(CommandHandler, void*, int) noexcept override { return {}; }
};

class SerialLink final : public ControllerLink {
public:
    SerialLink(SerialPort port, const LinkOptions& o) : port_(std::move(port)), options_(o) {
        pl_serial_decoder_init(&decoder_);
    }
    const char* name() const noexcept override { return "serial"; }

    Status send(const pl_message& message) noexcept override {
        std::array<std::uint8_t, PL_SERIAL_MAX_FRAME> frame{};
        const int n = pl_serial_encode(&message, seq_++, frame.data(), frame.size());
        if (n < 0) {
            ++stats_.sendFailures;
            return PICKLINE_FAIL(ErrorCode::kInternal, "serial: message type %u does not encode (%d)",
                                 message.type, n);
        }
        auto s = port_.writeAll({frame.data(), static_cast<std::size_t>(n)}, options_.writeTimeout_ms);
        if (!s) {
            ++stats_.sendFailures;
            if (s.error().code() == ErrorCode::kDevice) stats_.peerLost = true;
            return s;
        }
        ++stats_.messagesSent;
        return {};
    }

    Status poll(CommandHandler handler, void* context, int timeout_ms) noexcept override {
        std::array<std::uint8_t, 256> bytes{};
        auto n = port_.read(bytes, timeout_ms);
        if (!n) {
            if (n.error().code() == ErrorCode::kDevice) stats_.peerLost = true;
            return std::unexpected(n.error());
        }
        for (std::size_t i = 0; i < *n; ++i) {
            pl_message m{};
            std::uint8_t seq = 0;
            const int rc = pl_serial_decoder_push(&decoder_, bytes[i], &m, &seq);
            intake_.take(rc, m, seq, handler, context, stats_);
        }
        sendAnswers();
        return {};
    }

    Status reconnect() noexcept override {
        auto port = SerialPort::open(options_.serialDevice.c_str(), options_.serialBaud);
        if (!port) return std::unexpected(port.error());
        port_ = std::move(*port);
        pl_serial_decoder_init(&decoder_);
        stats_.peerLost = false;
        return {};
    }

private:
    SerialPort port_;
    LinkOptions options_;
    pl_serial_decoder decoder_{};
    std::uint8_t seq_ = 0;
};

CanFrame toCanFrame(const pl_can_frame& f) noexcept {
    CanFrame out;
    out.id = f.id;
    out.fd = f.fd != 0;
    out.length = f.length;
    std::memcpy(out.data, f.data, f.length);
    return out;
}

}  // namespace

int decodeCanFrame(pl_can_decoder& decoder, const CanFrame& in, pl_message& out,
                   std::uint8_t& seq) noexcept {
    // pickline's identifiers are 11-bit: an extended frame is another node's, whatever its number.
    if (in.extended) return 0;
    pl_can_frame f{};
    f.id = in.id;
    f.fd = in.fd ? 1 : 0;
    f.length = in.length > sizeof f.data ? static_cast<std::uint8_t>(sizeof f.data) : in.length;
    std::memcpy(f.data, in.data, f.length);
    return pl_can_decoder_push(&decoder, &f, &out, &seq);
}

namespace {

class CanLink final : public ControllerLink {
public:
    CanLink(CanSocket socket, const LinkOptions& o) : socket_(std::move(socket)), options_(o) {
        pl_can_decoder_init(&decoder_, o.canBaseId);
    }
    const char* name() const noexcept override { return "can"; }

    Status send(const pl_message& message) noexcept override {
        std::array<pl_can_frame, PL_MAX_GROUPS> frames{};
        const int n = pl_can_encode(&message, seq_++, options_.canBaseId, options_.canFd ? 1 : 0,
                                    frames.data(), frames.size());
        if (n < 0) {
            ++stats_.sendFailures;
            return PICKLINE_FAIL(ErrorCode::kInternal, "can: message type %u does not encode (%d)",
                                 message.type, n);
        }
        for (int i = 0; i < n; ++i) {
            auto r = socket_.send(toCanFrame(frames[static_cast<std::size_t>(i)]), options_.writeTimeout_ms);
            if (!r || *r != CanIo::kDone) {
                ++stats_.sendFailures;
                stats_.peerLost = socket_.stats().busOff;
                if (!r) return std::unexpected(r.error());
                return PICKLINE_FAIL(ErrorCode::kTimeout, "can: %s queue full for %d ms%s",
                                     options_.canInterface.c_str(), options_.writeTimeout_ms,
                                     socket_.stats().busOff ? " (bus-off)" : "");
            }
        }
        ++stats_.messagesSent;
        return {};
    }

    Status poll(CommandHandler handler, void* context, int timeout_ms) noexcept override {
        Status status;
        for (int budget = 64; budget > 0; --budget) {
            CanFrame in;
            auto r = socket_.receive(in, timeout_ms);
            stats_.peerLost = socket_.stats().busOff;
            if (!r) {
                status = std::unexpected(r.error());
                break;
            }
            if (*r == CanIo::kWouldBlock) break;
            timeout_ms = 0;
            pl_message m{};
            std::uint8_t seq = 0;
            intake_.take(decodeCanFrame(decoder_, in, m, seq), m, seq, handler, context, stats_);
        }
        sendAnswers();
        return status;
    }

private:
    CanSocket socket_;
    LinkOptions options_;
    pl_can_decoder decoder_{};
    std::uint8_t seq_ = 0;
};

class CanLogLink final : public ControllerLink {
public:
    CanLogLink(CandumpWriter writer, const LinkOptions& o) : writer_(std::move(writer)), options_(o) {}
    const char* name() const noexcept override { return "can-log"; }

    Status send(const pl_message& message) noexcept override {
        std::array<pl_can_frame, PL_MAX_GROUPS> frames{};
        const int n = pl_can_encode(&message, seq_++, options_.canBaseId, options_.canFd ? 1 : 0,
                                    frames.data(), frames.size());
        if (n < 0) {
            ++stats_.sendFailures;
            return PICKLINE_FAIL(ErrorCode::kInternal, "can-log: message type %u does not encode", message.type);
        }
        const std::int64_t t = monotonicMicros();
        for (int i = 0; i < n; ++i) {
            auto s = writer_.write(toCanFrame(frames[static_cast<std::size_t>(i)]), t);
            if (!s) {
                ++stats_.sendFailures;
                return s;
            }
        }
        ++stats_.messagesSent;
        return {};
    }
    Status poll(CommandHandler, void*, int) noexcept override { return {}; }

private:
    CandumpWriter writer_;
    LinkOptions options_;
    std::uint8_t seq_ = 0;
};

}  // namespace

Expected<std::unique_ptr<ControllerLink>> openControllerLink(const LinkOptions& o) {
    std::unique_ptr<ControllerLink> link;
    switch (o.backend) {
        case LinkBackend::kNone:
            link.reset(new (std::nothrow) NullLink());
            break;
        case LinkBackend::kSerial: {
            auto port = SerialPort::open(o.serialDevice.c_str(), o.serialBaud);
            if (!port) return std::unexpected(port.error());
            link.reset(new (std::nothrow) SerialLink(std::move(*port), o));
            break;
        }
        case LinkBackend::kCan: {
            auto socket = CanSocket::open(o.canInterface.c_str(), o.canFd);
            if (!socket) return std::unexpected(socket.error());
            link.reset(new (std::nothrow) CanLink(std::move(*socket), o));
            break;
        }
        case LinkBackend::kCanLog: {
            auto writer = CandumpWriter::open(o.canLogPath.c_str(), o.canInterface.c_str());
            if (!writer) return std::unexpected(writer.error());
            link.reset(new (std::nothrow) CanLogLink(std::move(*writer), o));
            break;
        }
    }
    if (!link) return PICKLINE_FAIL(ErrorCode::kCapacity, "link: out of memory at start-up");
    return link;
}

}  // namespace pickline
