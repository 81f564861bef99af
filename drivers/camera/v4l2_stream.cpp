#include "drivers/camera/v4l2_stream.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace pickline {

namespace {

template <typename T>
T zeroed() noexcept {
    T value;
    std::memset(&value, 0, sizeof value);
    return value;
}

std::int64_t timestampUs(const timeval& tv) noexcept {
    return static_cast<std::int64_t>(tv.tv_sec) * 1000000 + static_cast<std::int64_t>(tv.tv_usec);
}

}  // namespace

FourccText fourccText(std::uint32_t fourcc) noexcept {
    FourccText t{};
    for (int i = 0; i < 4; ++i) {
        const auto c = static_cast<char>((fourcc >> (8 * i)) & 0xffu);
        t.text[i] = (c >= 32 && c < 127) ? c : '?';
    }
    t.text[4] = '\0';
    // Trailing blanks ("Z16 ") read badly in a message.
    for (int i = 3; i > 0 && t.text[i] == ' '; --i) t.text[i] = '\0';
    return t;
}

bool isDeviceGoneErrno(int savedErrno) noexcept {
    return savedErrno == ENODEV || savedErrno == ENXIO || savedErrno == EIO || savedErrno == ENOENT ||
           savedErrno == ESHUTDOWN || savedErrno == EPIPE;
}

void V4l2Stream::bind(VideoDeviceOps& ops, const V4l2StreamRequest& request) noexcept {
    close();
    ops_ = &ops;
    request_ = request;
}

Error V4l2Stream::deviceError(int savedErrno, const char* call) const noexcept {
    const ErrorCode code = isDeviceGoneErrno(savedErrno) ? ErrorCode::kDevice : ErrorCode::kIo;
    return Error::fromErrno(code, savedErrno, "v4l2 %s %s: %s", request_.role, request_.device, call);
}

Status V4l2Stream::open() noexcept {
    close();
    if (ops_ == nullptr) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "v4l2 %s: open() before bind()", request_.role);
    }
    if (request_.bufferCount < 2 || request_.bufferCount > kMaxBuffers) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "v4l2 %s %s: %d buffers asked; 2 to %d allowed",
                             request_.role, request_.device, request_.bufferCount, kMaxBuffers);
    }
    fd_ = ops_->open(request_.device, O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
        const int saved = errno;
        fd_ = -1;
        return std::unexpected(deviceError(saved, "open"));
    }
    auto cap = zeroed<v4l2_capability>();
    if (ops_->ioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) {
        const Error e = deviceError(errno, "VIDIOC_QUERYCAP (is it a V4L2 device?)");
        close();
        return std::unexpected(e);
    }
    const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps
                                                                               : cap.capabilities;
    if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0 || (caps & V4L2_CAP_STREAMING) == 0) {
        close();
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "v4l2 %s %s: not a streaming capture node (capabilities 0x%08x); "
                             "a UVC camera has several nodes, pick the capture one (v4l2-ctl --list-devices)",
                             request_.role, request_.device, caps);
    }
    Status s = negotiateFormat();
    if (s) s = negotiateRate();
    if (s) s = mapBuffers();
    if (!s) {
        close();
        return s;
    }
    return {};
}

Status V4l2Stream::negotiateFormat() noexcept {
    const FourccText wanted = fourccText(request_.pixelFormat);
    // The offered formats, listed in the message when the wanted one is not among them.
    char offered[96] = {};
    std::size_t used = 0;
    bool found = false;
    for (std::uint32_t i = 0; i < 64; ++i) {
        auto desc = zeroed<v4l2_fmtdesc>();
        desc.index = i;
        desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        if (ops_->ioctl(fd_, VIDIOC_ENUM_FMT, &desc) < 0) {
            if (errno == EINVAL) break;  // end of the list
            return std::unexpected(deviceError(errno, "VIDIOC_ENUM_FMT"));
        }
        found = found || desc.pixelformat == request_.pixelFormat;
        const FourccText name = fourccText(desc.pixelformat);
        const int n = std::snprintf(offered + used, sizeof offered - used, "%s%s", used == 0 ? "" : ", ",
                                    name.text);
        if (n > 0 && used + static_cast<std::size_t>(n) < sizeof offered) used += static_cast<std::size_t>(n);
    }
    if (!found) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "v4l2 %s %s: pixel format %s not offered (offers: %s)",
                             request_.role, request_.device, wanted.text, used == 0 ? "none" : offered);
    }
    auto fmt = zeroed<v4l2_format>();
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = static_cast<std::uint32_t>(request_.width);
    fmt.fmt.pix.height = static_cast<std::uint32_t>(request_.height);
    fmt.fmt.pix.pixelformat = request_.pixelFormat;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if (ops_->ioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) {
        return std::unexpected(deviceError(errno, "VIDIOC_S_FMT"));
    }
    // S_FMT adjusts instead of failing: the answer is what the node will really send.
    const FourccText got = fourccText(fmt.fmt.pix.pixelformat);
    if (fmt.fmt.pix.pixelformat != request_.pixelFormat ||
        fmt.fmt.pix.width != static_cast<std::uint32_t>(request_.width) ||
        fmt.fmt.pix.height != static_cast<std::uint32_t>(request_.height)) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "v4l2 %s %s: asked for %s %dx%d, the driver gives %s %ux%u; "
                             "set camera.%s_width/height to a mode it has (v4l2-ctl --list-formats-ext)",
                             request_.role, request_.device, wanted.text, request_.width, request_.height,
                             got.text, fmt.fmt.pix.width, fmt.fmt.pix.height, request_.role);
    }
    const std::size_t bytesPerPixel = request_.pixelFormat == V4L2_PIX_FMT_RGB24 ? 3 : 2;
    const std::size_t minLine = static_cast<std::size_t>(request_.width) * bytesPerPixel;
    bytesPerLine_ = fmt.fmt.pix.bytesperline == 0 ? minLine : fmt.fmt.pix.bytesperline;
    sizeImage_ = fmt.fmt.pix.sizeimage;
    const std::size_t needed = bytesPerLine_ * static_cast<std::size_t>(request_.height);
    if (bytesPerLine_ < minLine || sizeImage_ < needed) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "v4l2 %s %s: driver reports %zu bytes per line and %zu per image for %s %dx%d; "
                             "at least %zu and %zu needed",
                             request_.role, request_.device, bytesPerLine_, sizeImage_, wanted.text,
                             request_.width, request_.height, minLine, needed);
    }
    return {};
}

Status V4l2Stream::negotiateRate() noexcept {
    auto parm = zeroed<v4l2_streamparm>();
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (ops_->ioctl(fd_, VIDIOC_G_PARM, &parm) < 0) {
        return std::unexpected(deviceError(errno, "VIDIOC_G_PARM"));
    }
    if ((parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) == 0) {
        return {};  // a fixed-rate node: nothing to set
    }
    parm.parm.capture.timeperframe.numerator = 1;
    parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(request_.fps);
    if (ops_->ioctl(fd_, VIDIOC_S_PARM, &parm) < 0) {
        return std::unexpected(deviceError(errno, "VIDIOC_S_PARM"));
    }
    const v4l2_fract got = parm.parm.capture.timeperframe;
    const double fps = got.numerator == 0 ? 0.0 : static_cast<double>(got.denominator) / got.numerator;
    const double wanted = static_cast<double>(request_.fps);
    if (!(fps > wanted * 0.99 && fps < wanted * 1.01)) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "v4l2 %s %s: asked for %d fps, the driver gives %u/%u s per frame (%.2f fps) at "
                             "%dx%d; set camera.fps to a rate of this mode",
                             request_.role, request_.device, request_.fps, got.numerator, got.denominator,
                             fps, request_.width, request_.height);
    }
    return {};
}

Status V4l2Stream::mapBuffers() noexcept {
    auto req = zeroed<v4l2_requestbuffers>();
    req.count = static_cast<std::uint32_t>(request_.bufferCount);
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (ops_->ioctl(fd_, VIDIOC_REQBUFS, &req) < 0) {
        return std::unexpected(deviceError(errno, "VIDIOC_REQBUFS"));
    }
    if (req.count < 2) {
        return PICKLINE_FAIL(ErrorCode::kDevice, "v4l2 %s %s: driver granted %u buffers, 2 needed",
                             request_.role, request_.device, req.count);
    }
    bufferCount_ = req.count > static_cast<std::uint32_t>(kMaxBuffers) ? kMaxBuffers : static_cast<int>(req.count);
    for (int i = 0; i < bufferCount_; ++i) {
        auto buf = zeroed<v4l2_buffer>();
        buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buf.memory = V4L2_MEMORY_MMAP;
        buf.index = static_cast<std::uint32_t>(i);
        if (ops_->ioctl(fd_, VIDIOC_QUERYBUF, &buf) < 0) {
            return std::unexpected(deviceError(errno, "VIDIOC_QUERYBUF"));
        }
        if (buf.length < sizeImage_) {
            return PICKLINE_FAIL(ErrorCode::kDevice, "v4l2 %s %s: buffer %d holds %u bytes, %zu needed",
                                 request_.role, request_.device, i, buf.length, sizeImage_);
        }
        void* address = ops_->mmap(buf.length, PROT_READ, MAP_SHARED, fd_, static_cast<off_t>(buf.m.offset));
        if (address == MAP_FAILED) {
            return std::unexpected(deviceError(errno, "mmap"));
        }
        buffers_[static_cast<std::size_t>(i)] = Mapping{address, buf.length};
    }
    for (int i = 0; i < bufferCount_; ++i) {
        PICKLINE_TRY(requeue(static_cast<std::uint32_t>(i)));
    }
    return {};
}

Status V4l2Stream::start() noexcept {
    if (fd_ < 0) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "v4l2 %s %s: start() on a closed node", request_.role,
                             request_.device);
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (ops_->ioctl(fd_, VIDIOC_STREAMON, &type) < 0) {
        return std::unexpected(deviceError(errno, "VIDIOC_STREAMON"));
    }
    streaming_ = true;
    return {};
}

void V4l2Stream::close() noexcept {
    if (fd_ >= 0 && streaming_) {
        int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        ops_->ioctl(fd_, VIDIOC_STREAMOFF, &type);
    }
    streaming_ = false;
    for (Mapping& m : buffers_) {
        if (m.address != nullptr) ops_->munmap(m.address, m.length);
        m = Mapping{};
    }
    if (fd_ >= 0) ops_->close(fd_);  // closing frees the driver's buffers too
    fd_ = -1;
    bufferCount_ = 0;
}

DequeueResult V4l2Stream::dequeue(V4l2Frame& out, Error& error) noexcept {
    auto buf = zeroed<v4l2_buffer>();
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (ops_->ioctl(fd_, VIDIOC_DQBUF, &buf) < 0) {
        if (errno == EAGAIN) return DequeueResult::kNotReady;
        error = deviceError(errno, "VIDIOC_DQBUF");
        return DequeueResult::kFailed;
    }
    if (buf.index >= static_cast<std::uint32_t>(bufferCount_)) {
        error = Error::make(ErrorCode::kDevice, "v4l2 %s %s: driver returned buffer %u of %d", request_.role,
                            request_.device, buf.index, bufferCount_);
        return DequeueResult::kFailed;
    }
    const Mapping& m = buffers_[buf.index];
    out.index = buf.index;
    out.data = static_cast<const std::uint8_t*>(m.address);
    out.bytesUsed = buf.bytesused > m.length ? m.length : buf.bytesused;
    out.timestamp_us = timestampUs(buf.timestamp);
    out.sequence = buf.sequence;
    out.driverError = (buf.flags & V4L2_BUF_FLAG_ERROR) != 0;
    return DequeueResult::kFrame;
}

Status V4l2Stream::requeue(std::uint32_t index) noexcept {
    auto buf = zeroed<v4l2_buffer>();
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = index;
    if (ops_->ioctl(fd_, VIDIOC_QBUF, &buf) < 0) {
        return std::unexpected(deviceError(errno, "VIDIOC_QBUF"));
    }
    return {};
}

}  // namespace pickline
