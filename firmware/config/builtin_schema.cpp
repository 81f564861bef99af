// The schema of Config's own sections. Defaults are the member initialisers in config.hpp (read
// back through the accessors, so they are written once); this table adds names, ranges, units,
// meaning and where each default comes from.
#include <array>

#include "firmware/config/config_schema.hpp"

namespace pickline {

namespace {

constexpr EnumName kSourceNames[] = {
    {"replay", static_cast<int>(CameraSourceKind::kReplay)},
    {"v4l2", static_cast<int>(CameraSourceKind::kV4l2)},
    {"libcamera", static_cast<int>(CameraSourceKind::kLibcamera)},
};

constexpr EnumName kColourFormatNames[] = {
    {"yuyv", static_cast<int>(ColourFormatKind::kYuyv)},
    {"rgb3", static_cast<int>(ColourFormatKind::kRgb3)},
};

constexpr EnumName kSegmenterNames[] = {
    {"truth", static_cast<int>(SegmenterKind::kTruth)},
    {"dnn", static_cast<int>(SegmenterKind::kDnn)},
    {"gmm", static_cast<int>(SegmenterKind::kGmm)},
};

constexpr EnumName kLinkNames[] = {
    {"none", static_cast<int>(LinkKind::kNone)},
    {"serial", static_cast<int>(LinkKind::kSerial)},
    {"can", static_cast<int>(LinkKind::kCan)},
    {"can_log", static_cast<int>(LinkKind::kCanLog)},
};

constexpr EnumName kHandEyeNames[] = {
    {"none", static_cast<int>(HandEyeKind::kNone)},
    {"base", static_cast<int>(HandEyeKind::kBase)},
    {"flange", static_cast<int>(HandEyeKind::kFlange)},
};

constexpr EnumName kTriggerNames[] = {
    {"free_run", static_cast<int>(TriggerKind::kFreeRun)},
    {"gpio", static_cast<int>(TriggerKind::kGpio)},
    {"command", static_cast<int>(TriggerKind::kCommand)},
};

constexpr const char* kDesign = "DESIGN.md";
constexpr const char* kReplayFormat = "REPLAY-FORMAT.md";
constexpr const char* kLitchiRange = "litchi paper Sec. II-B-1 (working range 550-1200 mm)";
constexpr const char* kSensors = "Kinect v2 1920x1080 colour, 512x424 depth; D435i 1280x720 depth";
constexpr const char* kD435i = "RealSense D435i (D400 series datasheet: 848x480 best depth, 30 fps)";
constexpr const char* kCameras = "docs/cameras.md";
constexpr const char* kBudget = "arena budget of one ARM board";
constexpr const char* kBoard = "board wiring; -1: not wired";

using C = CameraConfig;
constexpr KeySpec kCameraKeys[] = {
    enumKey<&C::source>("source", kSourceNames, "where frames come from", kDesign),
    pathKey<&C::replayDir>("replay_dir",
                           "replay folder; required when source = \"replay\" unless --replay DIR",
                           kReplayFormat),
    boolKey<&C::paced>("paced", "replay: pace frames by their t_us, else as fast as possible",
                       kReplayFormat),
    boolKey<&C::loop>("loop", "replay: start again after the last frame", kReplayFormat),
    numberKey<&C::replayCache_mib>("replay_cache_mib", 0, 4096, "MiB",
                                   "replay with loop: decoded frames kept in the arena so that later "
                                   "passes copy them instead of decoding the PNGs again; 0: none",
                                   "docs/soak.md (the bundled scenes take 8.6 to 25 MiB)"),
    stringKey<&C::depthDevice>("depth_device", 255, "v4l2: depth video device", "V4L2 default"),
    stringKey<&C::colourDevice>("colour_device", 255, "v4l2: colour video device", "V4L2 default"),
    numberKey<&C::frameTimeout_ms>("frame_timeout_ms", 10, 60000, "ms",
                                   "a frame later than this is a capture timeout",
                                   "30 frames at 30 fps"),
    pathKey<&C::calibrationFile>("calibration_file",
                                 "v4l2, libcamera: the camera pair's calibration.json (replay format); "
                                 "required for v4l2",
                                 kReplayFormat),
    numberKey<&C::depthWidth>("depth_width", 16, 4096, "px", "v4l2: depth mode width", kD435i),
    numberKey<&C::depthHeight>("depth_height", 16, 4096, "px", "v4l2: depth mode height", kD435i),
    numberKey<&C::colourWidth>("colour_width", 16, 8192, "px",
                               "v4l2, libcamera: colour mode width (even for yuyv)", kD435i),
    numberKey<&C::colourHeight>("colour_height", 16, 8192, "px", "v4l2, libcamera: colour mode height",
                                kD435i),
    numberKey<&C::fps>("fps", 1, 300, "Hz", "v4l2: frame rate asked of both nodes", kD435i),
    enumKey<&C::colourFormat>("colour_format", kColourFormatNames,
                              "v4l2: colour node pixel format (yuyv is converted to RGB, BT.601)",
                              "UVC colour default"),
    numberKey<&C::bufferCount>("buffer_count", 2, 16, "buffers",
                               "v4l2, libcamera: driver buffers per node (mmap ring)", kCameras),
    numberKey<&C::pairingTolerance_us>("pairing_tolerance_us", 0, 1000000, "us",
                                       "v4l2: most a depth and a colour timestamp may differ to pair; "
                                       "below half the frame period",
                                       "a quarter of a 30 fps period"),
    numberKey<&C::reconnectMin_ms>("reconnect_min_ms", 1, 60000, "ms",
                                   "v4l2: first wait before reconnecting a vanished camera", kCameras),
    numberKey<&C::reconnectMax_ms>("reconnect_max_ms", 1, 600000, "ms",
                                   "v4l2: longest wait between reconnect attempts (back-off doubles)",
                                   kCameras),
    numberKey<&C::depthUnit_mm>("depth_unit_mm", 0.001, 100.0, "mm",
                                "v4l2: millimetres per Z16 depth count", kD435i),
    stringKey<&C::libcameraId>("libcamera_id", 255, "libcamera: camera id; empty: the first camera",
                               kCameras),
};

using L = LimitsConfig;
constexpr KeySpec kLimitsKeys[] = {
    numberKey<&L::maxColourWidth>("max_colour_width", 16, 8192, "px",
                                  "widest colour frame the buffers hold", kSensors),
    numberKey<&L::maxColourHeight>("max_colour_height", 16, 8192, "px",
                                   "tallest colour frame the buffers hold", kSensors),
    numberKey<&L::maxDepthWidth>("max_depth_width", 16, 4096, "px",
                                 "widest depth frame the buffers hold", kSensors),
    numberKey<&L::maxDepthHeight>("max_depth_height", 16, 4096, "px",
                                  "tallest depth frame the buffers hold", kSensors),
    numberKey<&L::frameRing>("frame_ring", 2, 64, "frames",
                             "frames in the ring between capture and pipeline", kDesign),
    numberKey<&L::maxPoints>("max_points", 16, 4000000, "points", "3D points one stage may hold",
                             kBudget),
    numberKey<&L::maxClusters>("max_clusters", 1, 4096, "clusters", "clusters one frame may give",
                               kBudget),
    numberKey<&L::maxLines>("max_lines", 1, 1024, "lines", "picking lines per frame", kBudget),
    numberKey<&L::maxFruits>("max_fruits", 1, 4096, "fruits", "fruit poses per frame", kBudget),
    numberKey<&L::maxPngBytes>("max_png_bytes", 4096, 268435456, "bytes",
                               "replay: largest PNG file read", "1920x1080 RGB uncompressed x2.7"),
};

using R = RegistrationConfig;
constexpr KeySpec kRegistrationKeys[] = {
    numberKey<&R::minDepth_mm>("min_depth_mm", 50, 20000, "mm",
                               "nearer depth is background; must be below max_depth_mm",
                               kLitchiRange),
    numberKey<&R::maxDepth_mm>("max_depth_mm", 50, 20000, "mm", "farther depth is background",
                               kLitchiRange),
};

using P = PipelineConfig;
constexpr KeySpec kPipelineKeys[] = {
    nameKey<&P::profile>(
        "profile", "crop pipeline: litchi_branch, guava_pose, citrus_fruit, bunch_survey, ...",
        "litchi paper (first in DESIGN.md)"),
    enumKey<&P::segmenter>("segmenter", kSegmenterNames,
                           "label map source; truth takes the replay folder's labels",
                           "truth: scores a pipeline apart from segmentation"),
    pathKey<&P::modelPath>("model_path", "dnn: the ONNX model; its card NAME.card.toml beside NAME.onnx",
                           "docs/models.md (the card and its checks)"),
};

using K = LinkConfig;
constexpr KeySpec kLinkKeys[] = {
    enumKey<&K::kind>("kind", kLinkNames, "how targets reach the end-effector controller", kDesign),
    stringKey<&K::serialDevice>("serial_device", 255, "serial: the tty", "board UART 1"),
    numberKey<&K::serialBaud>("serial_baud", 1200, 4000000, "baud", "serial: line rate",
                              "common UART rate"),
    stringKey<&K::canInterface>("can_interface", 15,
                                "can: SocketCAN interface (at most 15 characters, IFNAMSIZ)",
                                "first SocketCAN interface"),
    numberKey<&K::canBaseId>("can_base_id", 0, 2047, "CAN id",
                             "can: 11-bit base identifier of pickline's messages (0x300)",
                             "free block in the robot's DBC"),
    boolKey<&K::canFd>("can_fd", "can, can_log: CAN FD, one frame per message; else classic CAN",
                       "classic CAN: every controller speaks it"),
    pathKey<&K::canLogPath>("can_log_path",
                            "can_log: candump-format file the CAN frames go to (\"-\": standard "
                            "output); required with can_log",
                            "candump -l format (can-utils)"),
    numberKey<&K::writeTimeout_ms>("write_timeout_ms", 0, 1000, "ms",
                                   "a message the link cannot take in this time is dropped and "
                                   "counted; the frame loop never waits longer",
                                   "well under a 33 ms frame"),
    numberKey<&K::heartbeat_ms>("heartbeat_ms", 0, 60000, "ms", "HEARTBEAT period; 0: none",
                                "1 Hz, a controller's usual watchdog"),
    numberKey<&K::request_timeout_ms>("request_timeout_ms", 0, 60000, "ms",
                                      "a SURVEY or CLOSE_SHOT still without its frame after this "
                                      "long is dropped with FAULT request_timeout; 0: never",
                                      "two camera frame timeouts"),
    stringKey<&K::profiles>("profiles", 255,
                            "more profiles SELECT_PROFILE may switch to, comma-separated "
                            "(\"inspect,litchi_branch\"); configured at start-up with "
                            "pipeline.profile",
                            "only pipeline.profile"),
};

using G = GpioConfig;
constexpr KeySpec kGpioKeys[] = {
    stringKey<&G::chip>("chip", 63, "GPIO chip (gpiochip0 or /dev/gpiochip0); empty: no GPIO",
                        "no GPIO unless a board says so"),
    numberKey<&G::triggerLine>("trigger_line", -1, 1023, "line", "trigger input line", kBoard),
    numberKey<&G::readyLine>("ready_line", -1, 1023, "line", "busy/ready output line", kBoard),
    numberKey<&G::faultLine>("fault_line", -1, 1023, "line", "fault output line", kBoard),
};

using O = OutputConfig;
constexpr KeySpec kOutputKeys[] = {
    pathKey<&O::targetsOut>("targets_out", "JSON lines of every frame's targets; empty: none",
                            kReplayFormat),
    pathKey<&O::profileOut>("profile_out", "per-stage timing summary (JSON); empty: none", kDesign),
    numberKey<&O::reportEvery>("report_every", 0, 1000000, "frames",
                               "console line every N frames; 0: only the summary",
                               "every frame while developing"),
};

using H = HandEyeConfig;
constexpr const char* kHandEyeCal = "hand-eye calibration of the robot; identity until calibrated";
constexpr KeySpec kHandEyeKeys[] = {
    enumKey<&H::to>("to", kHandEyeNames,
                    "frame the transform maps camera points into: base (camera fixed to the "
                    "robot base) or flange (camera on the arm); none: camera frame only",
                    "camera frame only until calibrated"),
    numberKey<&H::qw>("qw", -1, 1, "", "rotation camera -> target frame, unit quaternion w",
                      kHandEyeCal),
    numberKey<&H::qx>("qx", -1, 1, "", "quaternion x", kHandEyeCal),
    numberKey<&H::qy>("qy", -1, 1, "", "quaternion y", kHandEyeCal),
    numberKey<&H::qz>("qz", -1, 1, "", "quaternion z", kHandEyeCal),
    numberKey<&H::x_mm>("x_mm", -10000, 10000, "mm", "camera origin in the target frame, x",
                        kHandEyeCal),
    numberKey<&H::y_mm>("y_mm", -10000, 10000, "mm", "camera origin in the target frame, y",
                        kHandEyeCal),
    numberKey<&H::z_mm>("z_mm", -10000, 10000, "mm", "camera origin in the target frame, z",
                        kHandEyeCal),
};

constexpr KeySpec kTriggerKeys[] = {
    enumKey<&Config::trigger>("mode", kTriggerNames,
                              "what starts a frame: free_run, the GPIO trigger line, or a "
                              "command on the link",
                              "free_run: camera rate"),
};

constexpr SectionSpec kSections[] = {
    sectionOf<CameraConfig>("camera", "Where frames come from", kCameraKeys),
    sectionOf<LimitsConfig>("limits", "Largest sizes the fixed buffers are made for", kLimitsKeys),
    sectionOf<RegistrationConfig>("registration", "Depth-to-colour registration",
                                  kRegistrationKeys),
    sectionOf<PipelineConfig>("pipeline", "Which crop pipeline runs, on which labels",
                              kPipelineKeys),
    sectionOf<LinkConfig>("link", "Link to the end-effector controller", kLinkKeys),
    sectionOf<GpioConfig>("gpio", "Trigger, ready and fault lines (libgpiod)", kGpioKeys),
    sectionOf<OutputConfig>("output", "Files and console reports", kOutputKeys),
    sectionOf<Config>("trigger", "What starts a frame", kTriggerKeys),
    sectionOf<HandEyeConfig>("hand_eye", "Camera to robot transform for base-frame targets",
                             kHandEyeKeys),
};

}  // namespace

std::span<const SectionSpec> builtinSections() {
    return kSections;
}

std::size_t bindBuiltinSections(Config& config, std::span<SectionBinding> out) {
    static_assert(std::size(kSections) == kBuiltinSectionCount);
    const std::array<SectionBinding, kBuiltinSectionCount> all = {
        bindSection(kSections[0], config.camera),       bindSection(kSections[1], config.limits),
        bindSection(kSections[2], config.registration), bindSection(kSections[3], config.pipeline),
        bindSection(kSections[4], config.link),         bindSection(kSections[5], config.gpio),
        bindSection(kSections[6], config.output),       bindSection(kSections[7], config),
        bindSection(kSections[8], config.handEye),
    };
    if (out.size() < all.size()) {
        return 0;
    }
    for (std::size_t i = 0; i < all.size(); ++i) {
        out[i] = all[i];
    }
    return all.size();
}

std::array<const void*, kBuiltinSectionCount> builtinSectionObjects(const Config& config) {
    return {&config.camera, &config.limits, &config.registration, &config.pipeline,
            &config.link,   &config.gpio,   &config.output,       &config,
            &config.handEye};
}

}  // namespace pickline
