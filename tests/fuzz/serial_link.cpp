// Fuzz target: bytes from the controller on the serial line, into the firmware's SerialLink
// (openControllerLink, backend serial) over a real pseudo-terminal, as on the robot. Each input is
// written to the controller's end, followed by a delimiter and one valid PING frame (the marker),
// and the link is polled until the marker arrives.
// Properties beyond "no crash": whatever bytes came before, a delimiter and a valid frame always
// get through (the decoder resynchronises); the handler is called once per counted command and
// with commands only; the link never reports the peer lost. An input that holds the marker's own
// bytes is cut there, so that every run starts from an idle line.
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string_view>

#include "firmware/link/controller_link.hpp"
#include "firmware/protocol/pickline_protocol.h"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

constexpr std::uint16_t kMarkerToken = 0xF00D;
constexpr std::uint8_t kMarkerSeq = 0xA5;

struct Rig {
    int controller = -1;  // the pty end the controller writes to
    int slave = -1;       // kept open so that the line never hangs up between inputs
    std::unique_ptr<pickline::ControllerLink> link;
    std::uint8_t marker[PL_SERIAL_MAX_FRAME + 1] = {};
    std::size_t markerSize = 0;  // the delimiter, then the frame (which ends with its own)
};

Rig& rig() {
    static Rig r = [] {
        Rig x;
        char name[256];
        if (::openpty(&x.controller, &x.slave, name, nullptr, nullptr) != 0) pickline::fuzz::fail("openpty failed");
        termios raw{};
        ::tcgetattr(x.controller, &raw);
        ::cfmakeraw(&raw);
        ::tcsetattr(x.controller, TCSANOW, &raw);
        ::fcntl(x.controller, F_SETFL, ::fcntl(x.controller, F_GETFL) | O_NONBLOCK);
        pickline::LinkOptions o;
        o.backend = pickline::LinkBackend::kSerial;
        o.serialDevice = name;
        auto link = pickline::openControllerLink(o);
        if (!link) pickline::fuzz::fail(link.error().message());
        x.link = std::move(*link);
        pl_message ping{};
        ping.type = PL_MSG_COMMAND;
        ping.u.command.command = PL_CMD_PING;
        ping.u.command.token = kMarkerToken;
        x.marker[0] = 0;
        const int n = pl_serial_encode(&ping, kMarkerSeq, x.marker + 1, sizeof x.marker - 1);
        if (n <= 0) pickline::fuzz::fail("the marker does not encode");
        x.markerSize = 1 + static_cast<std::size_t>(n);
        return x;
    }();
    return r;
}

struct Seen {
    std::uint64_t commands = 0;
    bool marker = false;
};

void onCommand(void* context, const pl_command& command, std::uint8_t seq) {
    auto& seen = *static_cast<Seen*>(context);
    PICKLINE_FUZZ_CHECK(!seen.marker);  // nothing may follow the marker
    ++seen.commands;
    if (command.command == PL_CMD_PING && command.token == kMarkerToken && seq == kMarkerSeq) seen.marker = true;
}

// Writes what the line takes now; returns the bytes written.
std::size_t writeSome(int fd, const std::uint8_t* data, std::size_t size) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) return 0;
        pickline::fuzz::fail("writing to the pty failed");
    }
    return static_cast<std::size_t>(n);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Rig& r = rig();
    // Cut the input where the marker's frame (without its leading delimiter) appears in it.
    const std::string_view in(reinterpret_cast<const char*>(data), size);
    const std::string_view frame(reinterpret_cast<const char*>(r.marker + 1), r.markerSize - 2);
    const std::size_t cut = in.find(frame);
    if (cut != std::string_view::npos) size = cut;

    const std::uint64_t before = r.link->stats().commandsReceived;
    Seen seen;
    std::size_t sent = 0, markerSent = 0;
    for (int rounds = 0; !seen.marker; ++rounds) {
        if (rounds > 2000) pickline::fuzz::fail("the marker frame never arrived: the decoder did not resynchronise");
        if (sent < size) {
            sent += writeSome(r.controller, data + sent, size - sent);
        } else if (markerSent < r.markerSize) {
            markerSent += writeSome(r.controller, r.marker + markerSent, r.markerSize - markerSent);
        }
        auto s = r.link->poll(onCommand, &seen, 5);
        if (!s) pickline::fuzz::fail(s.error().message());
    }
    PICKLINE_FUZZ_CHECK(sent == size && markerSent == r.markerSize);
    PICKLINE_FUZZ_CHECK(r.link->stats().commandsReceived - before == seen.commands);
    PICKLINE_FUZZ_CHECK(!r.link->stats().peerLost);
    return 0;
}
