#include "tools/handeye/checker_board.hpp"

#include <algorithm>
#include <cmath>

#include "tools/scenegen/depth_faults.hpp"

namespace pickline::handeye {

bool CheckerBoard::contains(double x_mm, double y_mm) const noexcept {
    const double lo = -(1.0 + margin_squares) * square_mm;
    const double hiX = (static_cast<double>(cols) + margin_squares) * square_mm;
    const double hiY = (static_cast<double>(rows) + margin_squares) * square_mm;
    return x_mm >= lo && x_mm < hiX && y_mm >= lo && y_mm < hiY;
}

bool CheckerBoard::isBlack(double x_mm, double y_mm) const noexcept {
    const double a = std::floor(x_mm / square_mm) + 1.0;
    const double b = std::floor(y_mm / square_mm) + 1.0;
    if (a < 0.0 || b < 0.0 || a > static_cast<double>(cols) || b > static_cast<double>(rows)) {
        return false;  // the white margin
    }
    return std::fmod(a + b, 2.0) == 0.0;
}

std::vector<Eigen::Vector3d> CheckerBoard::outline() const {
    const double lo = -(1.0 + margin_squares) * square_mm;
    const double hiX = (static_cast<double>(cols) + margin_squares) * square_mm;
    const double hiY = (static_cast<double>(rows) + margin_squares) * square_mm;
    return {{lo, lo, 0.0}, {hiX, lo, 0.0}, {hiX, hiY, 0.0}, {lo, hiY, 0.0}};
}

Status CheckerBoard::validate() const noexcept {
    if (cols < 2 || rows < 2 || cols > 40 || rows > 40 || cols * rows < 6) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "board of %d x %d inner corners: 2 to 40 each way, at least 6 corners",
                             cols, rows);
    }
    if ((cols + rows) % 2 == 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "board of %d x %d inner corners: one count must be odd and the other "
                             "even, or the board looks the same turned half way round",
                             cols, rows);
    }
    if (!(square_mm >= 1.0 && square_mm <= 500.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "board square %g mm: 1 to 500 mm", square_mm);
    }
    if (!(margin_squares >= 0.5 && margin_squares <= 10.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "board margin %g squares: 0.5 to 10",
                             margin_squares);
    }
    return {};
}

namespace {

// Where the ray through pixel (u, v) meets the board plane: board-frame point and camera z.
struct PlaneHit {
    bool hit = false;
    Eigen::Vector3d onBoard_mm;
    double z_mm = 0.0;
};

class BoardCaster {
public:
    BoardCaster(const CameraModel& camera, const RigidTransform& cameraFromBoard)
        : camera_(camera),
          boardFromCamera_(cameraFromBoard.inverse()),
          normal_(cameraFromBoard.rotation.col(2)),
          origin_(cameraFromBoard.translation_mm) {}

    PlaneHit cast(double u, double v) const noexcept {
        PlaneHit h;
        const Eigen::Vector3d ray = camera_.backproject(u, v, 1.0);
        const double denom = normal_.dot(ray);
        if (std::abs(denom) < 1e-12) return h;
        const double lambda = normal_.dot(origin_) / denom;
        if (lambda <= 0.0) return h;
        h.hit = true;
        h.z_mm = lambda;  // the ray has unit z
        h.onBoard_mm = boardFromCamera_.apply(lambda * ray);
        return h;
    }

private:
    const CameraModel& camera_;
    RigidTransform boardFromCamera_;
    Eigen::Vector3d normal_;
    Eigen::Vector3d origin_;
};

std::uint8_t toGrey(double value) noexcept {
    return static_cast<std::uint8_t>(std::clamp(std::nearbyint(value), 0.0, 255.0));
}

}  // namespace

std::vector<std::uint8_t> renderBoard(const CheckerBoard& board, const CameraModel& camera,
                                      const RigidTransform& cameraFromBoard,
                                      const RenderParams& params, Random& random) {
    const int w = camera.intrinsics.width;
    const int h = camera.intrinsics.height;
    const BoardCaster caster(camera, cameraFromBoard);
    const int n = std::max(1, params.supersample);
    const double step = 1.0 / static_cast<double>(n);
    const double perSample = 1.0 / static_cast<double>(n * n);
    std::vector<std::uint8_t> image(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            double sum = 0.0;
            for (int sy = 0; sy < n; ++sy) {
                for (int sx = 0; sx < n; ++sx) {
                    // Pixel centres at integers: samples spread over [x - 0.5, x + 0.5).
                    const double u =
                        static_cast<double>(x) - 0.5 + (static_cast<double>(sx) + 0.5) * step;
                    const double v =
                        static_cast<double>(y) - 0.5 + (static_cast<double>(sy) + 0.5) * step;
                    const PlaneHit hit = caster.cast(u, v);
                    std::uint8_t level = params.background;
                    if (hit.hit && board.contains(hit.onBoard_mm.x(), hit.onBoard_mm.y())) {
                        level = board.isBlack(hit.onBoard_mm.x(), hit.onBoard_mm.y())
                                    ? params.black
                                    : params.white;
                    }
                    sum += static_cast<double>(level);
                }
            }
            const double noise =
                params.imageNoise > 0.0 ? params.imageNoise * random.normalish() : 0.0;
            image[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                  static_cast<std::size_t>(x)] = toGrey(sum * perSample + noise);
        }
    }
    return image;
}

std::vector<std::uint16_t> renderBoardDepth(const CheckerBoard& board, const CameraModel& camera,
                                            const RigidTransform& cameraFromBoard,
                                            const scenegen::FaultParams* noise, Random& random) {
    const int w = camera.intrinsics.width;
    const int h = camera.intrinsics.height;
    const BoardCaster caster(camera, cameraFromBoard);
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const PlaneHit hit = caster.cast(static_cast<double>(x), static_cast<double>(y));
            if (!hit.hit || !board.contains(hit.onBoard_mm.x(), hit.onBoard_mm.y())) continue;
            double z = hit.z_mm;
            if (noise != nullptr) {
                z += scenegen::depthNoiseSigma_mm(*noise, scenegen::Light::kOvercast, hit.z_mm) *
                     random.normalish();
            }
            depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                  static_cast<std::size_t>(x)] =
                static_cast<std::uint16_t>(std::clamp(std::nearbyint(z), 1.0, 65535.0));
        }
    }
    return depth;
}

}  // namespace pickline::handeye
