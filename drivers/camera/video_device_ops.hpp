// The OS seam of the V4L2 source: the six calls a capture node needs, with the syscalls' own
// contract (return value, errno, MAP_FAILED). The Linux implementation calls the kernel; tests
// put an emulated UVC device behind the same interface, so negotiation, buffer cycling, timeouts
// and a vanished device are exercised without hardware (ArduPilot habit: a Linux HAL and a
// simulated one).
#pragma once

#include <poll.h>
#include <sys/types.h>

#include <cstddef>
#include <cstdint>

namespace pickline {

class VideoDeviceOps {
public:
    virtual ~VideoDeviceOps() = default;

    virtual int open(const char* path, int flags) noexcept = 0;          // fd, or -1 and errno
    virtual int close(int fd) noexcept = 0;
    virtual int ioctl(int fd, unsigned long request, void* arg) noexcept = 0;  // -1 and errno
    virtual void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) noexcept = 0;
    virtual int munmap(void* address, std::size_t length) noexcept = 0;
    virtual int poll(pollfd* fds, nfds_t count, int timeout_ms) noexcept = 0;
};

// The kernel's calls (ioctl retried on EINTR).
VideoDeviceOps& linuxVideoDeviceOps() noexcept;

// CLOCK_MONOTONIC for the back-off and the poll deadline; tests give a fake one that the
// emulated device advances.
class CaptureClock {
public:
    virtual ~CaptureClock() = default;
    virtual std::int64_t now_ns() const noexcept = 0;
    virtual void sleepUntil_ns(std::int64_t t_ns) const noexcept = 0;
};

const CaptureClock& monotonicCaptureClock() noexcept;

}  // namespace pickline
