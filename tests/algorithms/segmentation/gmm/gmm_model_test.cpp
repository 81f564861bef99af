#include "algorithms/segmentation/gmm/gmm_model.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/algorithms/segmentation/gmm/gmm_test_model.hpp"

namespace pickline::segmentation {
namespace {

// The density of one full-covariance Gaussian by the textbook formula (adjugate inverse).
double gaussian(const double m[3], const double s[9], const double c[3]) {
    const double det = s[0] * (s[4] * s[8] - s[5] * s[7]) - s[1] * (s[3] * s[8] - s[5] * s[6]) +
                       s[2] * (s[3] * s[7] - s[4] * s[6]);
    const double inv[9] = {(s[4] * s[8] - s[5] * s[7]) / det, (s[2] * s[7] - s[1] * s[8]) / det,
                           (s[1] * s[5] - s[2] * s[4]) / det, (s[5] * s[6] - s[3] * s[8]) / det,
                           (s[0] * s[8] - s[2] * s[6]) / det, (s[2] * s[3] - s[0] * s[5]) / det,
                           (s[3] * s[7] - s[4] * s[6]) / det, (s[1] * s[6] - s[0] * s[7]) / det,
                           (s[0] * s[4] - s[1] * s[3]) / det};
    const double d[3] = {c[0] - m[0], c[1] - m[1], c[2] - m[2]};
    double q = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) q += d[i] * inv[i * 3 + j] * d[j];
    return std::exp(-0.5 * q) / std::sqrt(std::pow(2.0 * M_PI, 3) * det);
}

TEST(GmmModel, ParsesAndMatchesTheTextbookPosterior) {
    auto model = parseGmmModel(test::kTwoClassModel, "test.gmm");
    ASSERT_TRUE(model.has_value()) << model.error().message();
    EXPECT_STREQ(model->crop.data(), "citrus");
    EXPECT_EQ(model->foreground.count, 2u);
    EXPECT_EQ(model->background.count, 2u);
    const double fgM[2][3] = {{230, 130, 30}, {190, 100, 20}};
    const double fgS[2][9] = {{200, 40, 10, 40, 150, 20, 10, 20, 100}, {300, 0, 0, 0, 200, 0, 0, 0, 80}};
    const double bgM[2][3] = {{40, 80, 30}, {160, 160, 160}};
    const double bgS[2][9] = {{400, 100, 0, 100, 400, 0, 0, 0, 300}, {900, 0, 0, 0, 900, 0, 0, 0, 900}};
    const double colours[][3] = {{230, 130, 30}, {200, 120, 40}, {40, 80, 30}, {150, 140, 90}, {210, 110, 25}};
    for (const auto& c : colours) {
        const double pf = 0.6 * gaussian(fgM[0], fgS[0], c) + 0.4 * gaussian(fgM[1], fgS[1], c);
        const double pb = 0.5 * gaussian(bgM[0], bgS[0], c) + 0.5 * gaussian(bgM[1], bgS[1], c);
        const double expected = pf * 0.1 / (pf * 0.1 + pb * 0.9);
        EXPECT_NEAR(model->posteriorForeground(c[0], c[1], c[2]), expected, 1e-12 + 1e-9 * expected)
            << c[0] << " " << c[1] << " " << c[2];
    }
}

TEST(GmmModel, FarColoursDoNotUnderflow) {
    auto model = parseGmmModel(test::kTwoClassModel, "test.gmm");
    ASSERT_TRUE(model.has_value());
    const double p = model->posteriorForeground(0, 0, 255);
    EXPECT_TRUE(std::isfinite(p));
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
}

struct BadCase {
    const char* what;
    std::string text;
    const char* message;
};

std::string replaced(const std::string& from, const std::string& to) {
    std::string s = test::kTwoClassModel;
    const auto at = s.find(from);
    return s.replace(at, from.size(), to);
}

TEST(GmmModel, RejectsMalformedFilesWithTheLine) {
    const BadCase cases[] = {
        {"header", replaced("pickline-gmm 1", "pickline-gmm 2"), "not a pickline GMM file"},
        {"prior", replaced("prior_foreground 0.1", "prior_foreground 1.5"), "test.gmm:4: prior_foreground 1.5"},
        {"weights", replaced("component 0.4", "component 0.3"), "foreground weights sum to 0.9"},
        {"negative weight", replaced("component 0.4", "component -0.4"), "test.gmm:7: component weight"},
        {"not spd", replaced("300 0 0  0 200 0", "300 0 0  0 -200 0"), "test.gmm:7: covariance is not positive"},
        {"asymmetric", replaced("400 100 0  100", "400 100 0  90"), "test.gmm:9: covariance is not symmetric"},
        {"short line", replaced(" 0 0 80\n", " 0 80\n"), "test.gmm:7: expected 'component"},
        {"truncated", std::string(test::kTwoClassModel).substr(0, 150), "test.gmm"},
        {"trailing", std::string(test::kTwoClassModel) + "extra\n", "unexpected text"},
    };
    for (const BadCase& c : cases) {
        auto model = parseGmmModel(c.text, "test.gmm");
        ASSERT_FALSE(model.has_value()) << c.what;
        EXPECT_NE(std::string(model.error().message()).find(c.message), std::string::npos)
            << c.what << ": " << model.error().message();
    }
}

}  // namespace
}  // namespace pickline::segmentation
