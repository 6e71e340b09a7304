#include "scene/texture.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>

namespace illum::scene {

namespace {

// Beyond 2^24 consecutive floats are at least one whole repeat apart, so no position inside
// the texture is left to find; clamping there keeps s * width (<= 2^55) exact in int64.
constexpr float coord_limit = 16777216.0f;

float sanitize_coord(float s) {
    if (std::isnan(s)) return 0.0f;
    return std::clamp(s, -coord_limit, coord_limit);
}

// The wrap mode applied to an integer texel index (OpenGL 4.6, table 8.20, the integer form of
// 2.1's coordinate rules; the two differ only exactly on texel boundaries of mirrored copies).
inline int wrap_index(int64_t i, int size, TextureWrap wrap) {
    if (static_cast<uint64_t>(i) < static_cast<uint64_t>(size))
        return static_cast<int>(i);  // inside the texture: every mode keeps i
    switch (wrap) {
        case TextureWrap::Repeat: {
            int64_t m = i % size;
            return static_cast<int>(m < 0 ? m + size : m);
        }
        case TextureWrap::ClampToEdge: return i < 0 ? 0 : size - 1;
        case TextureWrap::MirroredRepeat: {
            // (size - 1) - mirror((i mod 2 size) - size), mirror(a) = a >= 0 ? a : -(1 + a).
            int64_t period = 2 * static_cast<int64_t>(size);
            int64_t m = i % period;
            if (m < 0) m += period;
            int64_t a = m - size;
            int64_t mirrored = a >= 0 ? a : -(1 + a);
            return static_cast<int>(size - 1 - mirrored);
        }
    }
    return 0;
}

// GL_NEAREST within one level: the texel containing (u, v) = (s * width, t * height).
inline Color sample_nearest(const TextureLevel& level, const TextureSampler& sampler, float s,
                            float t) {
    auto i = static_cast<int64_t>(std::floor(s * static_cast<float>(level.width)));
    auto j = static_cast<int64_t>(std::floor(t * static_cast<float>(level.height)));
    return level.at(wrap_index(i, level.width, sampler.wrap_s),
                    wrap_index(j, level.height, sampler.wrap_t));
}

// GL_LINEAR within one level: bilinear between the four texel centres around (u, v).
inline Color sample_linear(const TextureLevel& level, const TextureSampler& sampler, float s,
                           float t) {
    float x = s * static_cast<float>(level.width) - 0.5f;
    float y = t * static_cast<float>(level.height) - 0.5f;
    float fx = std::floor(x);
    float fy = std::floor(y);
    float alpha = x - fx;
    float beta = y - fy;
    auto i0 = static_cast<int64_t>(fx);
    auto j0 = static_cast<int64_t>(fy);
    int i0w = wrap_index(i0, level.width, sampler.wrap_s);
    int i1w = wrap_index(i0 + 1, level.width, sampler.wrap_s);
    int j0w = wrap_index(j0, level.height, sampler.wrap_t);
    int j1w = wrap_index(j0 + 1, level.height, sampler.wrap_t);
    return (1.0f - alpha) * (1.0f - beta) * level.at(i0w, j0w) +
           alpha * (1.0f - beta) * level.at(i1w, j0w) + (1.0f - alpha) * beta * level.at(i0w, j1w) +
           alpha * beta * level.at(i1w, j1w);
}

// Whether a filter's within-level part is GL_LINEAR (LINEAR, LINEAR_MIPMAP_*).
inline bool linear_within_level(TextureFilter filter) {
    return filter == TextureFilter::Linear || filter == TextureFilter::LinearMipmapNearest ||
           filter == TextureFilter::LinearMipmapLinear;
}

inline Color sample_level(const TextureLevel& level, const TextureSampler& sampler, bool linear,
                          float s, float t) {
    return linear ? sample_linear(level, sampler, s, t) : sample_nearest(level, sampler, s, t);
}

// The source texels one destination texel's footprint overlaps along one axis, with the
// overlap fractions (summing to 1). A footprint is at most 3 source texels wide (3 -> 1), so
// it touches at most 4.
struct Footprint {
    std::array<int, 4> source{};
    std::array<float, 4> weight{};
    int count = 0;
};

// Footprints for shrinking an axis of `from` texels to `to`. Exact integer arithmetic in units
// of 1 / to source texels: destination x covers [x * from, (x + 1) * from), source i covers
// [i * to, (i + 1) * to).
std::vector<Footprint> footprints(int from, int to) {
    std::vector<Footprint> out(static_cast<size_t>(to));
    for (int x = 0; x < to; ++x) {
        int64_t lo = static_cast<int64_t>(x) * from;
        int64_t hi = lo + from;
        Footprint& f = out[static_cast<size_t>(x)];
        for (int64_t i = lo / to; i * to < hi; ++i) {
            int64_t overlap = std::min(hi, (i + 1) * to) - std::max(lo, i * to);
            f.source[static_cast<size_t>(f.count)] = static_cast<int>(i);
            f.weight[static_cast<size_t>(f.count)] =
                static_cast<float>(static_cast<double>(overlap) / static_cast<double>(from));
            ++f.count;
        }
    }
    return out;
}

// The next mip level: the area-weighted box filter, separable (rows, then columns).
TextureLevel downsample(const TextureLevel& src) {
    int w = std::max(1, src.width / 2);
    int h = std::max(1, src.height / 2);
    std::vector<Footprint> fx = footprints(src.width, w);
    std::vector<Footprint> fy = footprints(src.height, h);

    std::vector<Color> rows(static_cast<size_t>(w) * static_cast<size_t>(src.height));
    for (int j = 0; j < src.height; ++j) {
        for (int x = 0; x < w; ++x) {
            const Footprint& f = fx[static_cast<size_t>(x)];
            Color sum(0.0f);
            for (int k = 0; k < f.count; ++k) {
                sum +=
                    f.weight[static_cast<size_t>(k)] * src.at(f.source[static_cast<size_t>(k)], j);
            }
            rows[static_cast<size_t>(j) * static_cast<size_t>(w) + static_cast<size_t>(x)] = sum;
        }
    }

    TextureLevel dst;
    dst.width = w;
    dst.height = h;
    dst.texels.resize(static_cast<size_t>(w) * static_cast<size_t>(h));
    for (int y = 0; y < h; ++y) {
        const Footprint& f = fy[static_cast<size_t>(y)];
        for (int x = 0; x < w; ++x) {
            Color sum(0.0f);
            for (int k = 0; k < f.count; ++k) {
                size_t row = static_cast<size_t>(f.source[static_cast<size_t>(k)]);
                sum += f.weight[static_cast<size_t>(k)] *
                       rows[row * static_cast<size_t>(w) + static_cast<size_t>(x)];
            }
            dst.texels[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)] =
                sum;
        }
    }
    return dst;
}

}  // namespace

Texture Texture::from_texels(std::string name, int width, int height, std::vector<Color> texels) {
    if (width < 1 || height < 1) {
        throw std::invalid_argument(
            fmt::format("texture '{}': size {}x{}; both must be >= 1", name, width, height));
    }
    size_t expected = static_cast<size_t>(width) * static_cast<size_t>(height);
    if (texels.size() != expected) {
        throw std::invalid_argument(fmt::format("texture '{}': {} texels for {}x{} (expected {})",
                                                name, texels.size(), width, height, expected));
    }
    Texture tex;
    tex.name = std::move(name);
    // floor(log2(max(w, h))) + 1 levels.
    int count = 1;
    for (int m = std::max(width, height); m > 1; m /= 2) ++count;
    tex.levels.reserve(static_cast<size_t>(count));
    tex.levels.push_back(TextureLevel{width, height, std::move(texels)});
    while (tex.levels.back().width > 1 || tex.levels.back().height > 1) {
        tex.levels.push_back(downsample(tex.levels.back()));
    }
    return tex;
}

float Texture::lod(Vec2 duv_dx, Vec2 duv_dy) const {
    Vec2 size(static_cast<float>(width()), static_cast<float>(height()));
    Vec2 dx = duv_dx * size;
    Vec2 dy = duv_dy * size;
    float rho =
        std::max(std::sqrt(dx.x * dx.x + dx.y * dx.y), std::sqrt(dy.x * dy.x + dy.y * dy.y));
    return std::log2(rho);  // log2(0) = -infinity: magnification
}

Color Texture::sample(const TextureSampler& sampler, Vec2 uv, float lambda) const {
    if (levels.empty()) return Color(0.0f);  // a default-constructed texture: nothing to read
    float s = sanitize_coord(uv.x);
    float t = sanitize_coord(uv.y);
    if (std::isnan(lambda)) lambda = 0.0f;

    const TextureFilter min = sampler.min_filter;
    float c = 0.0f;
    if (sampler.mag_filter == TextureFilter::Linear &&
        (min == TextureFilter::NearestMipmapNearest || min == TextureFilter::NearestMipmapLinear)) {
        c = 0.5f;  // so that the switch to minification is continuous (GL 2.1, 3.8.9)
    }
    if (lambda <= c) {
        return sample_level(levels[0], sampler, linear_within_level(sampler.mag_filter), s, t);
    }

    const bool linear = linear_within_level(min);
    const int q = max_level();
    switch (min) {
        case TextureFilter::Nearest:
        case TextureFilter::Linear: return sample_level(levels[0], sampler, linear, s, t);
        case TextureFilter::NearestMipmapNearest:
        case TextureFilter::LinearMipmapNearest: {
            // Clamped first so that an infinite lambda converts without overflow.
            float l = std::min(lambda, static_cast<float>(q) + 1.0f);
            int d = std::clamp(static_cast<int>(std::ceil(l + 0.5f)) - 1, 0, q);
            return sample_level(levels[static_cast<size_t>(d)], sampler, linear, s, t);
        }
        case TextureFilter::NearestMipmapLinear:
        case TextureFilter::LinearMipmapLinear: {
            if (lambda >= static_cast<float>(q)) {
                return sample_level(levels[static_cast<size_t>(q)], sampler, linear, s, t);
            }
            float fl = std::floor(lambda);  // lambda > c >= 0 here, so d1 >= 0
            int d1 = static_cast<int>(fl);
            float f = lambda - fl;
            Color t1 = sample_level(levels[static_cast<size_t>(d1)], sampler, linear, s, t);
            if (f == 0.0f) return t1;
            int d2 = std::min(d1 + 1, q);
            Color t2 = sample_level(levels[static_cast<size_t>(d2)], sampler, linear, s, t);
            return (1.0f - f) * t1 + f * t2;
        }
    }
    return Color(0.0f);
}

size_t Texture::memory_bytes() const {
    size_t bytes = sizeof(Texture) + name.capacity() + levels.capacity() * sizeof(TextureLevel);
    for (const TextureLevel& level : levels) bytes += level.texels.capacity() * sizeof(Color);
    return bytes;
}

}  // namespace illum::scene
