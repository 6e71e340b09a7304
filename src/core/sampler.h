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

#include <bit>
#include <cstdint>

#include "core/math.h"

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
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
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

/// Sobol dimension 1 (primitive polynomial x + 1: direction numbers v_k = v_{k-1} ^ v_{k-1}/2).
inline constexpr uint32_t sobol_1(uint32_t index) {
    uint32_t result = 0;
    for (uint32_t v = 1u << 31; index != 0; index >>= 1, v ^= v >> 1) {
        if (index & 1u) result ^= v;
    }
    return result;
}

/// 32-bit fixed point -> float in [0, 1) with 24 bits (exactly representable, never 1).
inline constexpr float unit_float(uint32_t x) {
    return static_cast<float>(x >> 8) * 0x1p-24f;
}

enum class SampleSequence {
    Sobol,        ///< Owen-scrambled, shuffled Sobol (the default)
    Independent,  ///< hashed counter: independent uniform numbers
};

/// The per-(seed, pixel) hash that sample_2d_hashed starts from.
inline constexpr uint32_t pixel_hash(uint32_t seed, uint32_t pixel) { return hash_u32(seed, pixel); }

/// Dimension pair `pair` of sample `index`, from the pixel's hash (pixel_hash).
inline Vec2 sample_2d_hashed(SampleSequence sequence, uint32_t pixel_hash, uint32_t index,
                             uint32_t pair) {
    uint32_t h = hash_u32(pixel_hash, pair);
    if (sequence == SampleSequence::Independent) {
        uint32_t a = hash_u32(h, index);
        return {unit_float(a), unit_float(hash_u32(a ^ 0x68e31da4u))};
    }
    uint32_t j = nested_uniform_scramble(index, h);
    uint32_t x = nested_uniform_scramble(sobol_0(j), hash_u32(h ^ 0xa511e9b3u));
    uint32_t y = nested_uniform_scramble(sobol_1(j), hash_u32(h ^ 0x63d83595u));
    return {unit_float(x), unit_float(y)};
}

/// Dimension pair `pair` of sample `index` of pixel `pixel`: a pure function.
inline Vec2 sample_2d(SampleSequence sequence, uint32_t seed, uint32_t pixel, uint32_t index,
                      uint32_t pair) {
    return sample_2d_hashed(sequence, pixel_hash(seed, pixel), index, pair);
}

/// The sample values of one (pixel, sample index), drawn in order: each call takes the next
/// dimension pair (a 1D value takes a whole pair, so that every value is stratified). The
/// integrator asks for the same dimensions in the same order for every sample, so pair k
/// always means the same decision.
class SampleStream {
public:
    SampleStream(SampleSequence sequence, uint32_t seed, uint32_t pixel, uint32_t index)
        : m_sequence(sequence), m_pixel_hash(pixel_hash(seed, pixel)), m_index(index) {}

    Vec2 next_2d() { return sample_2d_hashed(m_sequence, m_pixel_hash, m_index, m_pair++); }
    float next_1d() { return next_2d().x; }
    /// Skips to pair `pair` (to give each bounce a fixed block of dimensions).
    void seek(uint32_t pair) { m_pair = pair; }
    uint32_t pair() const { return m_pair; }

private:
    SampleSequence m_sequence;
    uint32_t m_pixel_hash, m_index;
    uint32_t m_pair = 0;
};

}  // namespace illum
