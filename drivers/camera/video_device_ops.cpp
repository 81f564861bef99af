#include "drivers/camera/video_device_ops.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>

namespace pickline {

namespace {

class LinuxVideoDeviceOps final : public VideoDeviceOps {
public:
    int open(const char* path, int flags) noexcept override { return ::open(path, flags); }
    int close(int fd) noexcept override { return ::close(fd); }
    int ioctl(int fd, unsigned long request, void* arg) noexcept override {
        int r = 0;
        do {
            r = ::ioctl(fd, request, arg);
        } while (r < 0 && errno == EINTR);
        return r;
    }
    void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) noexcept override {
        return ::mmap(nullptr, length, prot, flags, fd, offset);
    }
    int munmap(void* address, std::size_t length) noexcept override { return ::munmap(address, length); }
    int poll(pollfd* fds, nfds_t count, int timeout_ms) noexcept override {
        return ::poll(fds, count, timeout_ms);
    }
};

class MonotonicCaptureClock final : public CaptureClock {
public:
    std::int64_t now_ns() const noexcept override {
        timespec ts{};
        clock_gettime(CLOCK_MONOTONIC, &ts);
        return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
    }
    void sleepUntil_ns(std::int64_t t_ns) const noexcept override {
        timespec ts{};
        ts.tv_sec = static_cast<time_t>(t_ns / 1000000000);
        ts.tv_nsec = static_cast<long>(t_ns % 1000000000);
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
        }
    }
};

}  // namespace

VideoDeviceOps& linuxVideoDeviceOps() noexcept {
    static LinuxVideoDeviceOps ops;
    return ops;
}

const CaptureClock& monotonicCaptureClock() noexcept {
    static const MonotonicCaptureClock clock;
    return clock;
}

}  // namespace pickline
