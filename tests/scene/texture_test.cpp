#include "scene/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace illum;
using namespace illum::scene;

namespace {

constexpr float inf = std::numeric_limits<float>::infinity();
constexpr float not_a_number = std::numeric_limits<float>::quiet_NaN();

// A texture whose texel (i, j) is grey values[j * width + i].
Texture grey_texture(int width, int height, const std::vector<float>& values) {
    std::vector<Color> texels;
    for (float v : values) texels.emplace_back(v);
    return Texture::from_texels("grey", width, height, texels);
}

// A texture built by hand, not by from_texels: level k has the sizes OpenGL gives it and the
// constant grey value k, so a sample tells which level (or blend of levels) was read.
Texture level_index_texture(int size) {
    Texture tex;
    tex.name = "levels";
    int w = size, h = size;
    for (int k = 0;; ++k) {
        tex.levels.push_back(
            TextureLevel{w, h,
                         std::vector<Color>(static_cast<size_t>(w) * static_cast<size_t>(h),
                                            Color(static_cast<float>(k)))});
        if (w == 1 && h == 1) break;
        w = std::max(1, w / 2);
        h = std::max(1, h / 2);
    }
    return tex;
}

TextureSampler sampler(TextureFilter min, TextureFilter mag,
                       TextureWrap wrap = TextureWrap::Repeat) {
    TextureSampler s;
    s.min_filter = min;
    s.mag_filter = mag;
    s.wrap_s = wrap;
    s.wrap_t = wrap;
    return s;
}

const TextureSampler nearest = sampler(TextureFilter::Nearest, TextureFilter::Nearest);
const TextureSampler linear = sampler(TextureFilter::Linear, TextureFilter::Linear);

// Magnification (lambda = 0, c = 0 for these samplers): level 0 with the mag filter.
float grey_at(const Texture& tex, const TextureSampler& s, float u, float v, float lambda = 0.0f) {
    Color c = tex.sample(s, Vec2(u, v), lambda);
    EXPECT_EQ(c.x, c.y);
    EXPECT_EQ(c.x, c.z);
    return c.x;
}

float level_mean(const TextureLevel& level) {
    double sum = 0.0;
    for (const Color& c : level.texels) sum += c.x;
    return static_cast<float>(sum / static_cast<double>(level.texels.size()));
}

}  // namespace

TEST(Texture, NamesRoundTrip) {
    for (std::string_view name : enum_names<TextureWrap>()) {
        ASSERT_TRUE(parse_enum<TextureWrap>(name)) << name;
        EXPECT_EQ(to_string(*parse_enum<TextureWrap>(name)), name);
    }
    for (std::string_view name : enum_names<TextureFilter>()) {
        ASSERT_TRUE(parse_enum<TextureFilter>(name)) << name;
        EXPECT_EQ(to_string(*parse_enum<TextureFilter>(name)), name);
    }
    for (std::string_view name : enum_names<ColorSpace>()) {
        ASSERT_TRUE(parse_enum<ColorSpace>(name)) << name;
        EXPECT_EQ(to_string(*parse_enum<ColorSpace>(name)), name);
    }
    EXPECT_EQ(parse_enum<TextureWrap>("clamp"), TextureWrap::ClampToEdge);
    EXPECT_EQ(parse_enum<TextureFilter>("linear_mipmap_nearest"),
              TextureFilter::LinearMipmapNearest);
    EXPECT_EQ(parse_enum<ColorSpace>("srgb"), ColorSpace::Srgb);
    EXPECT_FALSE(parse_enum<TextureWrap>("Repeat"));
    EXPECT_FALSE(parse_enum<TextureWrap>("clamp_to_edge"));
    EXPECT_FALSE(parse_enum<TextureFilter>("trilinear"));
    EXPECT_FALSE(parse_enum<ColorSpace>("sRGB"));
    EXPECT_FALSE(uses_mipmaps(TextureFilter::Nearest));
    EXPECT_FALSE(uses_mipmaps(TextureFilter::Linear));
    EXPECT_TRUE(uses_mipmaps(TextureFilter::NearestMipmapNearest));
    EXPECT_TRUE(uses_mipmaps(TextureFilter::LinearMipmapNearest));
    EXPECT_TRUE(uses_mipmaps(TextureFilter::NearestMipmapLinear));
    EXPECT_TRUE(uses_mipmaps(TextureFilter::LinearMipmapLinear));
}

TEST(Texture, SrgbToLinear) {
    EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
    EXPECT_NEAR(srgb_to_linear(1.0f), 1.0f, 1e-6f);
    // ((0.5 + 0.055) / 1.055)^2.4 = 0.526066^2.4 = exp(2.4 * -0.642330) = 0.214041
    EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5f);
    // The linear segment: c / 12.92 up to 0.04045.
    EXPECT_NEAR(srgb_to_linear(0.02f), 0.02f / 12.92f, 1e-9f);
    EXPECT_NEAR(srgb_to_linear(0.04045f), 0.0031308f, 1e-7f);
    // The two pieces meet there: (0.0955 / 1.055)^2.4 = 0.0031308 too.
    EXPECT_NEAR(srgb_to_linear(0.04046f), 0.0031308f, 1e-6f);
}

TEST(Texture, MipChainHasOpenGLsLevelSizes) {
    auto sizes = [](int w, int h) {
        std::vector<std::pair<int, int>> out;
        Texture tex =
            Texture::from_texels("t", w, h, std::vector<Color>(size_t(w) * h, Color(0.5f)));
        for (const TextureLevel& l : tex.levels) {
            EXPECT_EQ(l.texels.size(), size_t(l.width) * size_t(l.height));
            out.emplace_back(l.width, l.height);
        }
        return out;
    };
    using Sizes = std::vector<std::pair<int, int>>;
    EXPECT_EQ(sizes(8, 8), (Sizes{{8, 8}, {4, 4}, {2, 2}, {1, 1}}));
    EXPECT_EQ(sizes(5, 3), (Sizes{{5, 3}, {2, 1}, {1, 1}}));
    EXPECT_EQ(sizes(1, 1), (Sizes{{1, 1}}));
    EXPECT_EQ(sizes(1, 4), (Sizes{{1, 4}, {1, 2}, {1, 1}}));
    EXPECT_EQ(sizes(7, 2), (Sizes{{7, 2}, {3, 1}, {1, 1}}));
    Texture tex = Texture::from_texels("t", 8, 8, std::vector<Color>(64, Color(0.5f)));
    EXPECT_EQ(tex.width(), 8);
    EXPECT_EQ(tex.height(), 8);
    EXPECT_EQ(tex.max_level(), 3);
    EXPECT_EQ(tex.name, "t");
}

TEST(Texture, FromTexelsRejectsBadSizes) {
    EXPECT_THROW(Texture::from_texels("t", 0, 1, {}), std::invalid_argument);
    EXPECT_THROW(Texture::from_texels("t", 1, -1, {Color(0)}), std::invalid_argument);
    EXPECT_THROW(Texture::from_texels("t", 2, 2, std::vector<Color>(3)), std::invalid_argument);
    EXPECT_THROW(Texture::from_texels("t", 2, 2, std::vector<Color>(5)), std::invalid_argument);
}

TEST(Texture, LevelOneOfATwoByTwoIsTheMean) {
    Texture tex = Texture::from_texels(
        "t", 2, 2, {Color(1, 0, 4), Color(2, 0, 4), Color(3, 8, 4), Color(6, 0, 4)});
    ASSERT_EQ(tex.levels.size(), 2u);
    // (1 + 2 + 3 + 6) / 4 = 3, (0 + 0 + 8 + 0) / 4 = 2, 4.
    EXPECT_EQ(tex.levels[1].texels[0], Color(3, 2, 4));
}

TEST(Texture, OddSizesAverageTheirExactFootprints) {
    // 5x3, texel (i, j) = i + 10 j; the mean is 2 + 10 * 1 = 12.
    std::vector<float> values;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 5; ++i) values.push_back(static_cast<float>(i + 10 * j));
    Texture tex = grey_texture(5, 3, values);
    ASSERT_EQ(tex.levels.size(), 3u);
    // Level 1 is 2x1: texel 0 covers columns [0, 2.5) = 0, 1 and half of 2: (0 + 1 + 0.5 * 2)
    // / 2.5 = 0.8; texel 1 covers [2.5, 5): (0.5 * 2 + 3 + 4) / 2.5 = 3.2. The one row covers
    // all three rows, whose mean adds 10.
    EXPECT_NEAR(tex.levels[1].texels[0].x, 10.8f, 1e-5f);
    EXPECT_NEAR(tex.levels[1].texels[1].x, 13.2f, 1e-5f);
    EXPECT_NEAR(tex.levels[2].texels[0].x, 12.0f, 1e-5f);

    // 3 -> 1 weights each texel 1/3.
    Texture three = grey_texture(3, 1, {3, 6, 30});
    EXPECT_NEAR(three.levels[1].texels[0].x, 13.0f, 1e-5f);
}

TEST(Texture, EveryLevelKeepsTheMeanColour) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> dist(0.0f, 1.0f);
    for (auto [w, h] : {std::pair{7, 5}, std::pair{13, 1}, std::pair{9, 16}, std::pair{3, 3}}) {
        std::vector<float> values(static_cast<size_t>(w * h));
        for (float& v : values) v = dist(rng);
        Texture tex = grey_texture(w, h, values);
        float mean = level_mean(tex.levels[0]);
        for (size_t k = 1; k < tex.levels.size(); ++k) {
            EXPECT_NEAR(level_mean(tex.levels[k]), mean, 1e-5f) << w << "x" << h << " level " << k;
        }
    }
}

TEST(Texture, NearestAndLinearReturnTheTexelAtItsCentre) {
    // 4x2: texel (i, j) = i + 4 j. Centres at s = (i + 0.5) / 4, t = (j + 0.5) / 2, exact in
    // binary floating point.
    Texture tex = grey_texture(4, 2, {0, 1, 2, 3, 4, 5, 6, 7});
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 4; ++i) {
            float s = (static_cast<float>(i) + 0.5f) / 4.0f;
            float t = (static_cast<float>(j) + 0.5f) / 2.0f;
            float want = static_cast<float>(i + 4 * j);
            EXPECT_EQ(grey_at(tex, nearest, s, t), want);
            EXPECT_EQ(grey_at(tex, linear, s, t), want);
        }
    }
    // Nearest anywhere inside a texel: s = 0.3 -> u = 1.2 -> column 1; t = 0.9 -> v = 1.8 -> row 1.
    EXPECT_EQ(grey_at(tex, nearest, 0.3f, 0.9f), 5.0f);
}

TEST(Texture, RowZeroIsTheBottomOfTheImage) {
    // t = 0.25 is in row 0, t = 0.75 in row 1.
    Texture tex = grey_texture(1, 2, {10, 20});
    EXPECT_EQ(grey_at(tex, nearest, 0.5f, 0.25f), 10.0f);
    EXPECT_EQ(grey_at(tex, nearest, 0.5f, 0.75f), 20.0f);
}

TEST(Texture, LinearBetweenTwoTexelCentresIsTheirMean) {
    Texture tex = grey_texture(4, 1, {0, 1, 2, 3});
    // s = 0.5 -> u - 0.5 = 1.5: texels 1 and 2 with alpha = 0.5.
    EXPECT_EQ(grey_at(tex, linear, 0.5f, 0.5f), 1.5f);
    // s = 0.4375 -> u - 0.5 = 1.25: 0.75 * 1 + 0.25 * 2.
    EXPECT_EQ(grey_at(tex, linear, 0.4375f, 0.5f), 1.25f);
    // In t on a 1x2: t = 0.5 -> v - 0.5 = 0.5, rows 0 and 1.
    Texture column = grey_texture(1, 2, {10, 20});
    TextureSampler clamp =
        sampler(TextureFilter::Linear, TextureFilter::Linear, TextureWrap::ClampToEdge);
    EXPECT_EQ(grey_at(column, clamp, 0.5f, 0.5f), 15.0f);
    // Bilinear in both: the centre of a 2x2 is the mean of all four.
    Texture square = grey_texture(2, 2, {1, 2, 3, 6});
    EXPECT_EQ(grey_at(square, clamp, 0.5f, 0.5f), 3.0f);
}

TEST(Texture, NearestWrapModes) {
    // Width 3, texels 0 1 2; u = 3 s, i = floor(u).
    Texture tex = grey_texture(3, 1, {0, 1, 2});
    struct Case {
        float s;
        float repeat, clamp, mirrored;
    };
    // Mirrored repeat reads ... 2 1 0 | 0 1 2 | 2 1 0 | 0 1 2 ...
    const Case cases[] = {
        {-0.25f, 2, 0, 0},  // u = -0.75, i = -1: 2 (mod 3), clamp 0, first mirrored copy 0
        {1.25f, 0, 2, 2},   // u = 3.75, i = 3: 0, clamp 2, mirrored copy starts with 2
        {1.75f, 2, 2, 0},   // u = 5.25, i = 5
        {2.25f, 0, 2, 0},   // u = 6.75, i = 6: third copy, unmirrored again
        {-1.25f, 2, 0, 2},  // u = -3.75, i = -4: -4 mod 3 = 2; second copy left, unmirrored
        {-0.9f, 0, 0, 2},   // u = -2.7, i = -3
    };
    for (const Case& c : cases) {
        SCOPED_TRACE("s = " + std::to_string(c.s));
        EXPECT_EQ(
            grey_at(tex,
                    sampler(TextureFilter::Nearest, TextureFilter::Nearest, TextureWrap::Repeat),
                    c.s, 0.5f),
            c.repeat);
        EXPECT_EQ(grey_at(tex,
                          sampler(TextureFilter::Nearest, TextureFilter::Nearest,
                                  TextureWrap::ClampToEdge),
                          c.s, 0.5f),
                  c.clamp);
        EXPECT_EQ(grey_at(tex,
                          sampler(TextureFilter::Nearest, TextureFilter::Nearest,
                                  TextureWrap::MirroredRepeat),
                          c.s, 0.5f),
                  c.mirrored);
    }
    // s = 1 is the last texel when clamped (GL 2.1's i = 2^n - 1 at s = 1), the first repeated.
    EXPECT_EQ(
        grey_at(tex,
                sampler(TextureFilter::Nearest, TextureFilter::Nearest, TextureWrap::ClampToEdge),
                1.0f, 0.5f),
        2.0f);
    EXPECT_EQ(grey_at(tex, nearest, 1.0f, 0.5f), 0.0f);
}

TEST(Texture, WrapSAndWrapTAreIndependent) {
    // 1 wide, 3 high: t = 1.25 -> v = 3.75, j = 3.
    Texture tex = grey_texture(1, 3, {0, 1, 2});
    TextureSampler s = nearest;
    s.wrap_s = TextureWrap::ClampToEdge;
    s.wrap_t = TextureWrap::MirroredRepeat;
    EXPECT_EQ(grey_at(tex, s, 0.5f, 1.25f), 2.0f);
    s.wrap_t = TextureWrap::Repeat;
    s.wrap_s = TextureWrap::MirroredRepeat;
    EXPECT_EQ(grey_at(tex, s, 0.5f, 1.25f), 0.0f);
    s.wrap_t = TextureWrap::ClampToEdge;
    EXPECT_EQ(grey_at(tex, s, 0.5f, 1.25f), 2.0f);
}

TEST(Texture, BilinearBlendsAcrossTheRepeatSeamButNotWhenClamped) {
    Texture tex = grey_texture(4, 1, {0, 1, 2, 3});
    TextureSampler repeat = linear;
    TextureSampler clamp =
        sampler(TextureFilter::Linear, TextureFilter::Linear, TextureWrap::ClampToEdge);
    TextureSampler mirrored =
        sampler(TextureFilter::Linear, TextureFilter::Linear, TextureWrap::MirroredRepeat);
    // s = 0: u - 0.5 = -0.5, i0 = -1 (texel 3 repeated, 0 clamped or mirrored), i1 = 0, alpha 0.5.
    EXPECT_EQ(grey_at(tex, repeat, 0.0f, 0.5f), 1.5f);
    EXPECT_EQ(grey_at(tex, clamp, 0.0f, 0.5f), 0.0f);
    EXPECT_EQ(grey_at(tex, mirrored, 0.0f, 0.5f), 0.0f);
    // s = 1: i0 = 3, i1 = 4 (texel 0 repeated, 3 clamped or mirrored).
    EXPECT_EQ(grey_at(tex, repeat, 1.0f, 0.5f), 1.5f);
    EXPECT_EQ(grey_at(tex, clamp, 1.0f, 0.5f), 3.0f);
    EXPECT_EQ(grey_at(tex, mirrored, 1.0f, 0.5f), 3.0f);
    // s = 1/16: u - 0.5 = -0.25, alpha = 0.75: 0.25 * texel 3 + 0.75 * texel 0.
    EXPECT_EQ(grey_at(tex, repeat, 0.0625f, 0.5f), 0.75f);
    EXPECT_EQ(grey_at(tex, clamp, 0.0625f, 0.5f), 0.0f);
}

TEST(Texture, LodIsLog2OfTheLargerFootprint) {
    Texture tex = Texture::from_texels("t", 16, 16, std::vector<Color>(256, Color(0)));
    const float texel = 1.0f / 16.0f;
    EXPECT_EQ(tex.lod(Vec2(texel, 0), Vec2(0, texel)), 0.0f);  // one texel per pixel
    EXPECT_EQ(tex.lod(Vec2(4 * texel, 0), Vec2(0, 4 * texel)), 2.0f);
    EXPECT_EQ(tex.lod(Vec2(0.5f * texel, 0), Vec2(0, 0.5f * texel)), -1.0f);
    // Anisotropic: x covers 1 texel, y covers 4: the max, 4 -> 2.
    EXPECT_EQ(tex.lod(Vec2(texel, 0), Vec2(0, 4 * texel)), 2.0f);
    EXPECT_EQ(tex.lod(Vec2(0, 8 * texel), Vec2(texel, 0)), 3.0f);
    // A diagonal footprint (3, 4) texels long: |(3, 4)| = 5.
    EXPECT_NEAR(tex.lod(Vec2(3 * texel, 4 * texel), Vec2(0, 0)), std::log2(5.0f), 1e-6f);
    // A constant uv: rho = 0, lambda = -infinity (magnification).
    EXPECT_EQ(tex.lod(Vec2(0, 0), Vec2(0, 0)), -inf);

    // u scales by the width, v by the height: on 8x32, dv/dy = 2/32 is 2 texels -> 1, and
    // du/dx = 2/32 is half a texel -> -1, du/dx = 1/32 a quarter -> -2.
    Texture wide = Texture::from_texels("t", 8, 32, std::vector<Color>(256, Color(0)));
    EXPECT_EQ(wide.lod(Vec2(2.0f / 32.0f, 0), Vec2(0, 2.0f / 32.0f)), 1.0f);
    EXPECT_EQ(wide.lod(Vec2(2.0f / 32.0f, 0), Vec2(0, 0)), -1.0f);
    EXPECT_EQ(wide.lod(Vec2(1.0f / 32.0f, 0), Vec2(0, 0)), -2.0f);
}

TEST(Texture, NearestMipmapNearestPicksTheNearestLevel) {
    Texture tex = level_index_texture(8);  // levels 0..3
    ASSERT_EQ(tex.max_level(), 3);
    // mag Nearest: c = 0, so every lambda > 0 is minification. d = ceil(lambda + 1/2) - 1.
    TextureSampler s = sampler(TextureFilter::NearestMipmapNearest, TextureFilter::Nearest);
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 0.4f), 0.0f);   // ceil(0.9) - 1 = 0
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 0.5f), 0.0f);   // ceil(1.0) - 1 = 0
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 0.6f), 1.0f);   // ceil(1.1) - 1 = 1
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 1.49f), 1.0f);  // ceil(1.99) - 1 = 1
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 1.51f), 2.0f);  // ceil(2.01) - 1 = 2
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 3.4f), 3.0f);
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 3.6f), 3.0f);  // clamped to q = 3
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 1000.0f), 3.0f);
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, inf), 3.0f);
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, -inf), 0.0f);  // magnification
    s.min_filter = TextureFilter::LinearMipmapNearest;
    EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 1.51f), 2.0f);
}

TEST(Texture, MipmapLinearBlendsTheTwoNearestLevels) {
    Texture tex = level_index_texture(8);
    for (TextureFilter min :
         {TextureFilter::NearestMipmapLinear, TextureFilter::LinearMipmapLinear}) {
        TextureSampler s = sampler(min, TextureFilter::Nearest);
        SCOPED_TRACE(to_string(min));
        // (1 - frac) * level floor(lambda) + frac * level floor(lambda) + 1.
        EXPECT_FLOAT_EQ(grey_at(tex, s, 0.3f, 0.3f, 1.5f), 1.5f);
        EXPECT_FLOAT_EQ(grey_at(tex, s, 0.3f, 0.3f, 0.25f), 0.25f);
        EXPECT_FLOAT_EQ(grey_at(tex, s, 0.3f, 0.3f, 2.75f), 2.75f);
        EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 2.0f), 2.0f);
        // lambda >= q: both levels are q.
        EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 3.0f), 3.0f);
        EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, 3.5f), 3.0f);
        EXPECT_EQ(grey_at(tex, s, 0.3f, 0.3f, inf), 3.0f);
    }
    // Non-mipmap minification filters read level 0 whatever lambda is.
    EXPECT_EQ(grey_at(tex, nearest, 0.3f, 0.3f, 2.5f), 0.0f);
    EXPECT_EQ(grey_at(tex, linear, 0.3f, 0.3f, 2.5f), 0.0f);
}

TEST(Texture, TrilinearAtOneAndAHalfIsTheMeanOfLevelOneAndTwo) {
    // 4x4: left half 0, right half 1. Level 1 (2x2): left column 0, right 1. Level 2: 0.5.
    Texture tex = grey_texture(4, 4, {0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1});
    TextureSampler s =
        sampler(TextureFilter::LinearMipmapLinear, TextureFilter::Linear, TextureWrap::ClampToEdge);
    // (0.25, 0.25) is the centre of level 1's texel (0, 0): 0; level 2: 0.5.
    EXPECT_FLOAT_EQ(grey_at(tex, s, 0.25f, 0.25f, 1.5f), 0.5f * 0.0f + 0.5f * 0.5f);
    // (0.5, 0.5): level 1 bilinear between the columns, 0.5; level 2: 0.5.
    EXPECT_FLOAT_EQ(grey_at(tex, s, 0.5f, 0.5f, 1.5f), 0.5f);
    // (0.625, 0.5): level 1 u - 0.5 = 0.75, 0.25 * 0 + 0.75 * 1; level 2 0.5; mean 0.625.
    EXPECT_FLOAT_EQ(grey_at(tex, s, 0.625f, 0.5f, 1.5f), 0.625f);
    // NEAREST_MIPMAP_LINEAR at 1.25 at (0.6, 0.5): level 1 nearest column 1 (u = 1.2) = 1,
    // level 2 0.5: 0.75 * 1 + 0.25 * 0.5.
    s.min_filter = TextureFilter::NearestMipmapLinear;
    EXPECT_FLOAT_EQ(grey_at(tex, s, 0.6f, 0.5f, 1.25f), 0.875f);
}

TEST(Texture, MagnificationThresholdIsOneHalfOnlyForLinearMagWithNearestMipmaps) {
    Texture tex = level_index_texture(8);
    // c = 0.5: at lambda 0.4 this is magnification, level 0.
    EXPECT_EQ(grey_at(tex, sampler(TextureFilter::NearestMipmapLinear, TextureFilter::Linear), 0.3f,
                      0.3f, 0.4f),
              0.0f);
    EXPECT_EQ(grey_at(tex, sampler(TextureFilter::NearestMipmapNearest, TextureFilter::Linear),
                      0.3f, 0.3f, 0.5f),
              0.0f);
    // Above c it is minification: 0.6 -> 0.4 * level 0 + 0.6 * level 1.
    EXPECT_FLOAT_EQ(grey_at(tex, sampler(TextureFilter::NearestMipmapLinear, TextureFilter::Linear),
                            0.3f, 0.3f, 0.6f),
                    0.6f);
    // c = 0 otherwise: 0.4 is minification, 0.6 * level 0 + 0.4 * level 1.
    EXPECT_FLOAT_EQ(grey_at(tex, sampler(TextureFilter::LinearMipmapLinear, TextureFilter::Linear),
                            0.3f, 0.3f, 0.4f),
                    0.4f);
    EXPECT_FLOAT_EQ(
        grey_at(tex, sampler(TextureFilter::NearestMipmapLinear, TextureFilter::Nearest), 0.3f,
                0.3f, 0.4f),
        0.4f);

    // Which filter applies on each side: a 2x1 level 0 of 0 and 1, sampled at s = 0.375
    // (u - 0.5 = 0.25): nearest gives 0, linear 0.25.
    Texture two = grey_texture(2, 1, {0, 1});
    TextureSampler s =
        sampler(TextureFilter::Linear, TextureFilter::Nearest, TextureWrap::ClampToEdge);
    EXPECT_EQ(grey_at(two, s, 0.375f, 0.5f, 0.0f), 0.0f);   // lambda <= 0: mag, nearest
    EXPECT_EQ(grey_at(two, s, 0.375f, 0.5f, 0.1f), 0.25f);  // lambda > 0: min, linear
}

TEST(Texture, SampleWithDerivativesUsesTheLod) {
    Texture tex = level_index_texture(16);  // levels 0..4
    TextureSampler s = sampler(TextureFilter::NearestMipmapNearest, TextureFilter::Nearest);
    // 4 texels per pixel: lambda 2.
    EXPECT_EQ(tex.sample(s, Vec2(0.3f, 0.3f), Vec2(4.0f / 16.0f, 0), Vec2(0, 1.0f / 16.0f)).x,
              2.0f);
    // Constant uv: magnification, level 0.
    EXPECT_EQ(tex.sample(s, Vec2(0.3f, 0.3f), Vec2(0, 0), Vec2(0, 0)).x, 0.0f);
}

TEST(Texture, NonFiniteAndHugeInputsAreSafe) {
    Texture tex = grey_texture(3, 2, {1, 2, 3, 4, 5, 6});
    // NaN coordinates count as 0: nearest reads texel (0, 0).
    EXPECT_EQ(grey_at(tex, nearest, not_a_number, not_a_number), 1.0f);
    for (TextureWrap wrap :
         {TextureWrap::Repeat, TextureWrap::ClampToEdge, TextureWrap::MirroredRepeat}) {
        for (TextureFilter f :
             {TextureFilter::Nearest, TextureFilter::Linear, TextureFilter::LinearMipmapLinear}) {
            TextureSampler s = sampler(f, TextureFilter::Linear, wrap);
            for (float u : {not_a_number, inf, -inf, 1e30f, -1e30f, 3e9f, -16777217.0f}) {
                for (float lambda : {not_a_number, inf, -inf, 0.7f}) {
                    Color c = tex.sample(s, Vec2(u, 0.25f), lambda);
                    EXPECT_TRUE(is_finite(c)) << to_string(wrap) << " " << u << " " << lambda;
                    EXPECT_GE(c.x, 1.0f);
                    EXPECT_LE(c.x, 6.0f);
                }
            }
        }
    }
    // Non-finite derivatives.
    Color c = tex.sample(TextureSampler{}, Vec2(0.5f, 0.5f), Vec2(not_a_number, 0), Vec2(inf, 0));
    EXPECT_TRUE(is_finite(c));
    // A default-constructed texture has no levels: black, not a crash.
    EXPECT_EQ(Texture{}.sample(TextureSampler{}, Vec2(0.5f), 0.0f), Color(0));
}

TEST(Texture, MemoryBytesCountsEveryLevel) {
    // 4x4 + 2x2 + 1x1 = 21 texels of 12 bytes.
    Texture tex = Texture::from_texels("t", 4, 4, std::vector<Color>(16, Color(0)));
    EXPECT_GE(tex.memory_bytes(), 21 * sizeof(Color));
    EXPECT_LT(tex.memory_bytes(), 21 * sizeof(Color) + 1024);
}
