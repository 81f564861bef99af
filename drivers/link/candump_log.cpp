#include "drivers/link/candump_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace pickline {

namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int hexValue(char c) noexcept {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

bool validFdLength(std::size_t n) noexcept {
    return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

}  // namespace

std::size_t formatCandumpLine(const CanFrame& frame, std::int64_t t_us, const char* interface,
                              char* out, std::size_t capacity) noexcept {
    const std::int64_t sec = t_us / 1000000;
    const std::int64_t usec = t_us % 1000000;
    int n = frame.extended
                ? std::snprintf(out, capacity, "(%lld.%06lld) %s %08X#", static_cast<long long>(sec),
                                static_cast<long long>(usec), interface, frame.id)
                : std::snprintf(out, capacity, "(%lld.%06lld) %s %03X#", static_cast<long long>(sec),
                                static_cast<long long>(usec), interface, frame.id);
    if (n < 0 || static_cast<std::size_t>(n) >= capacity) return 0;
    std::size_t w = static_cast<std::size_t>(n);
    const std::size_t need = w + (frame.fd ? 2u : 0u) + 2u * frame.length + 2u;
    if (need > capacity) return 0;
    if (frame.fd) {
        out[w++] = '#';
        out[w++] = '1';  // flags: bit rate switch
    }
    for (std::size_t i = 0; i < frame.length; ++i) {
        out[w++] = kHex[frame.data[i] >> 4];
        out[w++] = kHex[frame.data[i] & 0x0F];
    }
    out[w++] = '\n';
    out[w] = '\0';
    return w;
}

Expected<CandumpRecord> parseCandumpLine(std::string_view line) noexcept {
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
    CandumpRecord rec;
    if (line.size() < 4 || line.front() != '(') {
        return PICKLINE_FAIL(ErrorCode::kParse, "candump line must start with '(timestamp)'");
    }
    const std::size_t close = line.find(')');
    if (close == std::string_view::npos) return PICKLINE_FAIL(ErrorCode::kParse, "candump line: no ')' after the timestamp");
    const std::string_view ts = line.substr(1, close - 1);
    const std::size_t dot = ts.find('.');
    if (dot == std::string_view::npos || dot == 0 || ts.size() - dot - 1 != 6) {
        return PICKLINE_FAIL(ErrorCode::kParse, "candump timestamp must be seconds.microseconds");
    }
    std::int64_t sec = 0, usec = 0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
        if (i == dot) continue;
        if (ts[i] < '0' || ts[i] > '9') {
            return PICKLINE_FAIL(ErrorCode::kParse, "candump timestamp has a non-digit");
        }
        // At most 12 digits of seconds (some 31 700 years), so that t_us fits in 64 bits.
        if (i < dot && sec >= 100'000'000'000LL) {
            return PICKLINE_FAIL(ErrorCode::kParse, "candump timestamp: more than 12 digits of seconds");
        }
        if (i < dot) sec = sec * 10 + (ts[i] - '0');
        else usec = usec * 10 + (ts[i] - '0');
    }
    rec.t_us = sec * 1000000 + usec;
    std::size_t p = close + 1;
    if (p >= line.size() || line[p] != ' ') return PICKLINE_FAIL(ErrorCode::kParse, "candump line: space expected after ')'");
    ++p;
    const std::size_t space = line.find(' ', p);
    if (space == std::string_view::npos || space == p || space - p >= sizeof rec.interface) {
        return PICKLINE_FAIL(ErrorCode::kParse, "candump line: interface name missing or too long");
    }
    // Interface names are printable (a NUL or a control byte would cut or garble the name that
    // formatCandumpLine writes back).
    for (std::size_t i = p; i < space; ++i) {
        const auto c = static_cast<unsigned char>(line[i]);
        if (c <= 0x20 || c >= 0x7F) {
            return PICKLINE_FAIL(ErrorCode::kParse, "candump line: interface name has a byte 0x%02x", c);
        }
    }
    std::memcpy(rec.interface, line.data() + p, space - p);
    p = space + 1;
    const std::size_t hash = line.find('#', p);
    if (hash == std::string_view::npos) return PICKLINE_FAIL(ErrorCode::kParse, "candump line: no '#' after the identifier");
    const std::size_t idLen = hash - p;
    if (idLen != 3 && idLen != 8) return PICKLINE_FAIL(ErrorCode::kParse, "candump identifier must have 3 or 8 hex digits");
    std::uint32_t id = 0;
    for (std::size_t i = p; i < hash; ++i) {
        const int v = hexValue(line[i]);
        if (v < 0) return PICKLINE_FAIL(ErrorCode::kParse, "candump identifier is not hex");
        id = (id << 4) | static_cast<std::uint32_t>(v);
    }
    rec.frame.extended = idLen == 8;
    if ((!rec.frame.extended && id > 0x7FF) || id > 0x1FFFFFFF) {
        return PICKLINE_FAIL(ErrorCode::kParse, "candump identifier %X out of range", id);
    }
    rec.frame.id = id;
    p = hash + 1;
    if (p < line.size() && line[p] == '#') {
        rec.frame.fd = true;
        if (p + 1 >= line.size() || hexValue(line[p + 1]) < 0) {
            return PICKLINE_FAIL(ErrorCode::kParse, "candump FD frame needs a flags digit after '##'");
        }
        p += 2;
    } else if (p < line.size() && (line[p] == 'R' || line[p] == 'r')) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "candump remote-request frames carry no data");
    }
    const std::string_view data = line.substr(p);
    if (data.size() % 2 != 0) return PICKLINE_FAIL(ErrorCode::kParse, "candump data has an odd number of hex digits");
    const std::size_t bytes = data.size() / 2;
    if (bytes > (rec.frame.fd ? 64u : 8u) || (rec.frame.fd && !validFdLength(bytes))) {
        return PICKLINE_FAIL(ErrorCode::kParse, "candump frame of %zu bytes is not a valid %s length", bytes,
                             rec.frame.fd ? "CAN FD" : "classic CAN");
    }
    for (std::size_t i = 0; i < bytes; ++i) {
        const int hi = hexValue(data[2 * i]);
        const int lo = hexValue(data[2 * i + 1]);
        if (hi < 0 || lo < 0) return PICKLINE_FAIL(ErrorCode::kParse, "candump data is not hex");
        rec.frame.data[i] = static_cast<std::uint8_t>((hi << 4) | lo);
    }
    rec.frame.length = static_cast<std::uint8_t>(bytes);
    return rec;
}

CandumpWriter::~CandumpWriter() {
    if (ownsFd_ && fd_ >= 0) ::close(fd_);
}

CandumpWriter::CandumpWriter(CandumpWriter&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), ownsFd_(std::exchange(other.ownsFd_, false)) {
    std::memcpy(interface_, other.interface_, sizeof interface_);
}

CandumpWriter& CandumpWriter::operator=(CandumpWriter&& other) noexcept {
    if (this != &other) {
        if (ownsFd_ && fd_ >= 0) ::close(fd_);
        fd_ = std::exchange(other.fd_, -1);
        ownsFd_ = std::exchange(other.ownsFd_, false);
        std::memcpy(interface_, other.interface_, sizeof interface_);
    }
    return *this;
}

Expected<CandumpWriter> CandumpWriter::open(const char* path, const char* interface) noexcept {
    CandumpWriter w;
    if (std::strlen(interface) >= sizeof w.interface_ || interface[0] == '\0') {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "CAN interface name '%s' must be 1 to 15 characters", interface);
    }
    std::memcpy(w.interface_, interface, std::strlen(interface) + 1);
    if (std::strcmp(path, "-") == 0) {
        w.fd_ = STDOUT_FILENO;
        return w;
    }
    w.fd_ = ::open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (w.fd_ < 0) return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s", path));
    w.ownsFd_ = true;
    return w;
}

Status CandumpWriter::write(const CanFrame& frame, std::int64_t t_us) noexcept {
    char line[192];
    const std::size_t n = formatCandumpLine(frame, t_us, interface_, line, sizeof line);
    if (n == 0) return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "CAN frame of %u bytes cannot be logged", frame.length);
    std::size_t done = 0;
    while (done < n) {
        const ssize_t w = ::write(fd_, line + done, n - done);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "candump log write"));
        done += static_cast<std::size_t>(w);
    }
    return {};
}

}  // namespace pickline
