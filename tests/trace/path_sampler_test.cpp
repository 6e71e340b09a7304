// The path tracer's sample sequences (core/sampler.h): Owen-scrambled Sobol keeps the (0, m, 2)
// net property of every power-of-two prefix in every dimension pair, equals the textbook
// composition of Burley's scrambles, and every value is in [0, 1). The warps' polynomial sin
// and cos (core/warp.h) match libm's.
#include "core/sampler.h"
#include "core/warp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace illum {
namespace {

TEST(Sobol, DimensionOneMatchesItsDirectionNumbers) {
    // Direct definition: XOR of v_k = v_{k-1} ^ (v_{k-1} >> 1), v_0 = 2^31, for each set bit k.
    auto direct = [](uint32_t index) {
        uint32_t r = 0;
        for (uint32_t v = 1u << 31; index != 0; index >>= 1, v ^= v >> 1)
            if (index & 1u) r ^= v;
        return r;
    };
    uint32_t x = 1;
    for (int i = 0; i < 100000; ++i) {
        x = hash_u32(x + static_cast<uint32_t>(i));
        ASSERT_EQ(sobol_1(x), direct(x));
        ASSERT_EQ(sobol_1(static_cast<uint32_t>(i)), direct(static_cast<uint32_t>(i)));
    }
    EXPECT_EQ(sobol_1(1), 0x80000000u);
    EXPECT_EQ(sobol_1(2), 0xc0000000u);
    EXPECT_EQ(sobol_1(3), 0x40000000u);
}

TEST(Sobol, ScrambledPrefixesAreNets) {
    for (uint32_t seed : {0u, 7u}) {
        for (uint32_t pixel : {0u, 12345u}) {
            for (uint32_t pair : {0u, 1u, 9u}) {
                for (int m = 0; m <= 10; ++m) {
                    const int n = 1 << m;
                    for (int a = 0; a <= m; ++a) {
                        // Every 2^-a x 2^-(m - a) elementary interval holds exactly one point.
                        std::vector<int> count(static_cast<size_t>(n), 0);
                        for (int i = 0; i < n; ++i) {
                            Vec2 u = sample_2d(SampleSequence::Sobol, seed, pixel,
                                               static_cast<uint32_t>(i), pair);
                            ASSERT_GE(u.x, 0.0f);
                            ASSERT_LT(u.x, 1.0f);
                            ASSERT_GE(u.y, 0.0f);
                            ASSERT_LT(u.y, 1.0f);
                            int cx = static_cast<int>(u.x * static_cast<float>(1 << a));
                            int cy = static_cast<int>(u.y * static_cast<float>(1 << (m - a)));
                            ++count[static_cast<size_t>(cx * (1 << (m - a)) + cy)];
                        }
                        for (int c : count) ASSERT_EQ(c, 1) << "m " << m << " a " << a;
                    }
                }
            }
        }
    }
}

TEST(Sobol, EqualsTheTextbookComposition) {
    for (uint32_t i = 0; i < 200000; ++i) {
        uint32_t ph = pixel_hash(3, i * 7u), index = i % 4096, pair = i % 11;
        uint32_t h = hash_u32(ph, pair);
        uint32_t j = nested_uniform_scramble(index, h);
        uint32_t x = nested_uniform_scramble(sobol_0(j), hash_u32(h ^ 0xa511e9b3u));
        uint32_t y = nested_uniform_scramble(sobol_1(j), hash_u32(h ^ 0x63d83595u));
        Vec2 u = sample_2d_hashed(SampleSequence::Sobol, ph, index, pair);
        ASSERT_EQ(u.x, unit_float(x));
        ASSERT_EQ(u.y, unit_float(y));
    }
}

TEST(Sampler, PureFunctionAndStreamsMatch) {
    for (SampleSequence seq : {SampleSequence::Sobol, SampleSequence::Independent}) {
        SampleStream stream(seq, 5, 77, 13);
        for (uint32_t pair = 0; pair < 20; ++pair) {
            EXPECT_EQ(stream.next_2d(), sample_2d(seq, 5, 77, 13, pair));
        }
        stream.seek(3);
        EXPECT_EQ(stream.next_2d(), sample_2d(seq, 5, 77, 13, 3));
        EXPECT_NE(sample_2d(seq, 5, 77, 13, 0), sample_2d(seq, 6, 77, 13, 0));
        EXPECT_NE(sample_2d(seq, 5, 77, 13, 0), sample_2d(seq, 5, 78, 13, 0));
    }
    EXPECT_EQ(unit_float(0xffffffffu), 1.0f - 0x1p-24f);
}

TEST(Warp, SinCosQuarterMatchesLibm) {
    double worst = 0.0;
    for (int k = -100000; k <= 100000; ++k) {
        float x = static_cast<float>(k) * (pi / 4.0f) / 100000.0f;
        Vec2 sc = sin_cos_quarter(x);
        worst = std::max({worst, std::abs(double(sc.x) - std::sin(double(x))),
                          std::abs(double(sc.y) - std::cos(double(x)))});
    }
    EXPECT_LT(worst, 2e-7);  // a few float ulps of values <= 1
}

TEST(Warp, ConcentricDiskIsShirleyAndChiusMap) {
    // The map as published: r = x, phi = pi/4 y/x where |x| > |y|, else r = y,
    // phi = pi/2 - pi/4 x/y; (r cos phi, r sin phi).
    for (uint32_t i = 0; i < 100000; ++i) {
        Vec2 u = sample_2d(SampleSequence::Independent, 1, i, 0, 0);
        double x = 2.0 * u.x - 1.0, y = 2.0 * u.y - 1.0;
        double r = std::abs(x) > std::abs(y) ? x : y;
        double phi =
            std::abs(x) > std::abs(y) ? 0.25 * M_PI * y / x : 0.5 * M_PI - 0.25 * M_PI * x / y;
        Vec2 d = square_to_concentric_disk(u);
        ASSERT_NEAR(d.x, r * std::cos(phi), 3e-7) << u.x << " " << u.y;
        ASSERT_NEAR(d.y, r * std::sin(phi), 3e-7) << u.x << " " << u.y;
    }
    EXPECT_EQ(square_to_concentric_disk(Vec2(0.5f, 0.5f)), Vec2(0.0f));
}

}  // namespace
}  // namespace illum
