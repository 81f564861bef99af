#include "tools/overlay/overlay_drawing.hpp"

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace pickline {
namespace {

constexpr int kSegmentSamples = 32;  // a straight 3D segment bends under lens distortion
constexpr double kDefaultArrow_mm = 40.0;

cv::Scalar scalar(Rgb8 c) { return cv::Scalar(c.r, c.g, c.b); }  // the Mat holds RGB bytes

cv::Point pixelPoint(const Eigen::Vector2d& p) { return {cvRound(p.x()), cvRound(p.y())}; }

class Painter {
public:
    Painter(cv::Mat& mat, const ColourProjector& projector, const OverlayStyle& style)
        : mat_(mat), projector_(projector), style_(style) {}

    void segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Rgb8 c, int thickness) {
        std::vector<cv::Point> run;
        for (int i = 0; i <= kSegmentSamples; ++i) {
            const double t = static_cast<double>(i) / kSegmentSamples;
            Eigen::Vector2d px;
            if (projector_.project(a + t * (b - a), px)) {
                run.push_back(pixelPoint(px));
                continue;
            }
            flush(run, c, thickness);
        }
        flush(run, c, thickness);
    }

    void dot(const Eigen::Vector3d& p, Rgb8 c, int radius_px) {
        Eigen::Vector2d px;
        if (projector_.project(p, px)) cv::circle(mat_, pixelPoint(px), radius_px, scalar(c), cv::FILLED);
    }

    void marker(const Eigen::Vector3d& p, Rgb8 c, int type, int thickness) {
        Eigen::Vector2d px;
        if (projector_.project(p, px)) cv::drawMarker(mat_, pixelPoint(px), scalar(c), type, 14, thickness);
    }

    void sphere(const Eigen::Vector3d& centre, double radius_mm, Rgb8 c, int thickness) {
        Eigen::Vector2d px;
        if (!projector_.project(centre, px)) return;
        const int r = cvRound(projector_.radius_px(centre, radius_mm));
        cv::circle(mat_, pixelPoint(px), r > 1 ? r : 1, scalar(c), thickness, cv::LINE_8);
        cv::circle(mat_, pixelPoint(px), 2, scalar(c), cv::FILLED);
    }

    void arrow(const Eigen::Vector3d& from, const Eigen::Vector3d& direction, double length_mm,
               Rgb8 c, int thickness) {
        Eigen::Vector2d a, b;
        const Eigen::Vector3d to = from + direction.normalized() * length_mm;
        if (projector_.project(from, a) && projector_.project(to, b)) {
            cv::arrowedLine(mat_, pixelPoint(a), pixelPoint(b), scalar(c), thickness, cv::LINE_8, 0, 0.25);
        }
    }

    void box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Rgb8 c, int thickness) {
        std::array<Eigen::Vector3d, 8> corner;
        for (int i = 0; i < 8; ++i) {
            corner[static_cast<std::size_t>(i)] = {(i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                                                   (i & 4) ? hi.z() : lo.z()};
        }
        for (int i = 0; i < 8; ++i) {
            for (int bit = 1; bit < 8; bit <<= 1) {
                if ((i & bit) == 0) {
                    segment(corner[static_cast<std::size_t>(i)],
                            corner[static_cast<std::size_t>(i | bit)], c, thickness);
                }
            }
        }
    }

    void label(const Eigen::Vector3d& p, long long id, Rgb8 c) {
        Eigen::Vector2d px;
        if (!projector_.project(p, px)) return;
        cv::putText(mat_, std::to_string(id), pixelPoint(px) + cv::Point(4, -4),
                    cv::FONT_HERSHEY_SIMPLEX, 0.45, scalar(c), 1, cv::LINE_8);
    }

    double arrowLength(std::optional<double> radius_mm) const {
        if (style_.poseArrowLength_mm > 0.0) return style_.poseArrowLength_mm;
        return radius_mm && *radius_mm > 0.0 ? 2.0 * *radius_mm : kDefaultArrow_mm;
    }

private:
    void flush(std::vector<cv::Point>& run, Rgb8 c, int thickness) {
        if (run.size() >= 2) cv::polylines(mat_, run, false, scalar(c), thickness, cv::LINE_8);
        run.clear();
    }

    cv::Mat& mat_;
    const ColourProjector& projector_;
    const OverlayStyle& style_;
};

void drawTruth(Painter& paint, const TruthFrame& t, int thick) {
    const Rgb8 c = kTruthColour;
    for (const TruthBunch& b : t.bunches) paint.box(b.boxMin_mm, b.boxMax_mm, c, 1);
    for (const TruthBranch& b : t.branches) {
        if (!b.fruitBearing) continue;  // the firmware removes fruitless twigs; so does the figure
        const int w = b.visible_px > 0 ? thick : 1;
        paint.segment(b.p0_mm, b.p1_mm, c, w);
        paint.dot(b.p0_mm, c, w + 2);
        paint.dot(b.p1_mm, c, w + 2);
        if (b.pickingPoint_mm) paint.marker(*b.pickingPoint_mm, c, cv::MARKER_CROSS, w);
        paint.label(b.p0_mm, static_cast<long long>(b.id), c);
    }
    for (const TruthFruit& f : t.fruits) {
        const int w = f.visible_px > 0 ? thick : 1;
        paint.sphere(f.centre_mm, f.radius_mm, c, w);
        if (f.pose) paint.arrow(f.centre_mm, *f.pose, paint.arrowLength(f.radius_mm), c, w);
    }
    for (const TruthStemBifurcation& s : t.stemBifurcations) {
        paint.marker(s.centre_mm, c, cv::MARKER_DIAMOND, thick);
    }
}

void drawPredicted(Painter& paint, const TargetsFrame& p, int thick) {
    const Rgb8 c = kPredictedColour;
    for (const PredictedBunch& b : p.bunches) paint.box(b.boxMin_mm, b.boxMax_mm, c, 1);
    for (const PredictedLine& l : p.lines) {
        paint.segment(l.p0_mm, l.p1_mm, c, thick);
        paint.dot(l.p0_mm, c, thick + 2);
        paint.dot(l.p1_mm, c, thick + 2);
        if (l.pickingPoint_mm) paint.marker(*l.pickingPoint_mm, c, cv::MARKER_TILTED_CROSS, thick);
        paint.label(l.p1_mm, static_cast<long long>(l.id), c);
    }
    for (const PredictedFruit& f : p.fruits) {
        if (f.radius_mm && *f.radius_mm > 0.0) {
            paint.sphere(f.centre_mm, *f.radius_mm, c, thick);
        } else {
            paint.dot(f.centre_mm, c, thick + 2);
        }
        if (f.pose) paint.arrow(f.centre_mm, *f.pose, paint.arrowLength(f.radius_mm), c, thick);
    }
}

void drawLegend(cv::Mat& mat, const OverlayStyle& style) {
    const int k = mat.cols >= 1600 ? 2 : 1;  // readable on a full-HD frame too
    const double font = 0.45 * k;
    const cv::Rect panel(4 * k, 4 * k, 150 * k, (style.frame >= 0 ? 62 : 44) * k);
    cv::rectangle(mat, panel & cv::Rect(0, 0, mat.cols, mat.rows), cv::Scalar(0, 0, 0), cv::FILLED);
    const auto entry = [&](int row, Rgb8 c, const char* text) {
        const int y = (18 + 18 * row) * k;
        cv::line(mat, {10 * k, y - 4 * k}, {34 * k, y - 4 * k}, scalar(c), 2 * k, cv::LINE_8);
        cv::putText(mat, text, {40 * k, y}, cv::FONT_HERSHEY_SIMPLEX, font, scalar(c), k, cv::LINE_8);
    };
    entry(0, kTruthColour, "truth");
    entry(1, kPredictedColour, "predicted");
    if (style.frame >= 0) {
        cv::putText(mat, "frame " + std::to_string(style.frame), {10 * k, 54 * k},
                    cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255), k, cv::LINE_8);
    }
}

}  // namespace

bool ColourProjector::project(const Eigen::Vector3d& p_depth_mm, Eigen::Vector2d& pixel) const {
    return calibration_.colour.project(calibration_.colourFromDepth.apply(p_depth_mm), pixel);
}

double ColourProjector::radius_px(const Eigen::Vector3d& centre_depth_mm, double radius_mm) const {
    const double z = calibration_.colourFromDepth.apply(centre_depth_mm).z();
    return z > 0.0 ? calibration_.colour.intrinsics.fx * radius_mm / z : 0.0;
}

Status drawOverlay(ColourView image, const Calibration& calibration, const TruthFrame* truth,
                   const TargetsFrame* predicted, const OverlayStyle& style) {
    if (image.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "overlay: empty colour image");
    }
    try {
        cv::Mat mat(image.height(), image.width(), CV_8UC3, image.data(), image.strideBytes());
        const ColourProjector projector(calibration);
        Painter paint(mat, projector, style);
        const int thick = style.thickness_px > 0 ? style.thickness_px : 1;
        if (truth != nullptr) drawTruth(paint, *truth, thick);
        if (predicted != nullptr) drawPredicted(paint, *predicted, thick);
        if (style.legend) drawLegend(mat, style);
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "overlay: OpenCV: %s", e.what());
    }
    return {};
}

}  // namespace pickline
