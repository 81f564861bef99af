#include "drivers/camera/libcamera_source.hpp"

#include <sys/mman.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <new>

#include <libcamera/camera.h>
#include <libcamera/camera_manager.h>
#include <libcamera/formats.h>
#include <libcamera/framebuffer.h>
#include <libcamera/framebuffer_allocator.h>
#include <libcamera/logging.h>
#include <libcamera/request.h>
#include <libcamera/stream.h>

namespace pickline {

namespace lc = libcamera;

struct LibcameraSource::Impl {
    static constexpr std::size_t kMaxRequests = 16;

    std::unique_ptr<lc::CameraManager> manager;
    std::shared_ptr<lc::Camera> camera;
    std::unique_ptr<lc::CameraConfiguration> config;
    std::unique_ptr<lc::FrameBufferAllocator> allocator;
    std::vector<std::unique_ptr<lc::Request>> requests;
    struct Mapping {
        void* address = MAP_FAILED;
        std::size_t length = 0;
    };
    std::vector<Mapping> mappings;  // one per request, the buffer's single plane
    lc::Stream* stream = nullptr;
    unsigned stride = 0;
    bool acquired = false;
    bool started = false;

    // Completed requests, handed from libcamera's thread to grab(): a fixed ring under a mutex.
    std::mutex mutex;
    std::condition_variable ready;
    std::array<lc::Request*, kMaxRequests> done{};
    std::size_t head = 0;
    std::size_t count = 0;
    bool disconnected = false;

    Status setUp(const LibcameraOptions& o);

    void onRequestCompleted(lc::Request* request) {
        {
            std::lock_guard<std::mutex> lock(mutex);
            if (count < kMaxRequests) {
                done[(head + count) % kMaxRequests] = request;
                ++count;
            }
        }
        ready.notify_one();
    }
    void onDisconnected() {
        {
            std::lock_guard<std::mutex> lock(mutex);
            disconnected = true;
        }
        ready.notify_one();
    }

    ~Impl() {
        if (started) camera->stop();
        for (Mapping& m : mappings) {
            if (m.address != MAP_FAILED) munmap(m.address, m.length);
        }
        requests.clear();
        allocator.reset();
        if (acquired) camera->release();
        camera.reset();
        if (manager) manager->stop();
    }
};

LibcameraSource::LibcameraSource(const LibcameraOptions& options) : options_(options) {
    char text[256];
    std::snprintf(text, sizeof text, "libcamera %s RGB888 %dx%d, %d buffers, no depth%s",
                  options_.cameraId.empty() ? "(first camera)" : options_.cameraId.c_str(), options_.width,
                  options_.height, options_.bufferCount, options_.hasCalibration ? "" : ", nominal intrinsics");
    description_ = text;
}

LibcameraSource::~LibcameraSource() = default;

Status LibcameraSource::Impl::setUp(const LibcameraOptions& o) {
    Impl& d = *this;
    // libcamera logs to stderr by default; pickline reports what matters itself.
    lc::logSetLevel("*", "ERROR");
    d.manager = std::make_unique<lc::CameraManager>();
    if (const int r = d.manager->start(); r < 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, -r, "libcamera: camera manager did not start"));
    }
    const auto cameras = d.manager->cameras();
    if (cameras.empty()) {
        return PICKLINE_FAIL(ErrorCode::kNotFound,
                             "libcamera: no camera found (is the CSI camera connected and its overlay enabled? "
                             "check with: cam --list)");
    }
    d.camera = o.cameraId.empty() ? cameras.front() : d.manager->get(o.cameraId);
    if (!d.camera) {
        return PICKLINE_FAIL(ErrorCode::kNotFound, "libcamera: camera '%s' not found (%zu others present)",
                             o.cameraId.c_str(), cameras.size());
    }
    if (const int r = d.camera->acquire(); r < 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, -r, "libcamera %s: acquire", d.camera->id().c_str()));
    }
    d.acquired = true;
    d.config = d.camera->generateConfiguration({lc::StreamRole::Viewfinder});
    if (!d.config || d.config->empty()) {
        return PICKLINE_FAIL(ErrorCode::kDevice, "libcamera %s: no viewfinder configuration", d.camera->id().c_str());
    }
    lc::StreamConfiguration& sc = d.config->at(0);
    sc.pixelFormat = lc::formats::BGR888;  // DRM naming: bytes R, G, B in memory, as Rgb8
    sc.size = lc::Size(static_cast<unsigned>(o.width), static_cast<unsigned>(o.height));
    sc.bufferCount = static_cast<unsigned>(o.bufferCount);
    const auto status = d.config->validate();
    if (status == lc::CameraConfiguration::Invalid || sc.pixelFormat != lc::formats::BGR888 ||
        sc.size.width != static_cast<unsigned>(o.width) || sc.size.height != static_cast<unsigned>(o.height)) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "libcamera %s: RGB888 %dx%d not available (it offers %s)",
                             d.camera->id().c_str(), o.width, o.height, sc.toString().c_str());
    }
    if (const int r = d.camera->configure(d.config.get()); r < 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, -r, "libcamera %s: configure", d.camera->id().c_str()));
    }
    d.stream = sc.stream();
    d.stride = sc.stride;
    d.allocator = std::make_unique<lc::FrameBufferAllocator>(d.camera);
    if (const int r = d.allocator->allocate(d.stream); r < 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, -r, "libcamera: buffer allocation"));
    }
    for (const std::unique_ptr<lc::FrameBuffer>& buffer : d.allocator->buffers(d.stream)) {
        if (d.requests.size() >= kMaxRequests) break;
        const lc::FrameBuffer::Plane& plane = buffer->planes().front();
        void* address = mmap(nullptr, plane.length, PROT_READ, MAP_SHARED, plane.fd.get(), plane.offset);
        if (address == MAP_FAILED) {
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, errno, "libcamera: mmap of a frame buffer"));
        }
        d.mappings.push_back({address, plane.length});
        std::unique_ptr<lc::Request> request = d.camera->createRequest(d.requests.size());
        if (!request || request->addBuffer(d.stream, buffer.get()) < 0) {
            return PICKLINE_FAIL(ErrorCode::kDevice, "libcamera: cannot build a capture request");
        }
        d.requests.push_back(std::move(request));
    }
    d.camera->requestCompleted.connect(this, &Impl::onRequestCompleted);
    d.camera->disconnected.connect(this, &Impl::onDisconnected);
    if (const int r = d.camera->start(); r < 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kDevice, -r, "libcamera: start"));
    }
    d.started = true;
    for (std::unique_ptr<lc::Request>& request : d.requests) {
        if (const int r = d.camera->queueRequest(request.get()); r < 0) {
            return std::unexpected(Error::fromErrno(ErrorCode::kDevice, -r, "libcamera: queue request"));
        }
    }
    return {};
}

namespace {

Calibration nominalCalibration(int width, int height) {
    Calibration c;
    Intrinsics& i = c.colour.intrinsics;
    i.width = width;
    i.height = height;
    i.fx = static_cast<double>(width);
    i.fy = static_cast<double>(width);
    i.cx = (width - 1) / 2.0;
    i.cy = (height - 1) / 2.0;
    c.depth = c.colour;
    return c;
}

}  // namespace

Expected<CameraFormat> LibcameraSource::configure(Arena& arena) noexcept {
    (void)arena;  // frame memory is libcamera's (dmabuf) and the caller's ring
    if (!impl_) {
        try {
            impl_ = std::make_unique<Impl>();
            if (Status s = impl_->setUp(options_); !s) {
                impl_.reset();
                return std::unexpected(s.error());
            }
        } catch (const std::exception& e) {
            impl_.reset();
            return PICKLINE_FAIL(ErrorCode::kDevice, "libcamera: %s", e.what());
        }
    }
    format_ = CameraFormat{};
    format_.calibration = options_.hasCalibration ? options_.calibration : nominalCalibration(options_.width, options_.height);
    format_.colourWidth = options_.width;
    format_.colourHeight = options_.height;
    format_.depthWidth = format_.calibration.depth.intrinsics.width;
    format_.depthHeight = format_.calibration.depth.intrinsics.height;
    configured_ = !arena.isSizing();
    return format_;
}

GrabResult LibcameraSource::grab(RgbdFrame& frame, int timeout_ms) noexcept {
    if (!configured_ || !impl_) {
        return GrabResult::failed(Error::make(ErrorCode::kInternal, "libcamera: grab() before configure()"));
    }
    if (frame.colour.width() != format_.colourWidth || frame.colour.height() != format_.colourHeight ||
        frame.depth.width() != format_.depthWidth || frame.depth.height() != format_.depthHeight) {
        return GrabResult::failed(Error::make(ErrorCode::kInternal, "libcamera: frame buffers do not match the configured format"));
    }
    Impl& d = *impl_;
    lc::Request* request = nullptr;
    {
        std::unique_lock<std::mutex> lock(d.mutex);
        d.ready.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return d.count > 0 || d.disconnected; });
        if (d.disconnected) {
            frame.status = FrameStatus::kError;
            return GrabResult::failed(Error::make(ErrorCode::kDevice, "libcamera %s: camera disconnected",
                                                  d.camera->id().c_str()));
        }
        if (d.count == 0) return GrabResult::timeout();
        request = d.done[d.head];
        d.head = (d.head + 1) % Impl::kMaxRequests;
        --d.count;
    }
    const lc::FrameBuffer* buffer = request->findBuffer(d.stream);
    const lc::FrameMetadata& meta = buffer->metadata();
    frame.frameId = static_cast<std::int64_t>(meta.sequence);
    frame.sequence = request->sequence();
    frame.colourTimestamp_us = static_cast<std::int64_t>(meta.timestamp / 1000);
    frame.depthTimestamp_us = frame.colourTimestamp_us;
    frame.hasLabels = false;
    frame.hasInstances = false;
    GrabResult result = GrabResult::frame();
    frame.status = FrameStatus::kOk;
    if (request->status() != lc::Request::RequestComplete || meta.status != lc::FrameMetadata::FrameSuccess) {
        frame.status = FrameStatus::kError;
        result = GrabResult::failed(Error::make(ErrorCode::kDevice, "libcamera: frame %u failed or was cancelled",
                                                meta.sequence));
    } else {
        const auto* pixels = static_cast<const std::uint8_t*>(d.mappings[request->cookie()].address);
        const std::size_t rowBytes = static_cast<std::size_t>(format_.colourWidth) * sizeof(Rgb8);
        for (int y = 0; y < format_.colourHeight; ++y) {
            std::memcpy(frame.colour.row(y), pixels + static_cast<std::size_t>(y) * d.stride, rowBytes);
        }
        for (int y = 0; y < format_.depthHeight; ++y) {
            std::memset(frame.depth.row(y), 0, static_cast<std::size_t>(format_.depthWidth) * sizeof(std::uint16_t));
        }
    }
    request->reuse(lc::Request::ReuseBuffers);
    // A request that does not go back shows as fewer frames in flight, then as timeouts.
    (void)d.camera->queueRequest(request);
    return result;
}

}  // namespace pickline
