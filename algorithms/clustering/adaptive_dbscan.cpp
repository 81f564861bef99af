#include "algorithms/clustering/adaptive_dbscan.hpp"

#include <cmath>

namespace pickline::clustering {

const char* adaptiveStatusName(AdaptiveStatus status) noexcept {
    switch (status) {
        case AdaptiveStatus::kStable: return "stable";
        case AdaptiveStatus::kNoStableRun: return "no-stable-run";
        case AdaptiveStatus::kNoClusters: return "no-clusters";
        case AdaptiveStatus::kTooFewPoints: return "too-few-points";
    }
    return "unknown";
}

Status AdaptiveDbscan::configure(const AdaptiveDbscanParams& params, Arena& arena) noexcept {
    if (params.maxK == 0 || params.maxK > 4096) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "adaptive dbscan: maxK %u not in 1..4096",
                             params.maxK);
    }
    if (params.stableRunLength == 0) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "adaptive dbscan: stableRunLength must be at least 1");
    }
    if (!(params.knnCellSize_mm >= GridIndex::kMinCellSize_mm) ||
        !std::isfinite(params.knnCellSize_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "adaptive dbscan: knnCellSize_mm %g too small",
                             static_cast<double>(params.knnCellSize_mm));
    }
    if (params.maxPoints == 0 || params.maxPoints > (SIZE_MAX / 8) / params.maxK) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "adaptive dbscan: maxPoints %zu out of range",
                             params.maxPoints);
    }
    params_ = params;
    PICKLINE_TRY(grid_.configure(params.maxPoints, arena));
    const std::size_t lists = params.maxPoints * params.maxK;
    auto d2 = arena.allocate<float>(lists, "adaptive_dbscan.knnD2");
    if (!d2) return std::unexpected(d2.error());
    auto index = arena.allocate<std::uint32_t>(lists, "adaptive_dbscan.knnIndex");
    if (!index) return std::unexpected(index.error());
    auto epsSum = arena.allocate<double>(params.maxK, "adaptive_dbscan.epsSum");
    if (!epsSum) return std::unexpected(epsSum.error());
    auto counts = arena.allocate<std::uint32_t>(params.maxPoints, "adaptive_dbscan.counts");
    if (!counts) return std::unexpected(counts.error());
    auto core = arena.allocate<std::uint8_t>(params.maxPoints, "adaptive_dbscan.core");
    if (!core) return std::unexpected(core.error());
    auto queue = arena.allocate<std::uint32_t>(params.maxPoints, "adaptive_dbscan.queue");
    if (!queue) return std::unexpected(queue.error());
    auto work = arena.allocate<std::int32_t>(params.maxPoints, "adaptive_dbscan.labels");
    if (!work) return std::unexpected(work.error());
    auto table = arena.allocate<AdaptiveKEntry>(params.maxK, "adaptive_dbscan.table");
    if (!table) return std::unexpected(table.error());
    knnD2_ = *d2;
    knnIndex_ = *index;
    epsSum_ = *epsSum;
    counts_ = *counts;
    core_ = *core;
    queue_ = *queue;
    work_ = *work;
    table_ = *table;
    return {};
}

// Each point's `length` nearest (ascending; the k nearest are the same distances whatever the
// length) and the sums of eq. 4 for K = 1 .. length, in point order.
Status AdaptiveDbscan::computeNeighbourLists(const PointCloud& cloud, std::uint32_t length) noexcept {
    PICKLINE_TRY(grid_.build(cloud, params_.knnCellSize_mm));
    for (std::uint32_t k = 0; k < length; ++k) epsSum_[k] = 0.0;
    const std::size_t stride = params_.maxK;
    for (std::size_t i = 0; i < n_; ++i) {
        float* d2 = knnD2_.data() + i * stride;
        const std::size_t found =
            grid_.nearest(static_cast<std::uint32_t>(i), length, d2, knnIndex_.data() + i * stride);
        if (found != length) {
            return PICKLINE_FAIL(ErrorCode::kInternal, "adaptive dbscan: point %zu has %zu of %u neighbours",
                                 i, found, length);
        }
        for (std::uint32_t k = 0; k < length; ++k) {
            epsSum_[k] += static_cast<double>(std::sqrt(d2[k]));
        }
    }
    listLength_ = length;
    return {};
}

bool AdaptiveDbscan::listComplete(std::size_t i, float eps2) const noexcept {
    return listLength_ + 1 == n_ || knnD2_[i * params_.maxK + listLength_ - 1] > eps2;
}

Expected<AdaptiveKEntry> AdaptiveDbscan::evaluateK(const PointCloud& cloud, std::uint32_t k,
                                                   std::int32_t* labels) noexcept {
    if (k > listLength_) PICKLINE_TRY(computeNeighbourLists(cloud, kEff_));
    AdaptiveKEntry entry;
    entry.eps_mm = epsSum_[k - 1] / static_cast<double>(n_);
    const auto eps = static_cast<float>(entry.eps_mm);
    const float eps2 = eps * eps;
    const float* x = cloud.x();
    const float* y = cloud.y();
    const float* z = cloud.z();
    const std::size_t stride = params_.maxK;
    bool gridReady = false;
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < n_; ++i) {
        std::uint32_t count = 1;  // the point itself
        if (listComplete(i, eps2)) {
            const float* d2 = knnD2_.data() + i * stride;
            while (count - 1 < listLength_ && d2[count - 1] <= eps2) ++count;
        } else {
            if (!gridReady) {
                PICKLINE_TRY(grid_.build(cloud, eps > GridIndex::kMinCellSize_mm
                                                    ? eps
                                                    : GridIndex::kMinCellSize_mm));
                gridReady = true;
            }
            count = grid_.countWithin(x[i], y[i], z[i], eps2);
            ++entry.radiusQueries;
        }
        counts_[i] = count;
        sum += count;
    }
    if (!params_.core.countSelf) sum -= n_;
    entry.meanNeighbours = static_cast<double>(sum) / static_cast<double>(n_);
    entry.minPts = static_cast<std::uint32_t>((2 * sum + n_) / (2 * n_));  // nearest, halves up
    for (std::size_t i = 0; i < n_; ++i) {
        core_[i] = params_.core.isCore(counts_[i], entry.minPts) ? 1 : 0;
        entry.corePoints += core_[i];
    }
    const auto forEach = [&](std::uint32_t p, auto&& visit) noexcept {
        if (listComplete(p, eps2)) {
            const float* d2 = knnD2_.data() + p * stride;
            const std::uint32_t* index = knnIndex_.data() + p * stride;
            for (std::uint32_t j = 0; j < listLength_ && d2[j] <= eps2; ++j) visit(index[j]);
        } else {
            grid_.forEachWithin(x[p], y[p], z[p], eps2,
                                [&](std::uint32_t q, float) noexcept { visit(q); });
        }
    };
    entry.clusterCount = detail::expandClusters(static_cast<std::uint32_t>(n_), core_.data(),
                                                labels, queue_.data(), forEach);
    return entry;
}

Expected<AdaptiveDbscanResult> AdaptiveDbscan::process(const PointCloud& cloud,
                                                       std::span<std::int32_t> labels) noexcept {
    n_ = cloud.size();
    if (n_ > params_.maxPoints || table_.empty()) {
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "adaptive dbscan: %zu points, configured for %zu", n_,
                             params_.maxPoints);
    }
    if (labels.size() < n_) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "adaptive dbscan: %zu labels for %zu points",
                             labels.size(), n_);
    }
    AdaptiveDbscanResult result;
    result.table = std::span<const AdaptiveKEntry>(table_.data(), 0);
    for (std::size_t i = 0; i < n_; ++i) labels[i] = kNoise;
    if (n_ < 2) {
        result.status = AdaptiveStatus::kTooFewPoints;
        result.noisePoints = static_cast<std::uint32_t>(n_);
        return result;
    }
    kEff_ = static_cast<std::uint32_t>(n_ - 1 < params_.maxK ? n_ - 1 : params_.maxK);
    const std::uint32_t first = params_.firstListLength;
    PICKLINE_TRY(computeNeighbourLists(cloud, first == 0 || first > kEff_ ? kEff_ : first));

    std::uint32_t runStart = 1, runLength = 0, previous = 0;
    std::uint32_t bestStart = 0, bestEnd = 0, bestLength = 0;
    std::uint32_t stableStart = 0;  // 0: no stable run yet
    for (std::uint32_t k = 1; k <= kEff_; ++k) {
        auto entry = evaluateK(cloud, k, work_.data());
        if (!entry) return std::unexpected(entry.error());
        table_[k - 1] = *entry;
        result.evaluatedK = k;
        const std::uint32_t count = entry->clusterCount;
        if (k > 1 && count == previous) {
            ++runLength;
        } else {
            runStart = k;
            runLength = 1;
        }
        previous = count;
        const bool eligible = count >= params_.minStableClusters && count > 0;
        if (eligible && runLength > bestLength) {
            bestLength = runLength;
            bestStart = runStart;
            bestEnd = k;
        }
        if (stableStart == 0 && eligible && runLength >= params_.stableRunLength) {
            stableStart = runStart;
        }
        if (stableStart != 0 && runStart == stableStart) {
            result.chosenK = k;
            for (std::size_t i = 0; i < n_; ++i) labels[i] = work_[i];
        } else if (stableStart != 0 && !params_.evaluateAllK) {
            break;  // the stable run has ended
        }
    }
    result.table = std::span<const AdaptiveKEntry>(table_.data(), result.evaluatedK);
    if (stableStart != 0) {
        result.status = AdaptiveStatus::kStable;
        result.runFirstK = stableStart;
    } else if (bestLength > 0) {
        result.status = AdaptiveStatus::kNoStableRun;
        result.runFirstK = bestStart;
        result.chosenK = bestEnd;
        auto again = evaluateK(cloud, bestEnd, labels.data());
        if (!again) return std::unexpected(again.error());
    } else {
        result.status = AdaptiveStatus::kNoClusters;
        for (std::size_t i = 0; i < n_; ++i) labels[i] = kNoise;
        result.noisePoints = static_cast<std::uint32_t>(n_);
        return result;
    }
    const AdaptiveKEntry& chosen = table_[result.chosenK - 1];
    result.runLastK = result.chosenK;
    result.eps_mm = chosen.eps_mm;
    result.minPts = chosen.minPts;
    result.clusterCount = chosen.clusterCount;
    for (std::size_t i = 0; i < n_; ++i) {
        if (labels[i] == kNoise) ++result.noisePoints;
    }
    return result;
}

}  // namespace pickline::clustering
