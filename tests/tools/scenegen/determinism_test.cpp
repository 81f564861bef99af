// Same seed, same bytes: within one run, and against golden hashes committed here, so the same test
// run under qemu-aarch64 proves the files are identical across machines.
#include <cinttypes>
#include <cstdio>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "tests/tools/scenegen/scenegen_test_support.hpp"
#include "tools/scenegen/replay_writer.hpp"

namespace pickline::scenegen {
namespace {

struct Case {
    Crop crop;
    SensorKind sensor;
    Light light;
    View view = View::kCanopy;
};

constexpr Case kCases[] = {
    {Crop::kLitchi, SensorKind::kKinectV2, Light::kSunny},  {Crop::kLitchi, SensorKind::kD435i, Light::kOvercast},
    {Crop::kGuava, SensorKind::kKinectV2, Light::kBacklit}, {Crop::kGuava, SensorKind::kD435i, Light::kSunny},
    {Crop::kCitrus, SensorKind::kKinectV2, Light::kOvercast}, {Crop::kCitrus, SensorKind::kD435i, Light::kBacklit},
    {Crop::kLitchi, SensorKind::kD435i, Light::kSunny, View::kClose},
};

std::string caseName(const Case& c) {
    const std::string name = std::string(cropName(c.crop)) + "-" + sensorName(c.sensor);
    return c.view == View::kCanopy ? name : name + "-" + viewName(c.view);
}

// Hash of every file of a two-frame sequence, keyed by case and relative path.
std::map<std::string, std::uint64_t> renderAndHash(const Case& c, const std::string& dir) {
    SceneParams p = test::smallParams(c.crop, c.sensor, c.view);
    p.light = c.light;
    const Status s = writeReplay(p, 2024, 2, dir);
    EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().message());
    std::map<std::string, std::uint64_t> hashes;
    for (const std::string& f : test::filesUnder(dir)) hashes[caseName(c) + "/" + f] = test::fileHash(dir + "/" + f);
    return hashes;
}

// When rendering changes on purpose, regenerate and review the diff:
//   PICKLINE_PRINT_GOLDEN=1 pickline_scenegen_tests --gtest_filter="*Golden*"
//       | grep "^    {" > tests/tools/scenegen/golden_hashes.inc
const std::map<std::string, std::uint64_t> kGolden = {
#include "tests/tools/scenegen/golden_hashes.inc"
};

TEST(SceneDeterminism, SameSeedGivesIdenticalBytes) {
    const Case c = kCases[0];
    test::ScratchDir a("twice-a"), b("twice-b");
    SceneParams p = test::smallParams(c.crop, c.sensor);
    p.colourWidth = 384;
    p.colourHeight = 216;
    ASSERT_TRUE(writeReplay(p, 77, 2, a.str()).has_value());
    ASSERT_TRUE(writeReplay(p, 77, 2, b.str()).has_value());
    const auto files = test::filesUnder(a.str());
    ASSERT_EQ(files, test::filesUnder(b.str()));
    ASSERT_EQ(files.size(), 12u);  // manifest, calibration, 2 x 5 frame files
    for (const std::string& f : files) EXPECT_EQ(test::readBytes(a.str() + "/" + f), test::readBytes(b.str() + "/" + f)) << f;
}

TEST(SceneDeterminism, DifferentSeedsGiveDifferentScenes) {
    test::ScratchDir a("seed-a"), b("seed-b");
    const SceneParams p = test::smallParams(Crop::kCitrus, SensorKind::kD435i);
    ASSERT_TRUE(writeReplay(p, 1, 1, a.str()).has_value());
    ASSERT_TRUE(writeReplay(p, 2, 1, b.str()).has_value());
    EXPECT_NE(test::fileHash(a.str() + "/frames/000000.truth.json"), test::fileHash(b.str() + "/frames/000000.truth.json"));
}

TEST(SceneDeterminism, EveryCropOnEverySensorMatchesTheGoldenHashes) {
    const bool print = std::getenv("PICKLINE_PRINT_GOLDEN") != nullptr;
    std::size_t checked = 0;
    for (const Case& c : kCases) {
        test::ScratchDir dir("golden-" + caseName(c));
        for (const auto& [name, hash] : renderAndHash(c, dir.str())) {
            if (print) {
                std::printf("    {\"%s\", 0x%016" PRIx64 "ULL},\n", name.c_str(), hash);
                continue;
            }
            const auto golden = kGolden.find(name);
            ASSERT_NE(golden, kGolden.end()) << name << " has no golden hash";
            EXPECT_EQ(hash, golden->second) << name;
            ++checked;
        }
    }
    if (!print) {
        EXPECT_EQ(checked, kGolden.size());
    }
}

}  // namespace
}  // namespace pickline::scenegen
