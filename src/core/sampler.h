// Sample values for Monte Carlo integration: a pure function of (seed, pixel, sample index,
// dimension), so that an image does not depend on how pixels are split between threads.
//
// The default sequence is Owen-scrambled Sobol with hash-based shuffling (Burley 2020,
// "Practical Hash-based Owen Scrambling", JCGT 9(4)), used as pbrt-v4's "padded" Sobol sampler
// does: dimensions come in pairs; pair k of pixel p uses the first two Sobol dimensions
//   (x, y) = owen(sobol_0(j), h_x), owen(sobol_1(j), h_y),   j = owen_index(i, h)
// with h = hash(hash(seed, p), k) and i the sample index. The shuffle j of the index is itself a
// nested uniform (Owen) scramble, which maps every aligned block of 2^m indices onto another
// aligned block: the first 2^m samples of a pixel form a (0, m, 2)-net in every pair, for any
// m, so progressive rendering keeps the stratification at every power of two. Different pairs
// and pixels get independent shuffles and scrambles (no correlation between dimensions).
//
// The alternative, `Independent`, hashes (seed, pixel, sample, dimension) straight into a
// uniform number (a counter-based generator, like Philox): plain Monte Carlo, 1/sqrt(N).
//
// Numbers are in [0, 1): 24 random bits, (x >> 8) * 2^-24, never 1.
#pragma once

#include "core/enum_names.h"
#include "core/math.h"

#include <bit>
#include <cstdint>
#include <string>

namespace illum {

/// A strong 32-bit integer hash (Chris Wellons' "lowbias32", bias ~0.17).
inline constexpr uint32_t hash_u32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/// Hash of several words, order-sensitive.
inline constexpr uint32_t hash_u32(uint32_t a, uint32_t b) {
    return hash_u32(a ^ hash_u32(b + 0x9e3779b9u));
}
inline constexpr uint32_t hash_u32(uint32_t a, uint32_t b, uint32_t c) {
    return hash_u32(a, hash_u32(b, c));
}

inline constexpr uint32_t reverse_bits(uint32_t x) {
    x = __builtin_bswap32(x);  // bytes, then bits within each byte (no std::byteswap in C++20)
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    return x;
}

/// A bijection of 32-bit words in which output bit b depends only on input bits <= b: applied
/// to bit-reversed numbers it is an Owen scramble (Laine and Karras 2011; the constants are
/// Nathan Vegdahl's improved version of Burley's, 2021).
inline constexpr uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

/// Owen scrambling (base 2) of a 32-bit fixed-point number in [0, 1).
inline constexpr uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

/// Sobol dimension 0 (the van der Corput sequence), 32-bit fixed point.
inline constexpr uint32_t sobol_0(uint32_t index) { return reverse_bits(index); }

namespace detail {
/// Sobol dimension 1's direction numbers (primitive polynomial x + 1): v_0 = 2^31,
/// v_k = v_{k-1} ^ (v_{k-1} >> 1).
inline constexpr uint32_t sobol_1_direction(int k) {
    uint32_t v = 1u << 31;
    for (int i = 0; i < k; ++i) v ^= v >> 1;
    return v;
}
/// sobol_1 is linear over GF(2) in the index bits: one table of 256 XOR-sums per index byte
/// (4 KiB, stays in L1), instead of 32 data-dependent branches.
struct Sobol1Tables {
    uint32_t t[4][256];
};
inline constexpr Sobol1Tables make_sobol_1_tables() {
    Sobol1Tables tables{};
    for (int b = 0; b < 4; ++b) {
        for (int byte = 0; byte < 256; ++byte) {
            uint32_t r = 0;
            for (int bit = 0; bit < 8; ++bit) {
                if (byte & (1 << bit)) r ^= sobol_1_direction(8 * b + bit);
            }
            tables.t[b][byte] = r;
        }
    }
    return tables;
}
inline constexpr Sobol1Tables sobol_1_tables = make_sobol_1_tables();
/// reverse_bits(sobol_1(j)) per byte of j (reversal is linear over GF(2) too), for the Owen
/// scramble that works on reversed numbers.
inline constexpr Sobol1Tables make_sobol_1_reversed_tables() {
    Sobol1Tables tables = make_sobol_1_tables();
    for (auto& row : tables.t) {
        for (uint32_t& v : row) v = reverse_bits(v);
    }
    return tables;
}
inline constexpr Sobol1Tables sobol_1_reversed_tables = make_sobol_1_reversed_tables();
}  // namespace detail

/// Sobol dimension 1 (primitive polynomial x + 1: direction numbers v_k = v_{k-1} ^ v_{k-1}/2).
inline constexpr uint32_t sobol_1(uint32_t index) {
    const auto& t = detail::sobol_1_tables.t;
    return t[0][index & 0xffu] ^ t[1][(index >> 8) & 0xffu] ^ t[2][(index >> 16) & 0xffu] ^
           t[3][index >> 24];
}

/// 32-bit fixed point -> float in [0, 1) with 24 bits (exactly representable, never 1).
inline constexpr float unit_float(uint32_t x) { return static_cast<float>(x >> 8) * 0x1p-24f; }

enum class SampleSequence {
    Sobol,        ///< Owen-scrambled, shuffled Sobol (the default)
    Independent,  ///< hashed counter: independent uniform numbers
};
inline constexpr EnumName<SampleSequence> sample_sequence_names[] = {
    {"sobol", SampleSequence::Sobol},
    {"independent", SampleSequence::Independent},
};
constexpr EnumTable<SampleSequence> names_of(SampleSequence) { return sample_sequence_names; }
inline std::string to_string(SampleSequence value) { return std::string(enum_name(value)); }

/// The path tracer's pixel filter (trace/film.h samples it).
enum class PixelFilter { Box, Tent, Gaussian };
inline constexpr EnumName<PixelFilter> pixel_filter_names[] = {
    {"box", PixelFilter::Box},
    {"tent", PixelFilter::Tent},
    {"gaussian", PixelFilter::Gaussian},
};
constexpr EnumTable<PixelFilter> names_of(PixelFilter) { return pixel_filter_names; }
inline std::string to_string(PixelFilter value) { return std::string(enum_name(value)); }

/// The per-(seed, pixel) hash that sample_2d_hashed starts from.
inline constexpr uint32_t pixel_hash(uint32_t seed, uint32_t pixel) {
    return hash_u32(seed, pixel);
}

/// The three scrambling seeds of one dimension pair of one pixel: h shuffles the sample index,
/// hx and hy scramble the two coordinates. A function of (pixel hash, pair) only, so a pixel's
/// samples can share them (PixelSeeds).
struct PairSeeds {
    uint32_t h, hx, hy;  // no initialisers: PixelSeeds' array is filled on demand
};
inline constexpr PairSeeds pair_seeds(uint32_t pixel_hash, uint32_t pair) {
    uint32_t h = hash_u32(pixel_hash, pair);
    return {h, hash_u32(h ^ 0xa511e9b3u), hash_u32(h ^ 0x63d83595u)};
}

/// Dimension pair of a sample from its pair's seeds and the bit-reversed sample index.
///
/// Sobol: with LK = laine_karras_permutation and rev = reverse_bits, the shuffled index is
/// j = rev(LK(rev(i), h)); x = rev(LK(rev(sobol_0(j)), h_x)) = rev(LK(j, h_x)) since
/// sobol_0 = rev; y = rev(LK(rev(sobol_1(j)), h_y)) with rev(sobol_1(.)) tabulated. The same
/// values as the textbook composition (nested_uniform_scramble), with reversals cancelled.
inline Vec2 sample_2d_seeded(SampleSequence sequence, const PairSeeds& seeds,
                             uint32_t reversed_index) {
    if (sequence == SampleSequence::Independent) {
        uint32_t a = hash_u32(seeds.h, reversed_index);
        return {unit_float(a), unit_float(hash_u32(a ^ 0x68e31da4u))};
    }
    uint32_t j = reverse_bits(laine_karras_permutation(reversed_index, seeds.h));
    uint32_t x = reverse_bits(laine_karras_permutation(j, seeds.hx));
    const auto& t = detail::sobol_1_reversed_tables.t;
    uint32_t y_rev =
        t[0][j & 0xffu] ^ t[1][(j >> 8) & 0xffu] ^ t[2][(j >> 16) & 0xffu] ^ t[3][j >> 24];
    uint32_t y = reverse_bits(laine_karras_permutation(y_rev, seeds.hy));
    return {unit_float(x), unit_float(y)};
}

/// Dimension pair `pair` of sample `index`, from the pixel's hash (pixel_hash) and the
/// bit-reversed index (reverse_bits(index), computed once per sample by SampleStream).
inline Vec2 sample_2d_reversed(SampleSequence sequence, uint32_t pixel_hash,
                               uint32_t reversed_index, uint32_t pair) {
    return sample_2d_seeded(sequence, pair_seeds(pixel_hash, pair), reversed_index);
}

/// Dimension pair `pair` of sample `index`, from the pixel's hash (pixel_hash).
inline Vec2 sample_2d_hashed(SampleSequence sequence, uint32_t pixel_hash, uint32_t index,
                             uint32_t pair) {
    return sample_2d_reversed(sequence, pixel_hash, reverse_bits(index), pair);
}

/// Dimension pair `pair` of sample `index` of pixel `pixel`: a pure function.
inline Vec2 sample_2d(SampleSequence sequence, uint32_t seed, uint32_t pixel, uint32_t index,
                      uint32_t pair) {
    return sample_2d_hashed(sequence, pixel_hash(seed, pixel), index, pair);
}

/// One pixel's PairSeeds for its first `cached_pairs` pairs, computed on first use and shared
/// by all the pixel's samples (the seeds do not depend on the sample index): a sample then
/// costs the scrambles only, not the four hashes per pair. Not thread-safe (one per thread).
class PixelSeeds {
public:
    static constexpr uint32_t cached_pairs = 64;

    PixelSeeds(uint32_t seed, uint32_t pixel) : m_pixel_hash(pixel_hash(seed, pixel)) {}

    uint32_t hash() const { return m_pixel_hash; }
    PairSeeds get(uint32_t pair) {
        if (pair >= cached_pairs) return pair_seeds(m_pixel_hash, pair);
        const uint64_t bit = uint64_t{1} << pair;
        if ((m_valid & bit) == 0) {
            m_seeds[pair] = pair_seeds(m_pixel_hash, pair);
            m_valid |= bit;
        }
        return m_seeds[pair];
    }

private:
    uint32_t m_pixel_hash;
    uint64_t m_valid = 0;
    PairSeeds m_seeds[cached_pairs];
};

/// The sample values of one (pixel, sample index), drawn in order: each call takes the next
/// dimension pair (a 1D value takes a whole pair, so that every value is stratified). The
/// integrator asks for the same dimensions in the same order for every sample, so pair k
/// always means the same decision.
class SampleStream {
public:
    SampleStream(SampleSequence sequence, uint32_t seed, uint32_t pixel, uint32_t index)
        : m_sequence(sequence),
          m_pixel_hash(pixel_hash(seed, pixel)),
          m_reversed_index(reverse_bits(index)) {}
    /// The same values, with the pair seeds taken from (and cached in) `seeds`, which must be
    /// the PixelSeeds of the same seed and pixel and outlive the stream.
    SampleStream(SampleSequence sequence, PixelSeeds& seeds, uint32_t index)
        : m_sequence(sequence),
          m_pixel_hash(seeds.hash()),
          m_reversed_index(reverse_bits(index)),
          m_seeds(&seeds) {}

    Vec2 next_2d() {
        uint32_t pair = m_pair++;
        if (m_seeds != nullptr) {
            return sample_2d_seeded(m_sequence, m_seeds->get(pair), m_reversed_index);
        }
        return sample_2d_reversed(m_sequence, m_pixel_hash, m_reversed_index, pair);
    }
    float next_1d() { return next_2d().x; }
    /// Skips to pair `pair` (to give each bounce a fixed block of dimensions).
    void seek(uint32_t pair) { m_pair = pair; }
    uint32_t pair() const { return m_pair; }

private:
    SampleSequence m_sequence;
    uint32_t m_pixel_hash, m_reversed_index;
    uint32_t m_pair = 0;
    PixelSeeds* m_seeds = nullptr;
};

}  // namespace illum
