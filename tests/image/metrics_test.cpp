#include "image/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace illum::image {
namespace {

TEST(Metrics, IdenticalImages) {
    Image a(4, 3, Color(0.2f, 0.5f, 0.9f));
    EXPECT_EQ(rmse(a, a), 0.0);
    EXPECT_EQ(max_error(a, a), 0.0);
    EXPECT_TRUE(std::isinf(psnr(a, a)));
    EXPECT_EQ(fraction_within(a, a, 0.0f), 1.0);
}

TEST(Metrics, HandComputed) {
    Image a(2, 1, Color(0.0f));
    Image b(2, 1, Color(0.0f));
    b.at(0, 0) = Color(0.3f, 0.0f, 0.0f);  // one channel off by 0.3 out of 6 values
    EXPECT_NEAR(rmse(a, b), std::sqrt(0.09 / 6.0), 1e-7);
    EXPECT_NEAR(psnr(a, b), -20.0 * std::log10(std::sqrt(0.09 / 6.0)), 1e-5);
    EXPECT_NEAR(max_error(a, b), 0.3, 1e-7);
    EXPECT_EQ(fraction_within(a, b, 0.1f), 0.5);
    EXPECT_EQ(fraction_within(a, b, 0.31f), 1.0);
}

TEST(Metrics, PsnrOfUniformError) {
    Image a(8, 8, Color(0.5f));
    Image b(8, 8, Color(0.6f));
    EXPECT_NEAR(psnr(a, b), 20.0, 1e-4);  // rmse 0.1 -> 20 dB
}

TEST(Metrics, FractionWithinCountsPixelsNotChannels) {
    Image a(4, 1, Color(0.0f));
    Image b = a;
    b.at(1, 0).y = 0.5f;
    b.at(2, 0) = Color(0.5f);
    EXPECT_EQ(fraction_within(a, b, 0.01f), 0.5);
}

TEST(Metrics, NanCountsAsDifferent) {
    Image a(2, 1, Color(0.0f));
    Image b = a;
    b.at(0, 0).x = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(fraction_within(a, b, 1.0f), 0.5);
    EXPECT_TRUE(std::isnan(max_error(a, b)));
}

TEST(Metrics, DifferenceImage) {
    Image a(2, 1, Color(0.0f));
    Image b(2, 1, Color(0.0f));
    b.at(0, 0) = Color(0.1f, 0.2f, 0.5f);
    Image d = difference_image(a, b, 0.2f);
    EXPECT_NEAR(d.at(0, 0).x, 0.5f, 1e-6f);
    EXPECT_NEAR(d.at(0, 0).y, 1.0f, 1e-6f);
    EXPECT_EQ(d.at(0, 0).z, 1.0f);  // clamped
    EXPECT_EQ(d.at(1, 0), Color(0.0f));
}

TEST(Metrics, SizeMismatchThrows) {
    Image a(2, 2), b(2, 3);
    EXPECT_THROW(rmse(a, b), std::invalid_argument);
    EXPECT_THROW(max_error(a, b), std::invalid_argument);
    EXPECT_THROW(fraction_within(a, b, 0.0f), std::invalid_argument);
    EXPECT_THROW(difference_image(a, b, 1.0f), std::invalid_argument);
}

}  // namespace
}  // namespace illum::image
