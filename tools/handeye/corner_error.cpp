#include "tools/handeye/corner_error.hpp"

#include <algorithm>
#include <cmath>

#include "tools/handeye/board_detection.hpp"

namespace pickline::handeye {

namespace {

// Median of the non-zero depth counts in the window, or 0 when there is none.
double medianDepth(const cv::Mat& depth, cv::Point2d p, int window) {
    const int half = window / 2;
    const int cx = static_cast<int>(std::lround(p.x));
    const int cy = static_cast<int>(std::lround(p.y));
    std::vector<std::uint16_t> samples;
    for (int y = cy - half; y <= cy + half; ++y) {
        for (int x = cx - half; x <= cx + half; ++x) {
            if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
            const std::uint16_t d = depth.at<std::uint16_t>(y, x);
            if (d != 0) samples.push_back(d);
        }
    }
    if (samples.empty()) return 0.0;
    std::sort(samples.begin(), samples.end());
    const std::size_t n = samples.size();
    if (n % 2 == 1) return samples[n / 2];
    return 0.5 * (static_cast<double>(samples[n / 2 - 1]) + static_cast<double>(samples[n / 2]));
}

}  // namespace

Expected<CheckObservation> measureCheckView(const cv::Mat& grey, const cv::Mat& depth,
                                            const CheckerBoard& board, const CameraModel& colour,
                                            int depthWindow, const std::string& what) {
    if (depth.empty() || depth.type() != CV_16UC1 || depth.size() != grey.size()) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: 16-bit depth of the colour image's size (%dx%d) needed",
                             what.c_str(), grey.cols, grey.rows);
    }
    auto corners = detectBoardCorners(grey, board, what);
    if (!corners) return std::unexpected(corners.error());
    auto pose = solveBoardPose(*corners, board, colour, what);
    if (!pose) return std::unexpected(pose.error());
    CheckObservation obs;
    obs.reprojectionRms_px = pose->reprojectionRms_px;
    for (const cv::Point2d& c : *corners) {
        const double z = medianDepth(depth, c, depthWindow) * colour.depthUnit_mm;
        obs.hasDepth.push_back(z > 0.0);
        obs.cornersColour_mm.push_back(z > 0.0 ? colour.backproject(c.x, c.y, z)
                                               : Eigen::Vector3d::Zero());
    }
    return obs;
}

std::vector<BandError> cornerErrorByBand(std::span<const CheckObservation> views, int cornerCount,
                                         const RigidTransform& flangeFromIr,
                                         const RigidTransform& irFromColour) {
    std::vector<double> bands;
    for (const CheckObservation& v : views) {
        if (std::find(bands.begin(), bands.end(), v.band_mm) == bands.end())
            bands.push_back(v.band_mm);
    }
    const RigidTransform flangeFromColour = flangeFromIr.compose(irFromColour);  // eq. 5
    const std::size_t corners = static_cast<std::size_t>(cornerCount);
    std::vector<BandError> out;
    for (double band : bands) {
        BandError e;
        e.band_mm = band;
        std::vector<std::vector<Eigen::Vector3d>> samples(corners);
        for (const CheckObservation& v : views) {
            if (v.band_mm != band) continue;
            ++e.views;
            e.reprojectionRms_px += v.reprojectionRms_px;
            const RigidTransform baseFromColour = v.baseFromFlange.compose(flangeFromColour);
            for (std::size_t j = 0; j < corners && j < v.cornersColour_mm.size(); ++j) {
                if (v.hasDepth[j])
                    samples[j].push_back(baseFromColour.apply(v.cornersColour_mm[j]));  // eq. 6
            }
        }
        e.reprojectionRms_px /= std::max(1, e.views);
        std::vector<double> d;
        for (const auto& s : samples) {
            if (s.size() < 2) continue;
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (const Eigen::Vector3d& p : s) mean += p;
            mean /= static_cast<double>(s.size());
            double sum = 0.0;
            for (const Eigen::Vector3d& p : s) sum += (p - mean).norm();
            d.push_back(sum / static_cast<double>(s.size()));  // eq. 7
        }
        e.corners = static_cast<int>(d.size());
        if (!d.empty()) {
            double sum = 0.0;
            for (double x : d) {
                sum += x;
                e.max_mm = std::max(e.max_mm, x);
            }
            e.mean_mm = sum / static_cast<double>(d.size());
            double var = 0.0;
            for (double x : d) var += (x - e.mean_mm) * (x - e.mean_mm);
            e.std_mm = std::sqrt(var / static_cast<double>(d.size()));
        }
        out.push_back(e);
    }
    return out;
}

const PaperBand* paperBand(double band_mm) noexcept {
    for (const PaperBand& b : kPaperTable1) {
        if (b.band_mm == band_mm) return &b;
    }
    return nullptr;
}

}  // namespace pickline::handeye
