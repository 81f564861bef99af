// An emulated UVC RGB-D camera behind VideoDeviceOps: capture nodes that answer the V4L2 ioctls
// the way uvcvideo does (S_FMT adjusts to the nearest mode instead of failing, S_PARM snaps to a
// rate the mode has, DQBUF gives EAGAIN when nothing is filled), own real buffers that mmap hands
// out, and produce frames on a fake clock that poll() advances. Tests reach in to make a node
// stop, vanish, flag a frame corrupt, truncate it or shift its timestamps.
#pragma once

#include <linux/videodev2.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "drivers/camera/video_device_ops.hpp"

namespace pickline::test {

class FakeCaptureClock final : public CaptureClock {
public:
    std::int64_t now_ns() const noexcept override { return now_ns_; }
    void sleepUntil_ns(std::int64_t t_ns) const noexcept override {
        if (t_ns > now_ns_) now_ns_ = t_ns;
        ++sleeps_;
    }
    void advance_ns(std::int64_t d_ns) noexcept { now_ns_ += d_ns; }
    int sleeps() const noexcept { return sleeps_; }

private:
    mutable std::int64_t now_ns_ = 1'000'000'000;  // 1 s after boot
    mutable int sleeps_ = 0;
};

struct EmulatedMode {
    std::uint32_t fourcc = 0;
    int width = 0;
    int height = 0;
    std::vector<int> rates;  // frames per second this mode offers
};

struct EmulatedNode {
    // What the node offers.
    std::vector<EmulatedMode> modes;
    std::uint32_t deviceCaps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
    bool rateSettable = true;
    int maxBuffers = 8;
    std::size_t linePadding = 0;  // bytes per line beyond the pixels

    // Behaviour, changed by tests between grabs. The queues are reserved at REQBUFS, so
    // streaming allocates nothing and the tests' allocation guards see the source alone.
    bool present = true;          // false: unplugged (open ENOENT, ioctl ENODEV, poll POLLERR)
    bool producing = true;        // false: streaming but no frames arrive
    std::int64_t timestampOffset_us = 0;  // added to this node's driver timestamps
    int flagErrorNext = 0;        // the next N frames carry V4L2_BUF_FLAG_ERROR
    int truncateNext = 0;         // the next N frames have half their bytes
    int zeroNext = 0;             // the next N frames are all zero
    int skipNext = 0;             // the driver drops the next N frames (sequence gaps)

    // State as the driver sees it.
    int fd = -1;
    std::uint32_t fourcc = 0;
    int width = 0;
    int height = 0;
    int fps = 30;
    std::size_t bytesPerLine = 0;
    std::size_t sizeImage = 0;
    bool streaming = false;
    std::vector<std::vector<std::uint8_t>> buffers;
    std::vector<bool> mapped;
    std::vector<std::uint32_t> queued;  // owned by the driver, waiting to be filled (oldest first)
    struct Filled {
        std::uint32_t index;
        std::uint32_t sequence;
        std::int64_t timestamp_us;
        std::uint32_t bytesUsed;
        bool error;
    };
    std::vector<Filled> filled;         // filled, waiting for DQBUF (oldest first)
    std::uint32_t sequence = 0;
    std::int64_t nextFrame_ns = 0;
    int opens = 0;

    std::size_t userHeld() const noexcept {
        return buffers.size() - queued.size() - filled.size();
    }
};

class EmulatedVideoDevices final : public VideoDeviceOps {
public:
    explicit EmulatedVideoDevices(FakeCaptureClock& clock) : clock_(clock) {}

    // A D435i-like pair: depth Z16 848x480 / 640x480 at 30 and 15 fps, colour YUYV and RGB3
    // 1280x720 / 640x480 at 30 and 15 fps.
    void addD435i(const std::string& depthPath, const std::string& colourPath);
    EmulatedNode& add(const std::string& path, EmulatedNode node);
    EmulatedNode& node(const std::string& path) { return nodes_.at(path); }

    // The pixel value the emulator writes: depth counts 1000 + sequence; colour YUYV
    // Y = 16 + (sequence % 200), U = V = 128 (a grey level); RGB3 all channels sequence % 256.
    static std::uint16_t depthValue(std::uint32_t sequence) noexcept {
        return static_cast<std::uint16_t>(1000 + sequence);
    }

    int open(const char* path, int flags) noexcept override;
    int close(int fd) noexcept override;
    int ioctl(int fd, unsigned long request, void* arg) noexcept override;
    void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) noexcept override;
    int munmap(void* address, std::size_t length) noexcept override;
    int poll(pollfd* fds, nfds_t count, int timeout_ms) noexcept override;

    int openFds() const noexcept;
    int mappedBuffers() const noexcept;

private:
    EmulatedNode* byFd(int fd) noexcept;
    void produceDue(EmulatedNode& n) noexcept;
    void fill(EmulatedNode& n, std::uint32_t index, std::uint32_t sequence) noexcept;

    FakeCaptureClock& clock_;
    std::map<std::string, EmulatedNode> nodes_;
    int nextFd_ = 100;
};

}  // namespace pickline::test
