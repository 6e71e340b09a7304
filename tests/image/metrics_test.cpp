#include "image/metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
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

// relMSE by hand: two channels off by 0.1, against references 0.4 and 0.9, epsilon 0.01.
TEST(Metrics, RelMseByHand) {
    Image a(1, 1, Color(0.5f, 0.0f, 1.0f));
    Image ref(1, 1, Color(0.4f, 0.0f, 0.9f));
    const double d0 = 0.5 - static_cast<double>(0.4f), d2 = 1.0 - static_cast<double>(0.9f);
    const double r0 = static_cast<double>(0.4f), r2 = static_cast<double>(0.9f);
    const double want = (d0 * d0 / (r0 * r0 + 0.01) + d2 * d2 / (r2 * r2 + 0.01)) / 3.0;
    EXPECT_NEAR(rel_mse(a, ref), want, 1e-12);
    EXPECT_NEAR(want, (0.01 / 0.17 + 0.01 / 0.82) / 3.0, 1e-7);  // the numbers in the comment
    EXPECT_EQ(rel_mse(ref, ref), 0.0);
    EXPECT_NEAR(rel_mse(a, ref, 1.0), (d0 * d0 / (r0 * r0 + 1.0) + d2 * d2 / (r2 * r2 + 1.0)) / 3,
                1e-12);
    EXPECT_THROW(rel_mse(a, Image(2, 1)), std::invalid_argument);
}

// Constant images: no variance, so SSIM is its luminance term alone,
// (2 mu_x mu_y + C1) / (mu_x^2 + mu_y^2 + C1) with C1 = 0.01^2.
TEST(Metrics, SsimOfConstantImagesIsTheLuminanceTerm) {
    Image a(20, 16, Color(0.2f)), b(20, 16, Color(0.4f));
    const double x = static_cast<double>(0.2f), y = static_cast<double>(0.4f), c1 = 1e-4;
    EXPECT_NEAR(ssim(a, b), (2 * x * y + c1) / (x * x + y * y + c1), 1e-12);
    EXPECT_NEAR(ssim(a, b), 0.1601 / 0.2001, 1e-6);
    EXPECT_EQ(ssim(a, a), 1.0);
}

/// SSIM the direct way, for the test: at each pixel whose 11 x 11 window fits, the Gaussian
/// weighted means, variances and covariance of the window, summed in two dimensions at once.
double direct_ssim(const Image& a, const Image& b) {
    const double c1 = 1e-4, c2 = 9e-4;
    double total = 0.0;
    for (int c = 0; c < 3; ++c) {
        double sum = 0.0;
        int count = 0;
        for (int py = 5; py < a.height - 5; ++py) {
            for (int px = 5; px < a.width - 5; ++px) {
                double w_sum = 0, mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
                for (int dy = -5; dy <= 5; ++dy) {
                    for (int dx = -5; dx <= 5; ++dx) {
                        double w = std::exp(-(dx * dx + dy * dy) / (2 * 1.5 * 1.5));
                        double x =
                            std::clamp(static_cast<double>(a.at(px + dx, py + dy)[c]), 0.0, 1.0);
                        double y =
                            std::clamp(static_cast<double>(b.at(px + dx, py + dy)[c]), 0.0, 1.0);
                        w_sum += w;
                        mx += w * x;
                        my += w * y;
                        xx += w * x * x;
                        yy += w * y * y;
                        xy += w * x * y;
                    }
                }
                mx /= w_sum;
                my /= w_sum;
                double vx = xx / w_sum - mx * mx, vy = yy / w_sum - my * my;
                double cov = xy / w_sum - mx * my;
                sum += ((2 * mx * my + c1) * (2 * cov + c2)) /
                       ((mx * mx + my * my + c1) * (vx + vy + c2));
                ++count;
            }
        }
        total += sum / count;
    }
    return total / 3.0;
}

TEST(Metrics, SsimAgreesWithTheDirectDefinitionAndFallsWithNoise) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::normal_distribution<float> noise(0.0f, 1.0f);
    Image ref(28, 22), slightly(28, 22), very(28, 22);
    for (int y = 0; y < 22; ++y) {
        for (int x = 0; x < 28; ++x) {
            Color c(static_cast<float>(x % 7) / 7.0f, u(rng), static_cast<float>(y) / 21.0f);
            ref.at(x, y) = c;
            Color n(noise(rng), noise(rng), noise(rng));
            slightly.at(x, y) = c + 0.02f * n;
            very.at(x, y) = c + 0.2f * n;
        }
    }
    EXPECT_NEAR(ssim(slightly, ref), direct_ssim(slightly, ref), 1e-9);
    EXPECT_NEAR(ssim(very, ref), direct_ssim(very, ref), 1e-9);
    EXPECT_GT(ssim(slightly, ref), ssim(very, ref));
    EXPECT_LT(ssim(very, ref), 0.9);
    EXPECT_NEAR(ssim(slightly, ref), ssim(ref, slightly), 1e-12);  // symmetric
}

}  // namespace
}  // namespace illum::image
