// One V4L2 capture node (a UVC camera's depth or colour function) as a stream of mmap buffers,
// in the shape of libcamera's V4L2VideoDevice: open() negotiates the format, size and rate and
// maps a ring of driver buffers, all queued; start()/stop() stream; dequeue() hands out the
// oldest filled buffer, which the caller gives back with requeue() once it has copied it.
// Everything goes through VideoDeviceOps, and nothing allocates: the ring is a fixed array, the
// device path a caller-owned string. A failed call keeps errno in the Error; a node that
// vanished (ENODEV and friends) is reported as ErrorCode::kDevice so the owner can reconnect.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "algorithms/core/error.hpp"
#include "drivers/camera/video_device_ops.hpp"

namespace pickline {

struct V4l2StreamRequest {
    const char* role = "";          // "depth", "colour": for messages
    const char* device = "";        // /dev/videoN; the caller keeps the string alive
    std::uint32_t pixelFormat = 0;  // V4L2 fourcc
    int width = 0;
    int height = 0;
    int fps = 30;
    int bufferCount = 4;            // asked for; the driver may grant fewer (at least 2) or more
};

struct V4l2Frame {
    std::uint32_t index = 0;        // driver buffer, to requeue
    const std::uint8_t* data = nullptr;
    std::size_t bytesUsed = 0;
    std::int64_t timestamp_us = 0;  // driver timestamp (CLOCK_MONOTONIC for UVC)
    std::uint32_t sequence = 0;     // driver frame counter; gaps are frames the driver dropped
    bool driverError = false;       // V4L2_BUF_FLAG_ERROR: the data may be corrupt
};

enum class DequeueResult : std::uint8_t { kFrame, kNotReady, kFailed };

class V4l2Stream {
public:
    static constexpr int kMaxBuffers = 16;

    V4l2Stream() = default;
    V4l2Stream(const V4l2Stream&) = delete;
    V4l2Stream& operator=(const V4l2Stream&) = delete;
    ~V4l2Stream() { close(); }

    void bind(VideoDeviceOps& ops, const V4l2StreamRequest& request) noexcept;

    // Opens and negotiates: QUERYCAP (capture + streaming), ENUM_FMT (the format is offered),
    // S_FMT (the driver must answer exactly the format and size asked), S_PARM (the rate, within
    // 1 %), REQBUFS, QUERYBUF + mmap, QBUF of every buffer. On failure the node is closed again.
    Status open() noexcept;
    Status start() noexcept;        // VIDIOC_STREAMON
    void close() noexcept;          // STREAMOFF, unmap, close; errors ignored (the node may be gone)

    // After poll() said the node is readable. kNotReady: EAGAIN (nothing filled after all).
    DequeueResult dequeue(V4l2Frame& out, Error& error) noexcept;
    Status requeue(std::uint32_t index) noexcept;

    bool isOpen() const noexcept { return fd_ >= 0; }
    bool isStreaming() const noexcept { return streaming_; }
    int fd() const noexcept { return fd_; }
    int bufferCount() const noexcept { return bufferCount_; }
    std::size_t bytesPerLine() const noexcept { return bytesPerLine_; }
    std::size_t sizeImage() const noexcept { return sizeImage_; }
    const V4l2StreamRequest& request() const noexcept { return request_; }

private:
    Status negotiateFormat() noexcept;
    Status negotiateRate() noexcept;
    Status mapBuffers() noexcept;
    Error deviceError(int savedErrno, const char* call) const noexcept;

    struct Mapping {
        void* address = nullptr;
        std::size_t length = 0;
    };

    VideoDeviceOps* ops_ = nullptr;
    V4l2StreamRequest request_;
    int fd_ = -1;
    bool streaming_ = false;
    int bufferCount_ = 0;
    std::size_t bytesPerLine_ = 0;
    std::size_t sizeImage_ = 0;
    std::array<Mapping, kMaxBuffers> buffers_{};
};

// "Z16 ", "YUYV": a fourcc as text, for messages.
struct FourccText {
    char text[8];
};
FourccText fourccText(std::uint32_t fourcc) noexcept;

// ENODEV, ENXIO, EIO, ENOENT, ESHUTDOWN, EPIPE: the device is gone (unplugged, reset).
bool isDeviceGoneErrno(int savedErrno) noexcept;

}  // namespace pickline
