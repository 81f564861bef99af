// A CSI colour camera through libcamera, behind the same CameraSource interface. It has no depth:
// the depth image stays all zero (profiles that need depth refuse those frames), at the depth size
// of the calibration (or the colour size without one). Built only when pkg-config finds libcamera
// (PICKLINE_HAVE_LIBCAMERA); the libcamera types stay in the .cpp.
//
// configure() starts the camera manager and takes the first camera (or the one named); with none
// it fails with "libcamera: no camera found". It asks for RGB888 in memory order at the configured
// size and refuses an adjusted format. Start-up allocates (libcamera's own containers); grab()
// waits for a completed request, copies its buffer into the caller's frame and queues the request
// again, without allocating. A camera that disconnects gives kError frames from then on.
#pragma once

#include <memory>
#include <string>

#include "drivers/camera/camera_source.hpp"

namespace pickline {

struct LibcameraOptions {
    std::string cameraId;      // empty: the first camera libcamera lists
    int width = 1280;
    int height = 720;
    int bufferCount = 4;
    Calibration calibration;   // from camera.calibration_file
    bool hasCalibration = false;  // false: nominal intrinsics (fx = fy = width, centred), no depth
};

class LibcameraSource final : public CameraSource {
public:
    explicit LibcameraSource(const LibcameraOptions& options);
    ~LibcameraSource() override;
    LibcameraSource(const LibcameraSource&) = delete;
    LibcameraSource& operator=(const LibcameraSource&) = delete;

    const char* description() const noexcept override { return description_.c_str(); }
    Expected<CameraFormat> configure(Arena& arena) noexcept override;
    GrabResult grab(RgbdFrame& frame, int timeout_ms) noexcept override;

private:
    struct Impl;
    LibcameraOptions options_;
    std::string description_;
    std::unique_ptr<Impl> impl_;
    CameraFormat format_;
    bool configured_ = false;
};

}  // namespace pickline
