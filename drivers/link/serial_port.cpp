#include "drivers/link/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <utility>

namespace pickline {

namespace {

bool baudConstant(int baud, speed_t& out) noexcept {
    struct Entry {
        int baud;
        speed_t constant;
    };
    static constexpr Entry kTable[] = {
        {1200, B1200},       {2400, B2400},       {4800, B4800},       {9600, B9600},
        {19200, B19200},     {38400, B38400},     {57600, B57600},     {115200, B115200},
        {230400, B230400},   {460800, B460800},   {500000, B500000},   {576000, B576000},
        {921600, B921600},   {1000000, B1000000}, {1500000, B1500000}, {2000000, B2000000},
        {3000000, B3000000}, {4000000, B4000000},
    };
    for (const Entry& e : kTable) {
        if (e.baud == baud) {
            out = e.constant;
            return true;
        }
    }
    return false;
}

}  // namespace

SerialPort::~SerialPort() { close(); }

SerialPort::SerialPort(SerialPort&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
    if (this != &other) {
        close();
        fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
}

void SerialPort::close() noexcept {
    if (fd_ >= 0) {
        ::close(fd_);
        fd_ = -1;
    }
}

Expected<SerialPort> SerialPort::adopt(int fd, int baud, const char* name) noexcept {
    SerialPort port(fd);
    speed_t speed{};
    if (!baudConstant(baud, speed)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: baud %d is not a termios rate", name, baud);
    }
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s: cannot set non-blocking", name));
    }
    termios tio{};
    if (::tcgetattr(fd, &tio) != 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "%s: not a serial line", name));
    }
    ::cfmakeraw(&tio);
    tio.c_cflag &= static_cast<tcflag_t>(~(CSTOPB | CRTSCTS | PARENB));
    tio.c_cflag |= CLOCAL | CREAD | CS8;
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
        ::tcsetattr(fd, TCSANOW, &tio) != 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "%s: cannot configure %d 8N1", name, baud));
    }
    return port;
}

Expected<SerialPort> SerialPort::open(const char* path, int baud) noexcept {
    const int fd = ::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        return std::unexpected(Error::fromErrno(
            errno == ENOENT ? ErrorCode::kNotFound : ErrorCode::kDevice, errno, "%s", path));
    }
    return adopt(fd, baud, path);
}

Status SerialPort::writeAll(std::span<const std::uint8_t> bytes, int timeout_ms) noexcept {
    if (fd_ < 0) return PICKLINE_FAIL(ErrorCode::kDevice, "serial line is closed");
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && errno != EAGAIN) {
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "serial write"));
        }
        pollfd p{fd_, POLLOUT, 0};
        const int rc = ::poll(&p, 1, timeout_ms);
        if (rc == 0) {
            return PICKLINE_FAIL(ErrorCode::kTimeout, "serial write: line full for %d ms (%zu of %zu bytes sent)",
                                 timeout_ms, done, bytes.size());
        }
        if (rc < 0 && errno != EINTR) {
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "serial poll"));
        }
        if (rc > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0 && (p.revents & POLLOUT) == 0) {
            return PICKLINE_FAIL(ErrorCode::kDevice, "serial write: the peer hung up");
        }
    }
    return {};
}

Expected<std::size_t> SerialPort::read(std::span<std::uint8_t> out, int timeout_ms) noexcept {
    if (fd_ < 0) return PICKLINE_FAIL(ErrorCode::kDevice, "serial line is closed");
    // A raw tty with VMIN = VTIME = 0 answers "no data" with 0 (or EAGAIN); only 0 right after
    // poll() said readable means the peer closed.
    bool pollSaidReadable = false;
    for (;;) {
        const ssize_t n = ::read(fd_, out.data(), out.size());
        if (n > 0) return static_cast<std::size_t>(n);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && errno != EAGAIN) {
            // A pty whose other end closed reports EIO: the peer is gone.
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "serial read"));
        }
        if (n == 0 && pollSaidReadable) {
            return PICKLINE_FAIL(ErrorCode::kDevice, "serial read: end of file (the peer closed)");
        }
        pollfd p{fd_, POLLIN, 0};
        const int rc = ::poll(&p, 1, timeout_ms);
        if (rc == 0) return std::size_t{0};
        if (rc < 0) {
            if (errno == EINTR) continue;
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "serial poll"));
        }
        if ((p.revents & POLLIN) == 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
            return PICKLINE_FAIL(ErrorCode::kDevice, "serial read: the peer hung up");
        }
        pollSaidReadable = true;
    }
}

}  // namespace pickline
