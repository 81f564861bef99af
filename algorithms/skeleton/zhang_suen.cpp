#include "algorithms/skeleton/zhang_suen.hpp"

#include <algorithm>
#include <cstring>

#include "algorithms/skeleton/neighbourhood.hpp"

namespace pickline::skeleton {

namespace {

constexpr unsigned kFirstRule = 1u;   // bit of kZhangSuenTable for sub-iteration 1
constexpr unsigned kSecondRule = 2u;  // and for sub-iteration 2
constexpr int kStampCount = 127;      // stamps live in bits 1..7 of a pixel byte

Status checkParams(const ZhangSuenParams& params) noexcept {
    if (params.maxIterations < 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "zhang-suen: maxIterations %d must be >= 0 (0 = until stable)",
                             params.maxIterations);
    }
    return {};
}

bool underLimit(const ZhangSuenParams& params, int subIterations) noexcept {
    return params.maxIterations == 0 || subIterations < 2 * params.maxIterations;
}

}  // namespace

Status ZhangSuenThinning::configure(const ZhangSuenParams& params, int maxWidth, int maxHeight,
                                    Arena& arena) noexcept {
    PICKLINE_TRY(checkParams(params));
    params_ = params;
    if (params.kernel == Kernel::kVector) return bitplane_.configure(maxWidth, maxHeight, arena);
    PICKLINE_TRY(image_.configure(maxWidth, maxHeight, arena, "zhang-suen.image"));
    auto deleted = arena.allocate<std::uint32_t>(
        static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight),
        "zhang-suen.deleted");
    if (!deleted) return std::unexpected(deleted.error());
    deleted_ = *deleted;
    return {};
}

std::uint32_t ZhangSuenThinning::fullPass(unsigned ruleBit) noexcept {
    const std::uint32_t before = deletedCount_;
    const std::ptrdiff_t stride = image_.stride();
    for (int y = 0; y < image_.height(); ++y) {
        const std::uint8_t* row = image_.row(y);
        const std::uint32_t rowIndex = image_.index(0, y);
        const int width = image_.width();
        int x = 0;
        while (x < width) {
            // Twig masks are mostly background: skip it eight bytes at a time.
            if (x + 8 <= width) {
                std::uint64_t chunk;
                std::memcpy(&chunk, row + x, sizeof chunk);
                if (chunk == 0) {
                    x += 8;
                    continue;
                }
            }
            const int end = std::min(x + 8, width);
            for (; x < end; ++x) {
                if ((row[x] & 1u) == 0) continue;
                if ((kZhangSuenTable[neighbourCode(row + x, stride)] & ruleBit) != 0) {
                    deleted_[deletedCount_++] = rowIndex + static_cast<std::uint32_t>(x);
                }
            }
        }
    }
    return deletedCount_ - before;
}

std::uint32_t ZhangSuenThinning::incrementalPass(unsigned ruleBit, std::uint32_t from,
                                                 std::uint32_t to, std::uint8_t stamp) noexcept {
    const std::uint32_t before = deletedCount_;
    const std::ptrdiff_t stride = image_.stride();
    const auto offsets = neighbourOffsets(stride);
    const auto mark = static_cast<std::uint8_t>(stamp << 1);
    std::uint8_t* image = image_.data();
    for (std::uint32_t i = from; i < to; ++i) {
        std::uint8_t* centre = image + deleted_[i];
        for (const std::ptrdiff_t offset : offsets) {
            std::uint8_t* p = centre + offset;
            const std::uint8_t b = *p;
            if ((b & 1u) == 0 || (b & 0xFEu) == mark) continue;
            *p = static_cast<std::uint8_t>(1u | mark);
            if ((kZhangSuenTable[neighbourCode(p, stride)] & ruleBit) != 0) {
                deleted_[deletedCount_++] = static_cast<std::uint32_t>(p - image);
            }
        }
    }
    return deletedCount_ - before;
}

void ZhangSuenThinning::deleteFrom(std::uint32_t from) noexcept {
    std::uint8_t* image = image_.data();
    for (std::uint32_t i = from; i < deletedCount_; ++i) {
        image[deleted_[i]] = static_cast<std::uint8_t>(image[deleted_[i]] & 0xFEu);
    }
}

Status ZhangSuenThinning::process(ConstLabelView mask, LabelView skeleton) noexcept {
    PICKLINE_TRY(checkSize(skeleton, mask.width(), mask.height(), "zhang-suen: skeleton"));
    if (params_.kernel == Kernel::kVector) {
        if (mask.empty()) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "zhang-suen: mask: empty mask");
        }
        if (mask.width() > bitplane_.maxWidth() || mask.height() > bitplane_.maxHeight()) {
            return PICKLINE_FAIL(ErrorCode::kCapacity,
                                 "zhang-suen: mask %dx%d exceeds the configured %dx%d",
                                 mask.width(), mask.height(), bitplane_.maxWidth(),
                                 bitplane_.maxHeight());
        }
        const auto r = bitplane_.process(mask, skeleton, 2 * params_.maxIterations);
        stats_.subIterations = r.subIterations;
        stats_.deleted = r.deleted;
        stats_.converged = r.converged;
        return {};
    }
    PICKLINE_TRY(image_.load(mask, "zhang-suen: mask"));
    stats_ = {};
    deletedCount_ = 0;

    // Sub-iterations 1 and 2 look at every pixel; each later one only at the neighbours of what
    // the previous two deleted, which are the runs deleted_[twoBack, deletedCount_).
    std::uint32_t twoBack = 0;
    std::uint32_t oneBack = 0;
    int subIteration = 0;
    while (underLimit(params_, subIteration)) {
        const unsigned rule = (subIteration % 2 == 0) ? kFirstRule : kSecondRule;
        const std::uint32_t start = deletedCount_;
        if (subIteration < 2) {
            fullPass(rule);
        } else {
            if (twoBack == deletedCount_) {
                stats_.converged = true;
                break;
            }
            const int stampIndex = (subIteration - 2) % kStampCount;
            if (stampIndex == 0 && subIteration > 2) {
                std::uint8_t* image = image_.data();
                for (std::size_t i = 0; i < image_.paddedSize(); ++i) {
                    image[i] = static_cast<std::uint8_t>(image[i] & 1u);
                }
            }
            incrementalPass(rule, twoBack, start, static_cast<std::uint8_t>(stampIndex + 1));
        }
        deleteFrom(start);
        twoBack = oneBack;
        oneBack = start;
        ++subIteration;
    }
    if (!stats_.converged && twoBack == deletedCount_ && subIteration >= 2) {
        stats_.converged = true;
    }
    stats_.subIterations = subIteration;
    stats_.deleted = deletedCount_;
    return image_.store(skeleton, "zhang-suen: skeleton");
}

// ---- reference ---------------------------------------------------------------------------

Status ZhangSuenReference::configure(const ZhangSuenParams& params, int maxWidth, int maxHeight,
                                     Arena& arena) noexcept {
    PICKLINE_TRY(checkParams(params));
    PICKLINE_TRY(checkMaxSize(maxWidth, maxHeight, "zhang-suen-reference"));
    const std::size_t pixels =
        static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight);
    auto image = arena.allocate<std::uint8_t>(pixels, "zhang-suen-reference.image");
    if (!image) return std::unexpected(image.error());
    auto marks = arena.allocate<std::uint8_t>(pixels, "zhang-suen-reference.marks");
    if (!marks) return std::unexpected(marks.error());
    image_ = *image;
    marks_ = *marks;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    params_ = params;
    return {};
}

int ZhangSuenReference::at(int x, int y) const noexcept {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return 0;
    return image_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                  static_cast<std::size_t>(x)];
}

bool ZhangSuenReference::deletable(int x, int y, int subIteration) const noexcept {
    const int p2 = at(x, y - 1), p3 = at(x + 1, y - 1), p4 = at(x + 1, y), p5 = at(x + 1, y + 1);
    const int p6 = at(x, y + 1), p7 = at(x - 1, y + 1), p8 = at(x - 1, y), p9 = at(x - 1, y - 1);
    const int b = p2 + p3 + p4 + p5 + p6 + p7 + p8 + p9;
    const int a = (p2 == 0 && p3 == 1) + (p3 == 0 && p4 == 1) + (p4 == 0 && p5 == 1) +
                  (p5 == 0 && p6 == 1) + (p6 == 0 && p7 == 1) + (p7 == 0 && p8 == 1) +
                  (p8 == 0 && p9 == 1) + (p9 == 0 && p2 == 1);
    if (b < 2 || b > 6 || a != 1) return false;
    if (subIteration == 0) return p2 * p4 * p6 == 0 && p4 * p6 * p8 == 0;
    return p2 * p4 * p8 == 0 && p2 * p6 * p8 == 0;
}

Status ZhangSuenReference::process(ConstLabelView mask, LabelView skeleton) noexcept {
    if (mask.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "zhang-suen-reference: empty mask");
    }
    if (mask.width() > maxWidth_ || mask.height() > maxHeight_) {
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "zhang-suen-reference: mask %dx%d exceeds the configured %dx%d",
                             mask.width(), mask.height(), maxWidth_, maxHeight_);
    }
    PICKLINE_TRY(checkSize(skeleton, mask.width(), mask.height(), "zhang-suen-reference: skeleton"));
    width_ = mask.width();
    height_ = mask.height();
    const auto w = static_cast<std::size_t>(width_);
    for (int y = 0; y < height_; ++y) {
        for (int x = 0; x < width_; ++x) {
            image_[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)] =
                mask.at(x, y) != 0 ? 1 : 0;
        }
    }
    stats_ = {};
    bool changed = true;
    while (changed && underLimit(params_, stats_.subIterations)) {
        changed = false;
        for (int sub = 0; sub < 2 && underLimit(params_, stats_.subIterations); ++sub) {
            for (int y = 0; y < height_; ++y) {
                for (int x = 0; x < width_; ++x) {
                    const std::size_t i = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
                    marks_[i] = (image_[i] != 0 && deletable(x, y, sub)) ? 1 : 0;
                }
            }
            for (std::size_t i = 0; i < w * static_cast<std::size_t>(height_); ++i) {
                if (marks_[i] != 0) {
                    image_[i] = 0;
                    ++stats_.deleted;
                    changed = true;
                }
            }
            ++stats_.subIterations;
        }
    }
    stats_.converged = !changed;
    for (int y = 0; y < height_; ++y) {
        for (int x = 0; x < width_; ++x) {
            skeleton.at(x, y) = image_[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)];
        }
    }
    return {};
}

}  // namespace pickline::skeleton
