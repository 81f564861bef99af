// pickline-monitor: prints, decoded, what pickline sends to the end-effector controller, read from
// a serial port or pty, or from a candump log (file or "-" for standard input).
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "drivers/link/candump_log.hpp"
#include "drivers/link/serial_port.hpp"
#include "firmware/protocol/message_text.hpp"
#include "firmware/protocol/pickline_protocol.h"

namespace {

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }

void usage(std::FILE* to) {
    std::fprintf(to,
                 "usage: pickline-monitor (--serial DEV [--baud N] | --candump FILE) [--base-id N]\n"
                 "                        [--count N] [--idle-exit-s S]\n"
                 "Prints each pickline protocol message, decoded, one per line.\n"
                 "  --serial DEV     a serial port or pseudo-terminal (raw 8N1)\n"
                 "  --baud N         serial baud rate (default 115200)\n"
                 "  --candump FILE   a candump -l log ('-' reads standard input)\n"
                 "  --base-id N      CAN base identifier (default 0x300)\n"
                 "  --count N        stop after N messages\n"
                 "  --idle-exit-s S  serial: stop after S seconds without a byte\n"
                 "Broken frames are counted and reported at the end; decoding resynchronises.\n");
}

struct Options {
    std::string serial;
    std::string candump;
    int baud = 115200;
    unsigned long baseId = PL_CAN_DEFAULT_BASE_ID;
    long count = -1;
    double idleExit_s = -1.0;
};

bool parseArgs(int argc, char** argv, Options& o) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](const char* what) -> const char* {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "pickline-monitor: %s needs a value\n", what);
                return nullptr;
            }
            return argv[++i];
        };
        const char* v = nullptr;
        if (a == "--help" || a == "-h") {
            usage(stdout);
            std::exit(0);
        } else if (a == "--serial") {
            if (!(v = value("--serial"))) return false;
            o.serial = v;
        } else if (a == "--candump") {
            if (!(v = value("--candump"))) return false;
            o.candump = v;
        } else if (a == "--baud") {
            if (!(v = value("--baud"))) return false;
            o.baud = std::atoi(v);
        } else if (a == "--base-id") {
            if (!(v = value("--base-id"))) return false;
            o.baseId = std::strtoul(v, nullptr, 0);
        } else if (a == "--count") {
            if (!(v = value("--count"))) return false;
            o.count = std::atol(v);
        } else if (a == "--idle-exit-s") {
            if (!(v = value("--idle-exit-s"))) return false;
            o.idleExit_s = std::atof(v);
        } else {
            std::fprintf(stderr, "pickline-monitor: unknown argument '%s'\n", a.c_str());
            return false;
        }
    }
    if (o.serial.empty() == o.candump.empty()) {
        std::fprintf(stderr, "pickline-monitor: give exactly one of --serial or --candump\n");
        return false;
    }
    return true;
}

void print(const pl_message& m) {
    char line[1024];  // a BUNCH, its two frames and oriented box, is the longest (~400 characters)
    pickline::describeMessage(m, line, sizeof line);
    std::printf("%s\n", line);
    std::fflush(stdout);
}

int runSerial(const Options& o) {
    auto port = pickline::SerialPort::open(o.serial.c_str(), o.baud);
    if (!port) {
        std::fprintf(stderr, "pickline-monitor: %s\n", port.error().message());
        return 1;
    }
    pl_serial_decoder d;
    pl_serial_decoder_init(&d);
    long printed = 0;
    double idle_s = 0.0;
    std::array<std::uint8_t, 512> buf{};
    while (!gStop && (o.count < 0 || printed < o.count)) {
        auto n = port->read(buf, 100);
        if (!n) {
            std::fprintf(stderr, "pickline-monitor: %s\n", n.error().message());
            break;
        }
        if (*n == 0) {
            idle_s += 0.1;
            if (o.idleExit_s >= 0 && idle_s >= o.idleExit_s) break;
            continue;
        }
        idle_s = 0.0;
        for (std::size_t i = 0; i < *n && (o.count < 0 || printed < o.count); ++i) {
            pl_message m{};
            std::uint8_t seq = 0;
            if (pl_serial_decoder_push(&d, buf[i], &m, &seq) == 1) {
                print(m);
                ++printed;
            }
        }
    }
    std::fprintf(stderr, "pickline-monitor: %u messages, %u CRC errors, %u framing errors, %u version errors, %u payload errors\n",
                 d.frames_ok, d.crc_errors, d.framing_errors, d.version_errors, d.payload_errors);
    return 0;
}

int runCandump(const Options& o) {
    std::FILE* in = o.candump == "-" ? stdin : std::fopen(o.candump.c_str(), "r");
    if (in == nullptr) {
        std::fprintf(stderr, "pickline-monitor: %s: %s\n", o.candump.c_str(), std::strerror(errno));
        return 1;
    }
    pl_can_decoder d;
    pl_can_decoder_init(&d, static_cast<std::uint32_t>(o.baseId));
    char text[512];
    long lineNo = 0, printed = 0, bad = 0;
    while (!gStop && (o.count < 0 || printed < o.count) && std::fgets(text, sizeof text, in) != nullptr) {
        ++lineNo;
        auto rec = pickline::parseCandumpLine(text);
        if (!rec) {
            std::fprintf(stderr, "pickline-monitor: %s:%ld: %s\n", o.candump.c_str(), lineNo, rec.error().message());
            ++bad;
            continue;
        }
        pl_can_frame f{};
        f.id = rec->frame.id;
        f.fd = rec->frame.fd ? 1 : 0;
        f.length = rec->frame.length;
        std::memcpy(f.data, rec->frame.data, rec->frame.length);
        pl_message m{};
        std::uint8_t seq = 0;
        if (pl_can_decoder_push(&d, &f, &m, &seq) == 1) {
            print(m);
            ++printed;
        }
    }
    if (in != stdin) std::fclose(in);
    std::fprintf(stderr, "pickline-monitor: %u messages, %ld unreadable lines, %u sequence errors, %u payload errors, %u foreign frames\n",
                 d.messages_ok, bad, d.sequence_errors, d.payload_errors, d.foreign_frames);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    if (!parseArgs(argc, argv, o)) {
        usage(stderr);
        return 2;
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    return o.serial.empty() ? runCandump(o) : runSerial(o);
}
