#include "drivers/watchdog/systemd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace pickline {

SystemdNotifier::~SystemdNotifier() {
    if (fd_ >= 0) ::close(fd_);
}

Status SystemdNotifier::open() noexcept {
    const char* socketPath = std::getenv("NOTIFY_SOCKET");
    if (socketPath == nullptr || socketPath[0] == '\0') return {};
    const std::size_t n = std::strlen(socketPath);
    if ((socketPath[0] != '/' && socketPath[0] != '@') || n >= sizeof path_) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "NOTIFY_SOCKET '%s' is not a socket path", socketPath);
    }
    std::memcpy(path_, socketPath, n);
    if (path_[0] == '@') path_[0] = '\0';  // abstract namespace
    pathLength_ = static_cast<unsigned>(n);
    if (const char* usec = std::getenv("WATCHDOG_USEC"); usec != nullptr) {
        watchdog_us_ = std::strtoll(usec, nullptr, 10);
        if (watchdog_us_ < 0) watchdog_us_ = 0;
    }
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd_ < 0) return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "systemd notify socket"));
    return {};
}

bool SystemdNotifier::feedIfDue(std::int64_t now_ns) noexcept {
    if (!active() || watchdog_us_ <= 0 || now_ns < nextFeed_ns_) return false;
    nextFeed_ns_ = now_ns + watchdogInterval_us() * 1000;
    return static_cast<bool>(feedWatchdog());
}

Status SystemdNotifier::status(const char* text) noexcept {
    char message[256];
    std::snprintf(message, sizeof message, "STATUS=%s", text);
    return send(message);
}

Status SystemdNotifier::send(const char* message) noexcept {
    if (fd_ < 0) return {};
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path, path_, pathLength_);
    const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + pathLength_);
    const ssize_t n = ::sendto(fd_, message, std::strlen(message), MSG_NOSIGNAL,
                               reinterpret_cast<const sockaddr*>(&addr), len);
    if (n < 0) return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "systemd notify"));
    return {};
}

}  // namespace pickline
