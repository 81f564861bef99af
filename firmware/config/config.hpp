// The firmware's configuration: one TOML file, read once at start-up. Every field has a default
// (the papers' parameters where they apply) and a validated range; parsing reports the key and
// line of anything missing, mistyped, out of range or unknown. Strings are fine here: this is
// start-up code, never on the per-frame path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "algorithms/core/error.hpp"

namespace pickline {

enum class CameraSourceKind : std::uint8_t { kReplay, kV4l2, kLibcamera };
enum class ColourFormatKind : std::uint8_t { kYuyv, kRgb3 };  // v4l2 colour node pixel format
enum class SegmenterKind : std::uint8_t { kTruth, kDnn, kGmm };
enum class LinkKind : std::uint8_t { kNone, kSerial, kCan, kCanLog };
enum class HandEyeKind : std::uint8_t { kNone, kBase, kFlange };
enum class TriggerKind : std::uint8_t { kFreeRun, kGpio, kCommand };

struct CameraConfig {
    CameraSourceKind source = CameraSourceKind::kReplay;
    std::string replayDir;          // replay: the folder (REPLAY-FORMAT.md)
    bool paced = false;             // replay: real-time pacing by t_us, else as fast as possible
    bool loop = false;              // replay: start again after the last frame
    int replayCache_mib = 64;       // replay with loop: decoded frames kept, at most this many MiB
    std::string depthDevice = "/dev/video0";   // v4l2
    std::string colourDevice = "/dev/video2";  // v4l2
    int frameTimeout_ms = 1000;     // capture: a frame later than this is a timeout
    // Live cameras (docs/cameras.md). Defaults: RealSense D435i, depth 848x480 (its best depth
    // mode), colour 1280x720 YUYV, 30 fps.
    std::string calibrationFile;    // v4l2, libcamera: calibration.json (REPLAY-FORMAT.md)
    int depthWidth = 848;           // v4l2
    int depthHeight = 480;
    int colourWidth = 1280;         // v4l2, libcamera
    int colourHeight = 720;
    int fps = 30;                   // v4l2
    ColourFormatKind colourFormat = ColourFormatKind::kYuyv;  // v4l2
    int bufferCount = 4;            // v4l2, libcamera: driver buffers per node
    int pairingTolerance_us = 8000; // v4l2: depth and colour timestamps at most this far apart
    int reconnectMin_ms = 100;      // v4l2: first wait after the camera vanished, doubling to max
    int reconnectMax_ms = 5000;
    double depthUnit_mm = 1.0;      // v4l2: millimetres per Z16 count (D435i default depth units)
    std::string libcameraId;        // libcamera: camera id; empty: the first camera
};

struct LimitsConfig {
    int maxColourWidth = 1920;      // largest frames the buffers are sized for
    int maxColourHeight = 1080;
    int maxDepthWidth = 1280;
    int maxDepthHeight = 720;
    int frameRing = 4;              // frames between capture and pipeline
    int maxPoints = 50000;          // 3D points one stage may hold
    int maxClusters = 64;
    int maxLines = 32;              // picking lines per frame
    int maxFruits = 256;            // fruit poses per frame
    std::size_t maxPngBytes = 16u << 20;  // replay: largest PNG file
};

struct RegistrationConfig {
    // Working range of the litchi paper (Section II-B-1): outside it is background.
    double minDepth_mm = 550.0;
    double maxDepth_mm = 1200.0;
};

struct PipelineConfig {
    std::string profile = "litchi_branch";  // litchi_branch, guava_pose, citrus_fruit, bunch_survey, ...
    SegmenterKind segmenter = SegmenterKind::kTruth;
    std::string modelPath;          // dnn: the ONNX model; its card is beside it
};

struct LinkConfig {
    LinkKind kind = LinkKind::kNone;
    std::string serialDevice = "/dev/ttyS1";
    int serialBaud = 115200;
    std::string canInterface = "can0";
    std::uint32_t canBaseId = 0x300;  // 11-bit base identifier of pickline's messages
    bool canFd = false;               // can, can_log: one CAN FD frame per message
    std::string canLogPath;           // can_log: candump-format file ("-": standard output)
    int writeTimeout_ms = 5;          // a message the link cannot take in this time is dropped (counted)
    int heartbeat_ms = 1000;          // HEARTBEAT period; 0: none
    int request_timeout_ms = 2000;    // a SURVEY or CLOSE_SHOT without a frame this long: REQUEST_TIMEOUT
    std::string profiles;             // more profiles SELECT_PROFILE may switch to ("a,b"), besides pipeline.profile
};

// The hand-eye transform: targets go to the controller in the camera frame and, when set, also
// in the frame this maps into (PL_REF_BASE): p_to = R(q) * p_camera + t.
struct HandEyeConfig {
    HandEyeKind to = HandEyeKind::kNone;  // none, base (camera fixed to the robot base), flange (on the arm)
    double qw = 1.0;                      // rotation camera -> target frame, unit quaternion
    double qx = 0.0;
    double qy = 0.0;
    double qz = 0.0;
    double x_mm = 0.0;                    // translation: the camera origin in the target frame
    double y_mm = 0.0;
    double z_mm = 0.0;
};

struct GpioConfig {
    std::string chip;               // empty: no GPIO
    int triggerLine = -1;           // -1: not wired
    int readyLine = -1;
    int faultLine = -1;
};

struct OutputConfig {
    std::string targetsOut;         // JSON lines per frame (REPLAY-FORMAT.md), empty: none
    std::string profileOut;         // per-stage timing summary (JSON), empty: none
    int reportEvery = 1;            // console line every N frames; 0: only the summary
};

// Where one key's value came from: "pickline.toml:12" for a line of the file, the flag ("--replay")
// for a command-line override. Keys left at their default have no entry.
struct ConfigOrigin {
    std::string key;                // "camera.replay_dir"; a section alone ("camera") for its header
    std::string where;
};

struct Config {
    CameraConfig camera;
    LimitsConfig limits;
    RegistrationConfig registration;
    PipelineConfig pipeline;
    LinkConfig link;
    GpioConfig gpio;
    OutputConfig output;
    HandEyeConfig handEye;
    TriggerKind trigger = TriggerKind::kFreeRun;
    std::string sourceName;         // the file it came from, for messages
    std::vector<ConfigOrigin> origins;  // file line or flag of every key that was set
};

struct SectionBinding;  // config_schema.hpp: a caller's params struct bound to a [section]

struct ParseOptions {
    // Relative path keys (replay_dir, model_path, targets_out, profile_out) resolve against this
    // folder; empty keeps them as written. loadConfig passes the file's own folder.
    std::string_view baseDir;
    // Further sections (a crop pipeline's params), filled in place; the caller owns the objects.
    // On failure their contents are unspecified.
    std::span<const SectionBinding> sections;
};

// Parses TOML text. `sourceName` prefixes every message ("pickline.toml:12: ..."). Checks every key
// on its own (type, unit, range, allowed names, unknown keys and sections); checks between keys are
// left to validateConfig so that command-line overrides can be applied first.
Expected<Config> parseConfig(std::string_view text, const char* sourceName);
Expected<Config> parseConfig(std::string_view text, const char* sourceName,
                             const ParseOptions& options);
// Reads and parses a file; unreadable, empty or binary files are errors too. Relative path keys
// resolve against the file's folder.
Expected<Config> loadConfig(const char* path);
Expected<Config> loadConfig(const char* path, std::span<const SectionBinding> sections);

// Sets one key from command-line text ("camera.replay_dir", "scenes/x", "--replay") with the same
// checks as the file, and records the flag as its origin. Paths are taken as given (relative to the
// working directory). Built-in sections only.
Status applyOverride(Config& config, std::string_view dottedKey, std::string_view text,
                     const char* flag);

// The checks between keys (docs/configuration.md, "Checks between keys"): e.g. camera.replay_dir
// is required when camera.source = "replay". Call after applying command-line overrides and before
// start-up; a configuration that fails it must not run.
Status validateConfig(const Config& config);

// The effective configuration, one `section.key = value` line per key, built-in sections first,
// then `sections` in order (for `pickline --config FILE --check`). Start-up only.
std::string describeConfig(const Config& config);
std::string describeConfig(const Config& config, std::span<const SectionBinding> sections);

// Where a key's value came from ("pickline.toml:12", "--replay"), or nullptr when it kept its
// default.
const char* originOf(const Config& config, std::string_view dottedKey);

}  // namespace pickline
