#include "drivers/link/can_socket.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace pickline {

CanSocket::~CanSocket() { close(); }

CanSocket::CanSocket(CanSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), fdMode_(other.fdMode_), stats_(other.stats_) {}

CanSocket& CanSocket::operator=(CanSocket&& other) noexcept {
    if (this != &other) {
        close();
        fd_ = std::exchange(other.fd_, -1);
        fdMode_ = other.fdMode_;
        stats_ = other.stats_;
    }
    return *this;
}

void CanSocket::close() noexcept {
    if (fd_ >= 0) {
        ::close(fd_);
        fd_ = -1;
    }
}

bool CanSocket::protocolAvailable() noexcept {
    const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (s < 0) return false;
    ::close(s);
    return true;
}

Expected<CanSocket> CanSocket::open(const char* interface, bool fd) noexcept {
    const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (s < 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno,
                                                "%s: this kernel has no SocketCAN", interface));
    }
    CanSocket sock(s, fd);
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, interface, IFNAMSIZ - 1);
    if (::ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kNotFound, errno, "%s: no such CAN interface", interface));
    }
    if (fd) {
        const int on = 1;
        if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "%s: CAN FD not supported", interface));
        }
    }
    const can_err_mask_t errMask = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_TX_TIMEOUT;
    ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errMask, sizeof errMask);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "%s: bind", interface));
    }
    return sock;
}

Expected<CanIo> CanSocket::send(const CanFrame& frame, int timeout_ms) noexcept {
    if (fd_ < 0) return PICKLINE_FAIL(ErrorCode::kDevice, "CAN socket is closed");
    canfd_frame out{};
    out.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0u);
    out.len = frame.length;
    std::memcpy(out.data, frame.data, frame.length);
    const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;
    if (frame.fd && !fdMode_) return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "CAN FD frame on a classic socket");
    for (;;) {
        const ssize_t n = ::write(fd_, &out, size);
        if (n == static_cast<ssize_t>(size)) {
            ++stats_.framesSent;
            return CanIo::kDone;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && (errno == EAGAIN || errno == ENOBUFS)) {
            ++stats_.sendBusy;
            pollfd p{fd_, POLLOUT, 0};
            if (::poll(&p, 1, timeout_ms) <= 0) return CanIo::kWouldBlock;
            continue;
        }
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "CAN write"));
    }
}

Expected<CanIo> CanSocket::receive(CanFrame& frame, int timeout_ms) noexcept {
    if (fd_ < 0) return PICKLINE_FAIL(ErrorCode::kDevice, "CAN socket is closed");
    for (;;) {
        canfd_frame in{};
        const ssize_t n = ::read(fd_, &in, sizeof in);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && errno == EAGAIN) {
            pollfd p{fd_, POLLIN, 0};
            const int rc = ::poll(&p, 1, timeout_ms);
            if (rc == 0) return CanIo::kWouldBlock;
            if (rc < 0 && errno != EINTR) return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "CAN poll"));
            continue;
        }
        if (n < 0) return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "CAN read"));
        if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
            return PICKLINE_FAIL(ErrorCode::kDevice, "CAN read: short frame of %zd bytes", n);
        }
        if ((in.can_id & CAN_ERR_FLAG) != 0) {
            ++stats_.errorFrames;
            if ((in.can_id & CAN_ERR_BUSOFF) != 0) {
                stats_.busOff = true;
                ++stats_.busOffEvents;
            }
            if ((in.can_id & CAN_ERR_RESTARTED) != 0) stats_.busOff = false;
            continue;
        }
        frame.extended = (in.can_id & CAN_EFF_FLAG) != 0;
        frame.id = in.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
        frame.fd = n == static_cast<ssize_t>(CANFD_MTU);
        frame.length = in.len > 64 ? 64 : in.len;
        std::memcpy(frame.data, in.data, frame.length);
        ++stats_.framesReceived;
        return CanIo::kDone;
    }
}

}  // namespace pickline
