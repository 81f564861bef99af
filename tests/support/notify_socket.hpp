// The service manager's end of the systemd notification protocol, for tests: a datagram socket
// bound at `path`, named to the code under test by NOTIFY_SOCKET (and WATCHDOG_USEC) while it
// lives, and the datagrams received so far.
#pragma once

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace pickline::test {

class NotifySocket {
public:
    // watchdogUsec: WATCHDOG_USEC's value, or null to leave it unset.
    NotifySocket(std::string path, const char* watchdogUsec) : path_(std::move(path)) {
        ::unlink(path_.c_str());
        fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
        sockaddr_un addr{};
        addr.sun_family = AF_UNIX;
        if (fd_ < 0 || path_.size() >= sizeof addr.sun_path) return;
        std::memcpy(addr.sun_path, path_.c_str(), path_.size());
        bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
        ::setenv("NOTIFY_SOCKET", path_.c_str(), 1);
        if (watchdogUsec != nullptr) ::setenv("WATCHDOG_USEC", watchdogUsec, 1);
    }
    ~NotifySocket() {
        unsetEnvironment();
        if (fd_ >= 0) ::close(fd_);
        ::unlink(path_.c_str());
    }
    NotifySocket(const NotifySocket&) = delete;
    NotifySocket& operator=(const NotifySocket&) = delete;

    bool ok() const { return bound_; }
    // Takes the names out of the environment (the socket still receives).
    static void unsetEnvironment() {
        ::unsetenv("NOTIFY_SOCKET");
        ::unsetenv("WATCHDOG_USEC");
    }
    // Every datagram that has arrived, in order.
    std::vector<std::string> received() {
        std::vector<std::string> got;
        char buf[512];
        for (ssize_t n; (n = ::recv(fd_, buf, sizeof buf, 0)) > 0;) got.emplace_back(buf, static_cast<std::size_t>(n));
        return got;
    }

private:
    std::string path_;
    int fd_ = -1;
    bool bound_ = false;
};

}  // namespace pickline::test
