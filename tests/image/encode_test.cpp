#include "image/encode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace illum::image {
namespace {

TEST(Encode, SrgbKnownValues) {
    EXPECT_FLOAT_EQ(srgb_from_linear(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgb_from_linear(1.0f), 1.0f);
    // The linear toe: 12.92 x below 0.0031308.
    EXPECT_NEAR(srgb_from_linear(0.002f), 0.02584f, 1e-6f);
    // 18 % grey encodes to about 0.4614; linear 0.5 to about 0.7354 (IEC 61966-2-1).
    EXPECT_NEAR(srgb_from_linear(0.18f), 0.46135f, 1e-4f);
    EXPECT_NEAR(srgb_from_linear(0.5f), 0.735357f, 1e-5f);
    EXPECT_NEAR(linear_from_srgb(0.5f), 0.214041f, 1e-5f);
    // sRGB 188/255 is the usual "linear half".
    EXPECT_EQ(unorm8_from_float(srgb_from_linear(0.5f)), 188);
}

TEST(Encode, SrgbRoundTrips) {
    for (int i = 0; i <= 1000; ++i) {
        float x = static_cast<float>(i) / 1000.0f;
        EXPECT_NEAR(linear_from_srgb(srgb_from_linear(x)), x, 2e-6f) << x;
        EXPECT_NEAR(srgb_from_linear(linear_from_srgb(x)), x, 2e-6f) << x;
    }
}

TEST(Encode, SrgbIsContinuousAtTheToe) {
    float below = srgb_from_linear(0.0031308f);
    float above = srgb_from_linear(std::nextafter(0.0031308f, 1.0f));
    EXPECT_NEAR(below, above, 1e-6f);
}

TEST(Encode, SrgbClampsOutOfRange) {
    EXPECT_EQ(srgb_from_linear(-0.5f), 0.0f);
    EXPECT_EQ(srgb_from_linear(7.0f), 1.0f);
    EXPECT_EQ(srgb_from_linear(std::numeric_limits<float>::quiet_NaN()), 0.0f);
    EXPECT_EQ(linear_from_srgb(-0.5f), 0.0f);
    EXPECT_EQ(linear_from_srgb(2.0f), 1.0f);
}

TEST(Encode, Unorm8RoundsToNearest) {
    EXPECT_EQ(unorm8_from_float(0.0f), 0);
    EXPECT_EQ(unorm8_from_float(1.0f), 255);
    for (int k = 0; k < 255; ++k) {
        // Exactly on a level, just below and just above the half-way point to the next.
        EXPECT_EQ(unorm8_from_float(static_cast<float>(k) / 255.0f), k);
        EXPECT_EQ(unorm8_from_float((static_cast<float>(k) + 0.499f) / 255.0f), k);
        EXPECT_EQ(unorm8_from_float((static_cast<float>(k) + 0.501f) / 255.0f), k + 1);
    }
    // 0.5 / 255 is the boundary between 0 and 1: anything clearly above it rounds up.
    EXPECT_EQ(unorm8_from_float(0.49f / 255.0f), 0);
    EXPECT_EQ(unorm8_from_float(0.51f / 255.0f), 1);
    EXPECT_EQ(unorm8_from_float(254.51f / 255.0f), 255);
    EXPECT_EQ(unorm8_from_float(0.5f), 128);  // 127.5 rounds up
}

TEST(Encode, Unorm8Clamps) {
    EXPECT_EQ(unorm8_from_float(-1.0f), 0);
    EXPECT_EQ(unorm8_from_float(1.5f), 255);
    EXPECT_EQ(unorm8_from_float(std::numeric_limits<float>::infinity()), 255);
    EXPECT_EQ(unorm8_from_float(-std::numeric_limits<float>::infinity()), 0);
    EXPECT_EQ(unorm8_from_float(std::numeric_limits<float>::quiet_NaN()), 0);
}

}  // namespace
}  // namespace illum::image
