// Fuzz target: the whole per-frame path of the firmware on arbitrary depth and label images of
// the configured sizes — a profile's process() (litchi_branch in both geometries, and inspect),
// then the targets line and the wire messages, as the frame loop does for every frame.
//
// Input: [setup][mode][payload...]. setup picks the profile, geometry and a few settings; mode 0
// fills the depth image (u16, little-endian) and then the label map (any byte) straight from
// the payload, zero past its end; mode 1 draws the payload's 8-byte strokes [label, x0, y0, x1,
// y1, width, depth_hi, depth_lo] (coordinates in 1/256 of the image) into both images, so that
// short inputs reach the skeleton, clustering and line stages.
// Small cameras (Kinect V2 geometry at 1/8 scale) keep each run fast. Properties: a frame either
// fails with a message or gives finite lines within capacity; the line and messages encode.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/labels.hpp"
#include "drivers/camera/calibration.hpp"
#include "drivers/camera/rgbd_frame.hpp"
#include "firmware/app/frame_targets.hpp"
#include "firmware/app/profile_registry.hpp"
#include "firmware/app/profile_settings.hpp"
#include "firmware/app/stage_timer.hpp"
#include "firmware/app/targets_json.hpp"
#include "firmware/app/text_buffer.hpp"
#include "firmware/config/config.hpp"
#include "firmware/protocol/pickline_protocol.h"
#include "firmware/protocol/target_encoding.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using namespace pickline;

constexpr int kSetups = 9;  // 8 litchi_branch variants and inspect

CameraModel camera(int w, int h, double f, double cx, double cy) {
    CameraModel m;
    m.intrinsics = {w, h, f, f, cx, cy, {0, 0, 0, 0, 0}};
    return m;
}

struct Setup {
    Config config;
    Calibration calibration;
    ProfileSettings settings;
    std::unique_ptr<Profile> profile;
    std::unique_ptr<Arena> arena;
    FrameTargets targets;
    std::vector<char> line = std::vector<char>(64 * 1024);
};

// setup 0-7: litchi_branch; bit 0 geometry (colour grid / depth aligned), bit 1 core rule,
// bit 2 pruning order and thick-branch removal. 8: inspect.
std::unique_ptr<Setup> makeSetup(int index) {
    auto s = std::make_unique<Setup>();
    const bool inspect = index == kSetups - 1;
    const bool aligned = (index & 1) != 0;
    // Kinect V2 at 1/8: depth 64x53, colour 240x135 (the colour-grid scale 2 needs even sizes,
    // so 240x136); depth-aligned runs with the colour camera equal to the depth camera.
    s->calibration.depth = camera(64, 53, 365.0 / 8, 32.0, 26.5);
    s->calibration.colour = aligned ? s->calibration.depth : camera(240, 136, 1060.0 / 8, 120.0, 68.0);
    s->calibration.colourFromDepth = RigidTransform::identity();
    if (!aligned) s->calibration.colourFromDepth.translation_mm = Eigen::Vector3d(52.0, 0.0, 0.0);
    LitchiBranchSettings& lb = s->settings.litchiBranch;
    lb.geometry = aligned ? pipelines::LitchiBranchGeometry::kDepthAligned
                          : pipelines::LitchiBranchGeometry::kColourGrid;
    if ((index & 2) != 0) lb.coreRule = clustering::CoreRule::kAtLeast;
    if ((index & 4) != 0) {
        lb.pruningOrder = skeleton::PruningScanOrder::kRowMajor;
        lb.removeThickBranches = false;
    }
    lb.maxSkeletonPoints = 1024;
    s->config.limits.maxLines = 8;
    const ProfileEntry* entry = findProfile(inspect ? "inspect" : "litchi_branch");
    if (entry == nullptr) fuzz::fail("pipeline: profile missing");
    s->profile = entry->make(s->settings);
    Arena sizing = Arena::sizing();
    if (!s->profile->configure(s->config, s->calibration, sizing)) fuzz::fail("pipeline: sizing failed");
    auto arena = Arena::create(sizing.used() + 3 * 4096);
    if (!arena) fuzz::fail("pipeline: no arena");
    s->arena = std::make_unique<Arena>(std::move(*arena));
    auto configured = s->profile->configure(s->config, s->calibration, *s->arena);
    if (!configured) fuzz::fail(configured.error().message());
    if (!s->targets.lines.configure(8, *s->arena, "targets.lines") ||
        !s->targets.fruits.configure(8, *s->arena, "targets.fruits") ||
        !s->targets.bunches.configure(8, *s->arena, "targets.bunches")) {
        fuzz::fail("pipeline: targets do not fit");
    }
    return s;
}

Setup& setup(int index) {
    static std::unique_ptr<Setup> setups[kSetups];
    if (!setups[index]) setups[index] = makeSetup(index);
    return *setups[index];
}

void stroke(fuzz::Bytes& in, std::vector<std::uint16_t>& depth, int dw, int dh,
            std::vector<std::uint8_t>& labels, int cw, int ch) {
    const std::uint8_t label = static_cast<std::uint8_t>(in.u8() % (kLabelCount + 1));
    const double x0 = in.u8() / 256.0, y0 = in.u8() / 256.0, x1 = in.u8() / 256.0, y1 = in.u8() / 256.0;
    const double width = 1.0 + in.u8() % 16;
    const int hi = in.u8();
    const auto z = static_cast<std::uint16_t>(((hi << 8) | in.u8()) % 2048);
    const int steps = 200;
    for (int i = 0; i <= steps; ++i) {
        const double a = i / static_cast<double>(steps);
        const double u = x0 + a * (x1 - x0), v = y0 + a * (y1 - y0);
        const double half = width / 2.0;
        for (int img = 0; img < 2; ++img) {
            const int w = img == 0 ? cw : dw, h = img == 0 ? ch : dh;
            const double scale = img == 0 ? 1.0 : static_cast<double>(dw) / cw;
            const int r = static_cast<int>(std::ceil(half * scale));
            const int cx = static_cast<int>(u * w), cy = static_cast<int>(v * h);
            for (int dy = -r; dy <= r; ++dy) {
                for (int dx = -r; dx <= r; ++dx) {
                    const int x = cx + dx, y = cy + dy;
                    if (x < 0 || y < 0 || x >= w || y >= h) continue;
                    const auto at = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                                    static_cast<std::size_t>(x);
                    if (img == 0) labels[at] = label;
                    else depth[at] = z;
                }
            }
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Bytes in(data, size);
    Setup& s = setup(in.u8() % kSetups);
    const int mode = in.u8() % 2;
    const int dw = s.calibration.depth.intrinsics.width, dh = s.calibration.depth.intrinsics.height;
    const int cw = s.calibration.colour.intrinsics.width, ch = s.calibration.colour.intrinsics.height;
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(dw * dh), 0);
    std::vector<std::uint8_t> labels(static_cast<std::size_t>(cw * ch), kLabelBackground);
    std::vector<Rgb8> colour(static_cast<std::size_t>(cw * ch));
    if (mode == 0) {
        for (auto& d : depth) d = in.u16();
        for (auto& l : labels) l = in.u8();
    } else {
        while (in.remaining() >= 8) stroke(in, depth, dw, dh, labels, cw, ch);
    }
    RgbdFrame frame;
    frame.frameId = 7;
    frame.status = FrameStatus::kOk;
    frame.colour = ColourView::packed(colour.data(), cw, ch);
    frame.depth = DepthView::packed(depth.data(), dw, dh);
    s.targets.clear();
    StageTimer timer;
    const ConstLabelView labelView = ConstLabelView::packed(labels.data(), cw, ch);
    auto status = s.profile->process(frame, labelView, s.targets, timer);
    if (!status) {
        PICKLINE_FUZZ_CHECK(status.error().message()[0] != '\0');
        s.targets.clear();
    }
    PICKLINE_FUZZ_CHECK(s.targets.lines.size() <= s.targets.lines.capacity());
    for (std::size_t i = 0; i < s.targets.lines.size(); ++i) {
        const PickingLine& l = s.targets.lines[i];
        PICKLINE_FUZZ_CHECK(l.p0_mm.allFinite() && l.p1_mm.allFinite() && l.pickingPoint_mm.allFinite() &&
                            l.direction.allFinite() && std::isfinite(l.confidence));
        const pl_message m = encodeLine(l, 7, static_cast<std::uint8_t>(i), nullptr);
        std::uint8_t wire[PL_SERIAL_MAX_FRAME];
        PICKLINE_FUZZ_CHECK(pl_serial_encode(&m, 0, wire, sizeof wire) > 0);
    }
    TextBuffer text(s.line.data(), s.line.size());
    TargetsLine t;
    t.frameId = frame.frameId;
    t.profile = s.profile->name();
    t.error = status ? nullptr : status.error().message();
    t.targets = &s.targets;
    t.outputs = s.profile->outputs();
    t.stages = &timer;
    PICKLINE_FUZZ_CHECK(formatTargetsLine(text, t));
    return 0;
}
