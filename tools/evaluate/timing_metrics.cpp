#include "tools/evaluate/timing_metrics.hpp"

#include <map>

#include "tools/evaluate/json_fields.hpp"

namespace pickline {

TimingReport timingFromTargets(const std::vector<TargetsFrame>& frames) {
    std::vector<std::string> order;
    std::map<std::string, std::vector<double>> samples;
    std::vector<double> totals;
    bool reportedTotal = false;  // the firmware writes its own "total"; then no sum is added
    for (const TargetsFrame& f : frames) {
        if (f.stage_us.empty()) continue;
        double total = 0.0;
        for (const auto& [name, us] : f.stage_us) {
            auto [it, inserted] = samples.try_emplace(name);
            if (inserted) order.push_back(name);
            it->second.push_back(us);
            total += us;
            reportedTotal = reportedTotal || name == "total";
        }
        totals.push_back(total);
    }
    TimingReport report;
    for (const std::string& name : order) report.stages.push_back({name, summarize(samples[name])});
    if (!totals.empty() && !reportedTotal) report.stages.push_back({"total", summarize(totals)});
    return report;
}

namespace {

Expected<ProfileStage> readStage(const nlohmann::json& value, const std::string& name,
                                 const std::string& where) {
    const JsonFields f(value, where);
    PICKLINE_TRY(f.requireObject());
    ProfileStage s;
    s.name = name;
    auto count = f.integer("count");
    if (!count) return std::unexpected(count.error());
    s.count = *count;
    const std::pair<const char*, double*> numbers[] = {
        {"min_us", &s.min_us}, {"median_us", &s.median_us}, {"p99_us", &s.p99_us},
        {"max_us", &s.max_us}};
    for (const auto& [key, out] : numbers) {
        auto x = f.number(key);
        if (!x) return std::unexpected(x.error());
        *out = *x;
    }
    return s;
}

}  // namespace

Expected<FirmwareProfile> parseProfile(const std::string& text, const std::string& what) {
    auto json = parseJsonText(text, what);
    if (!json) return std::unexpected(json.error());
    const JsonFields top(*json, what);
    PICKLINE_TRY(top.requireObject());
    FirmwareProfile profile;
    auto stages = top.objectMember("stages");
    if (!stages) return std::unexpected(stages.error());
    for (auto it = (*stages)->begin(); it != (*stages)->end(); ++it) {
        auto stage = readStage(it.value(), it.key(), what + ": stages." + it.key());
        if (!stage) return std::unexpected(stage.error());
        profile.stages.push_back(std::move(*stage));
    }
    auto frames = top.objectMember("frames");
    if (!frames) return std::unexpected(frames.error());
    const JsonFields ff(**frames, what + ": frames");
    const std::pair<const char*, std::int64_t*> counts[] = {
        {"captured", &profile.captured}, {"processed", &profile.processed},
        {"errors", &profile.errors}, {"dropped", &profile.dropped}};
    for (const auto& [key, out] : counts) {
        auto x = ff.integer(key);
        if (!x) return std::unexpected(x.error());
        *out = *x;
    }
    return profile;
}

Expected<FirmwareProfile> readProfileFile(const std::string& path) {
    auto text = readTextFile(path);
    if (!text) return std::unexpected(text.error());
    return parseProfile(*text, path);
}

}  // namespace pickline
