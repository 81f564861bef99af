#include "tests/drivers/camera/emulated_uvc.hpp"

#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <set>

namespace pickline::test {

namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;
constexpr std::int64_t kNsPerMs = 1'000'000;
constexpr std::uint32_t kOffsetStride = 1u << 24;  // mmap cookie per buffer, as QUERYBUF reports

std::size_t bytesPerPixel(std::uint32_t fourcc) noexcept { return fourcc == V4L2_PIX_FMT_RGB24 ? 3 : 2; }

std::int64_t period_ns(const EmulatedNode& n) noexcept { return kNsPerSecond / (n.fps > 0 ? n.fps : 30); }

int fail(int e) noexcept {
    errno = e;
    return -1;
}

}  // namespace

void EmulatedVideoDevices::addD435i(const std::string& depthPath, const std::string& colourPath) {
    EmulatedNode depth;
    for (auto [w, h] : {std::pair{848, 480}, std::pair{640, 480}, std::pair{424, 240}}) {
        depth.modes.push_back({V4L2_PIX_FMT_Z16, w, h, {30, 15, 6}});
    }
    add(depthPath, depth);
    EmulatedNode colour;
    for (std::uint32_t f : {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_RGB24}) {
        for (auto [w, h] : {std::pair{1280, 720}, std::pair{640, 480}, std::pair{424, 240}}) {
            colour.modes.push_back({f, w, h, {30, 15, 6}});
        }
    }
    colour.linePadding = 64;  // strides wider than the pixels must be honoured
    add(colourPath, colour);
}

EmulatedNode& EmulatedVideoDevices::add(const std::string& path, EmulatedNode node) {
    return nodes_[path] = std::move(node);
}

EmulatedNode* EmulatedVideoDevices::byFd(int fd) noexcept {
    for (auto& [path, n] : nodes_) {
        if (n.fd == fd && fd >= 0) return &n;
    }
    return nullptr;
}

int EmulatedVideoDevices::open(const char* path, int flags) noexcept {
    (void)flags;
    auto it = nodes_.find(path);
    if (it == nodes_.end() || !it->second.present) return fail(ENOENT);
    EmulatedNode& n = it->second;
    if (n.fd >= 0) return fail(EBUSY);
    n.fd = nextFd_++;
    ++n.opens;
    return n.fd;
}

int EmulatedVideoDevices::close(int fd) noexcept {
    EmulatedNode* n = byFd(fd);
    if (n == nullptr) return fail(EBADF);
    n->fd = -1;
    n->streaming = false;
    n->queued.clear();
    n->filled.clear();
    n->buffers.clear();
    n->mapped.clear();
    return 0;
}

void EmulatedVideoDevices::fill(EmulatedNode& n, std::uint32_t index, std::uint32_t sequence) noexcept {
    std::vector<std::uint8_t>& b = n.buffers[index];
    std::memset(b.data(), 0xEE, b.size());  // padding and slack keep a marker
    const std::size_t bpp = bytesPerPixel(n.fourcc);
    const bool zero = n.zeroNext > 0;
    if (zero) --n.zeroNext;
    for (int y = 0; y < n.height; ++y) {
        std::uint8_t* row = b.data() + static_cast<std::size_t>(y) * n.bytesPerLine;
        for (int x = 0; x < n.width; ++x) {
            std::uint8_t* p = row + static_cast<std::size_t>(x) * bpp;
            if (zero) {
                std::memset(p, 0, bpp);
            } else if (n.fourcc == V4L2_PIX_FMT_Z16) {
                const std::uint16_t v = depthValue(sequence);
                p[0] = static_cast<std::uint8_t>(v & 0xff);
                p[1] = static_cast<std::uint8_t>(v >> 8);
            } else if (n.fourcc == V4L2_PIX_FMT_YUYV) {
                // Y0 U Y1 V: even pixels carry U, odd ones V.
                p[0] = static_cast<std::uint8_t>(16 + sequence % 200);
                p[1] = 128;
            } else {
                std::memset(p, static_cast<int>(sequence % 256), bpp);
            }
        }
    }
}

void EmulatedVideoDevices::produceDue(EmulatedNode& n) noexcept {
    if (!n.streaming || !n.present) return;
    const std::int64_t now = clock_.now_ns();
    if (!n.producing) {
        // A stalled sensor keeps its clock: frames resume in phase with the other node.
        while (n.nextFrame_ns <= now) n.nextFrame_ns += period_ns(n);
        return;
    }
    while (n.nextFrame_ns <= now) {
        const std::uint32_t seq = n.sequence++;
        const std::int64_t t_us = n.nextFrame_ns / 1000 + n.timestampOffset_us;
        n.nextFrame_ns += period_ns(n);
        if (n.skipNext > 0) {
            --n.skipNext;
            continue;
        }
        if (n.queued.empty()) continue;  // no buffer: the driver drops the frame
        const std::uint32_t index = n.queued.front();
        n.queued.erase(n.queued.begin());
        fill(n, index, seq);
        EmulatedNode::Filled f{index, seq, t_us, static_cast<std::uint32_t>(n.sizeImage), false};
        if (n.truncateNext > 0) {
            --n.truncateNext;
            f.bytesUsed /= 2;
        }
        if (n.flagErrorNext > 0) {
            --n.flagErrorNext;
            f.error = true;
        }
        n.filled.push_back(f);
    }
}

int EmulatedVideoDevices::ioctl(int fd, unsigned long request, void* arg) noexcept {
    EmulatedNode* np = byFd(fd);
    if (np == nullptr) return fail(EBADF);
    EmulatedNode& n = *np;
    if (!n.present) return fail(ENODEV);
    switch (request) {
        case VIDIOC_QUERYCAP: {
            auto* cap = static_cast<v4l2_capability*>(arg);
            std::memset(cap, 0, sizeof *cap);
            std::strcpy(reinterpret_cast<char*>(cap->driver), "uvcvideo");
            cap->device_caps = n.deviceCaps;
            cap->capabilities = n.deviceCaps | V4L2_CAP_DEVICE_CAPS;
            return 0;
        }
        case VIDIOC_ENUM_FMT: {
            auto* desc = static_cast<v4l2_fmtdesc*>(arg);
            std::vector<std::uint32_t> formats;
            for (const EmulatedMode& m : n.modes) {
                bool seen = false;
                for (std::uint32_t f : formats) seen = seen || f == m.fourcc;
                if (!seen) formats.push_back(m.fourcc);
            }
            if (desc->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || desc->index >= formats.size()) return fail(EINVAL);
            desc->pixelformat = formats[desc->index];
            return 0;
        }
        case VIDIOC_S_FMT: {
            if (n.streaming || !n.buffers.empty()) return fail(EBUSY);
            if (n.modes.empty()) return fail(EINVAL);
            auto& pix = static_cast<v4l2_format*>(arg)->fmt.pix;
            // uvcvideo: an unknown format becomes the first one; the size the nearest of that format.
            std::uint32_t fourcc = n.modes.front().fourcc;
            for (const EmulatedMode& m : n.modes) {
                if (m.fourcc == pix.pixelformat) fourcc = m.fourcc;
            }
            const EmulatedMode* best = nullptr;
            long bestScore = 0;
            for (const EmulatedMode& m : n.modes) {
                if (m.fourcc != fourcc) continue;
                const long score = std::labs(static_cast<long>(m.width) - static_cast<long>(pix.width)) +
                                   std::labs(static_cast<long>(m.height) - static_cast<long>(pix.height));
                if (best == nullptr || score < bestScore) {
                    best = &m;
                    bestScore = score;
                }
            }
            n.fourcc = fourcc;
            n.width = best->width;
            n.height = best->height;
            n.bytesPerLine = static_cast<std::size_t>(n.width) * bytesPerPixel(fourcc) + n.linePadding;
            n.sizeImage = n.bytesPerLine * static_cast<std::size_t>(n.height);
            pix.pixelformat = fourcc;
            pix.width = static_cast<std::uint32_t>(n.width);
            pix.height = static_cast<std::uint32_t>(n.height);
            pix.bytesperline = static_cast<std::uint32_t>(n.bytesPerLine);
            pix.sizeimage = static_cast<std::uint32_t>(n.sizeImage);
            pix.field = V4L2_FIELD_NONE;
            return 0;
        }
        case VIDIOC_G_PARM:
        case VIDIOC_S_PARM: {
            auto* parm = static_cast<v4l2_streamparm*>(arg);
            if (request == VIDIOC_S_PARM) {
                if (!n.rateSettable) return fail(EINVAL);
                const v4l2_fract asked = parm->parm.capture.timeperframe;
                const int wanted = asked.numerator == 0 ? 30 : static_cast<int>(asked.denominator / asked.numerator);
                int best = n.fps;
                for (const EmulatedMode& m : n.modes) {
                    if (m.fourcc != n.fourcc || m.width != n.width || m.height != n.height) continue;
                    best = m.rates.front();
                    for (int r : m.rates) {
                        if (std::abs(r - wanted) < std::abs(best - wanted)) best = r;
                    }
                }
                n.fps = best;
            }
            std::memset(&parm->parm, 0, sizeof parm->parm);
            parm->parm.capture.capability = n.rateSettable ? V4L2_CAP_TIMEPERFRAME : 0;
            parm->parm.capture.timeperframe = v4l2_fract{1, static_cast<std::uint32_t>(n.fps)};
            return 0;
        }
        case VIDIOC_REQBUFS: {
            auto* req = static_cast<v4l2_requestbuffers*>(arg);
            if (n.streaming) return fail(EBUSY);
            if (req->memory != V4L2_MEMORY_MMAP) return fail(EINVAL);
            const int count = static_cast<int>(req->count) > n.maxBuffers ? n.maxBuffers : static_cast<int>(req->count);
            n.buffers.assign(static_cast<std::size_t>(count), std::vector<std::uint8_t>(n.sizeImage + 100));
            n.mapped.assign(static_cast<std::size_t>(count), false);
            n.queued.clear();
            n.filled.clear();
            n.queued.reserve(static_cast<std::size_t>(count));
            n.filled.reserve(static_cast<std::size_t>(count));
            req->count = static_cast<std::uint32_t>(count);
            return 0;
        }
        case VIDIOC_QUERYBUF: {
            auto* buf = static_cast<v4l2_buffer*>(arg);
            if (buf->index >= n.buffers.size()) return fail(EINVAL);
            buf->length = static_cast<std::uint32_t>(n.buffers[buf->index].size());
            buf->m.offset = buf->index * kOffsetStride;
            return 0;
        }
        case VIDIOC_QBUF: {
            auto* buf = static_cast<v4l2_buffer*>(arg);
            if (buf->index >= n.buffers.size()) return fail(EINVAL);
            for (std::uint32_t q : n.queued) {
                if (q == buf->index) return fail(EINVAL);  // queued twice
            }
            for (const auto& f : n.filled) {
                if (f.index == buf->index) return fail(EINVAL);
            }
            n.queued.push_back(buf->index);
            return 0;
        }
        case VIDIOC_DQBUF: {
            auto* buf = static_cast<v4l2_buffer*>(arg);
            produceDue(n);
            if (!n.streaming) return fail(EINVAL);
            if (n.filled.empty()) return fail(EAGAIN);
            const EmulatedNode::Filled f = n.filled.front();
            n.filled.erase(n.filled.begin());
            buf->index = f.index;
            buf->bytesused = f.bytesUsed;
            buf->sequence = f.sequence;
            buf->timestamp.tv_sec = static_cast<time_t>(f.timestamp_us / 1000000);
            buf->timestamp.tv_usec = static_cast<suseconds_t>(f.timestamp_us % 1000000);
            buf->flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | (f.error ? V4L2_BUF_FLAG_ERROR : 0u);
            return 0;
        }
        case VIDIOC_STREAMON:
            if (n.buffers.empty()) return fail(EINVAL);
            n.streaming = true;
            n.sequence = 0;
            n.nextFrame_ns = clock_.now_ns() + period_ns(n);
            return 0;
        case VIDIOC_STREAMOFF:
            n.streaming = false;
            n.queued.clear();
            n.filled.clear();
            return 0;
        default: return fail(ENOTTY);
    }
}

void* EmulatedVideoDevices::mmap(std::size_t length, int prot, int flags, int fd, off_t offset) noexcept {
    (void)prot;
    (void)flags;
    EmulatedNode* n = byFd(fd);
    if (n == nullptr) {
        errno = EBADF;
        return MAP_FAILED;
    }
    const auto index = static_cast<std::size_t>(offset / kOffsetStride);
    if (!n->present || index >= n->buffers.size() || length > n->buffers[index].size()) {
        errno = n->present ? EINVAL : ENODEV;
        return MAP_FAILED;
    }
    n->mapped[index] = true;
    return n->buffers[index].data();
}

int EmulatedVideoDevices::munmap(void* address, std::size_t length) noexcept {
    (void)length;
    for (auto& [path, n] : nodes_) {
        for (std::size_t i = 0; i < n.buffers.size(); ++i) {
            if (n.buffers[i].data() == address) {
                n.mapped[i] = false;
                return 0;
            }
        }
    }
    return fail(EINVAL);
}

int EmulatedVideoDevices::poll(pollfd* fds, nfds_t count, int timeout_ms) noexcept {
    const std::int64_t deadline = clock_.now_ns() + static_cast<std::int64_t>(timeout_ms) * kNsPerMs;
    while (true) {
        for (auto& [path, n] : nodes_) produceDue(n);
        int ready = 0;
        std::int64_t next = deadline + 1;
        for (nfds_t i = 0; i < count; ++i) {
            fds[i].revents = 0;
            EmulatedNode* n = byFd(fds[i].fd);
            if (n == nullptr) {
                fds[i].revents = POLLNVAL;
            } else if (!n->present) {
                fds[i].revents = POLLERR;
            } else if (!n->filled.empty()) {
                fds[i].revents = static_cast<short>(fds[i].events & POLLIN);
            } else if (n->streaming && n->producing && n->nextFrame_ns < next) {
                next = n->nextFrame_ns;
            }
            if (fds[i].revents != 0) ++ready;
        }
        if (ready > 0) return ready;
        if (next > deadline) {
            clock_.sleepUntil_ns(deadline);
            return 0;
        }
        clock_.sleepUntil_ns(next);
    }
}

int EmulatedVideoDevices::openFds() const noexcept {
    int open = 0;
    for (const auto& [path, n] : nodes_) open += n.fd >= 0 ? 1 : 0;
    return open;
}

int EmulatedVideoDevices::mappedBuffers() const noexcept {
    int mapped = 0;
    for (const auto& [path, n] : nodes_) {
        for (bool m : n.mapped) mapped += m ? 1 : 0;
    }
    return mapped;
}

}  // namespace pickline::test
