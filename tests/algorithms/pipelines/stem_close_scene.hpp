// Synthetic close-view frames for the stem_close tests: a label map drawn in the colour image
// (bunch 4, bifurcate stem 5) and a depth image that sees the drawn objects on one plane facing the
// camera at `objectZ_mm` (colour camera frame) and, optionally, a wall behind them.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/labels.hpp"
#include "algorithms/core/rigid_transform.hpp"

namespace pickline::test {

struct CloseScene {
    int colourWidth, colourHeight, depthWidth, depthHeight;
    CameraModel colour;
    CameraModel depth;
    RigidTransform colourFromDepth;
    std::vector<std::uint8_t> labels;
    std::vector<std::uint16_t> depthImage;

    // A camera pair: colour w x h with focal f, depth dw x dh with focal df (default: half the
    // colour's size and focal), 25 mm to the left of the colour camera.
    static CloseScene make(int w, int h, double f, int dw = 0, int dh = 0, double df = 0.0) {
        if (dw == 0) {
            dw = w / 2;
            dh = h / 2;
            df = f / 2;
        }
        CloseScene s{w, h, dw, dh, {}, {}, {}, {}, {}};
        s.colour.intrinsics = {w, h, f, f, 0.5 * (w - 1), 0.5 * (h - 1), {0, 0, 0, 0, 0}};
        s.depth.intrinsics = {dw, dh, df, df, 0.5 * (dw - 1), 0.5 * (dh - 1), {0, 0, 0, 0, 0}};
        s.colourFromDepth.translation_mm = {-25.0, 0.0, 0.0};
        s.labels.assign(static_cast<std::size_t>(w * h), kLabelBackground);
        s.depthImage.assign(static_cast<std::size_t>(s.depthWidth * s.depthHeight), 0);
        return s;
    }

    void fill(int x0, int y0, int x1, int y1, std::uint8_t label) {  // inclusive box
        for (int y = std::max(0, y0); y <= std::min(colourHeight - 1, y1); ++y) {
            for (int x = std::max(0, x0); x <= std::min(colourWidth - 1, x1); ++x) {
                labels[static_cast<std::size_t>(y * colourWidth + x)] = label;
            }
        }
    }
    void disc(double cx, double cy, double r, std::uint8_t label) {
        for (int y = 0; y < colourHeight; ++y) {
            for (int x = 0; x < colourWidth; ++x) {
                if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) {
                    labels[static_cast<std::size_t>(y * colourWidth + x)] = label;
                }
            }
        }
    }

    // One bunch: a stem `stemWidth` px wide from row top to the fork, the fork a box of 2 half
    // widths around (cx, forkY), fruits as a disc below it joined by a neck.
    void bunch(int cx, int top, int forkY, int stemWidth, int forkHalf, int fruitRadius) {
        fill(cx - stemWidth / 2, top, cx + (stemWidth - 1) / 2, forkY - forkHalf - 1, kLabelBunch);
        fill(cx - forkHalf, forkY - forkHalf, cx + forkHalf, forkY + forkHalf,
             kLabelStemBifurcation);
        fill(cx - forkHalf, forkY + forkHalf + 1, cx + forkHalf, forkY + forkHalf + 12,
             kLabelBunch);
        disc(cx, forkY + forkHalf + 12 + fruitRadius, fruitRadius, kLabelBunch);
    }

    // Depth: each depth pixel sees the object plane where its point there lands on a drawn pixel
    // of the colour image, else the wall (0: no depth).
    void render(double objectZ_mm, std::uint16_t wall_mm) {
        const RigidTransform depthFromColour = colourFromDepth.inverse();
        for (int v = 0; v < depthHeight; ++v) {
            for (int u = 0; u < depthWidth; ++u) {
                // The depth ray meets the plane z_colour = objectZ.
                const Eigen::Vector3d ray = depth.backproject(u, v, 1.0);
                const Eigen::Vector3d origin = colourFromDepth.apply(Eigen::Vector3d::Zero());
                const Eigen::Vector3d dir = colourFromDepth.rotate(ray);
                const double t = (objectZ_mm - origin.z()) / dir.z();
                const Eigen::Vector3d pc = origin + t * dir;
                Eigen::Vector2d px;
                std::uint16_t d = wall_mm;
                if (colour.project(pc, px)) {
                    const int x = static_cast<int>(std::lround(px.x()));
                    const int y = static_cast<int>(std::lround(px.y()));
                    if (x >= 0 && y >= 0 && x < colourWidth && y < colourHeight &&
                        labels[static_cast<std::size_t>(y * colourWidth + x)] != kLabelBackground) {
                        d = static_cast<std::uint16_t>(std::lround(depthFromColour.apply(pc).z()));
                    }
                }
                depthImage[static_cast<std::size_t>(v * depthWidth + u)] = d;
            }
        }
    }

    ConstLabelView labelView() const {
        return ConstLabelView::packed(labels.data(), colourWidth, colourHeight);
    }
    ConstDepthView depthView() const {
        return ConstDepthView::packed(depthImage.data(), depthWidth, depthHeight);
    }
    // A colour pixel at the object depth, in the depth camera frame.
    Eigen::Vector3d pointAt(double x_px, double y_px, double z_mm) const {
        return colourFromDepth.inverse().apply(colour.backproject(x_px, y_px, z_mm));
    }
};

}  // namespace pickline::test
