#include "firmware/app/camera_factory.hpp"

#include "drivers/camera/v4l2_rgbd_source.hpp"
#include "drivers/camera/video_device_ops.hpp"
#include "drivers/replay/replay_format.hpp"
#include "drivers/replay/replay_source.hpp"
#if PICKLINE_HAVE_LIBCAMERA
#include "drivers/camera/libcamera_source.hpp"
#endif

namespace pickline {

namespace {

Expected<Calibration> readCameraCalibration(const CameraConfig& c) {
    auto calibration = readCalibration(c.calibrationFile);
    if (!calibration) {
        Error e = calibration.error();
        e.prefix("camera.calibration_file: ");
        return std::unexpected(e);
    }
    return *calibration;
}

Expected<std::unique_ptr<CameraSource>> makeReplay(const Config& config) {
    const CameraConfig& c = config.camera;
    if (c.replayDir.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "%s: no replay folder: set camera.replay_dir or pass --replay DIR",
                             config.sourceName.c_str());
    }
    ReplayOptions replay;
    replay.paced = c.paced;
    replay.loop = c.loop;
    replay.maxPngBytes = config.limits.maxPngBytes;
    replay.cacheBytes = static_cast<std::size_t>(c.replayCache_mib) << 20;
    auto source = ReplaySource::open(c.replayDir, replay);
    if (!source) return std::unexpected(source.error());
    return std::unique_ptr<CameraSource>(std::move(*source));
}

Expected<std::unique_ptr<CameraSource>> makeV4l2(const Config& config) {
    const CameraConfig& c = config.camera;
    auto calibration = readCameraCalibration(c);
    if (!calibration) return std::unexpected(calibration.error());
    if (calibration->depth.depthUnit_mm != c.depthUnit_mm) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "%s says depth_unit_mm %g, camera.depth_unit_mm is %g; make them agree",
                             c.calibrationFile.c_str(), calibration->depth.depthUnit_mm, c.depthUnit_mm);
    }
    V4l2RgbdOptions o;
    o.depthDevice = c.depthDevice;
    o.colourDevice = c.colourDevice;
    o.depthWidth = c.depthWidth;
    o.depthHeight = c.depthHeight;
    o.colourWidth = c.colourWidth;
    o.colourHeight = c.colourHeight;
    o.fps = c.fps;
    o.colourFormat = c.colourFormat == ColourFormatKind::kYuyv ? ColourPixelFormat::kYuyv : ColourPixelFormat::kRgb24;
    o.bufferCount = c.bufferCount;
    o.pairingTolerance_us = c.pairingTolerance_us;
    o.reconnectMin_ms = c.reconnectMin_ms;
    o.reconnectMax_ms = c.reconnectMax_ms;
    o.depthUnit_mm = c.depthUnit_mm;
    o.calibration = *calibration;
    return std::unique_ptr<CameraSource>(
        std::make_unique<V4l2RgbdSource>(o, linuxVideoDeviceOps(), monotonicCaptureClock()));
}

Expected<std::unique_ptr<CameraSource>> makeLibcamera(const Config& config) {
#if PICKLINE_HAVE_LIBCAMERA
    const CameraConfig& c = config.camera;
    LibcameraOptions o;
    o.cameraId = c.libcameraId;
    o.width = c.colourWidth;
    o.height = c.colourHeight;
    o.bufferCount = c.bufferCount;
    if (!c.calibrationFile.empty()) {
        auto calibration = readCameraCalibration(c);
        if (!calibration) return std::unexpected(calibration.error());
        o.calibration = *calibration;
        o.hasCalibration = true;
    }
    return std::unique_ptr<CameraSource>(std::make_unique<LibcameraSource>(o));
#else
    return PICKLINE_FAIL(ErrorCode::kNotFound,
                         "%s: camera.source = \"libcamera\" but this pickline was built without libcamera "
                         "(libcamera-dev was not found at build time)",
                         config.sourceName.c_str());
#endif
}

}  // namespace

bool libcameraBuiltIn() noexcept {
#if PICKLINE_HAVE_LIBCAMERA
    return true;
#else
    return false;
#endif
}

Expected<std::unique_ptr<CameraSource>> makeCameraSource(const Config& config) {
    switch (config.camera.source) {
        case CameraSourceKind::kReplay: return makeReplay(config);
        case CameraSourceKind::kV4l2: return makeV4l2(config);
        case CameraSourceKind::kLibcamera: return makeLibcamera(config);
    }
    return PICKLINE_FAIL(ErrorCode::kInternal, "unknown camera source %d", static_cast<int>(config.camera.source));
}

}  // namespace pickline
