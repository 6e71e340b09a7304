// Comparing two 8-bit renderings pixel by pixel, and saving them when they differ.
#pragma once

#include "image/image.h"

#include <filesystem>
#include <string>

namespace illum::test {

/// The conformance criterion: every channel within 1/255 on at least this fraction of pixels.
inline constexpr double required_fraction = 0.9995;

struct Comparison {
    double fraction_within = 0.0;  ///< pixels with every channel within one 8-bit level
    int max_levels = 0;            ///< the largest channel difference, in 8-bit levels
    long pixels_over = 0;          ///< pixels with some channel more than one level off
    long pixels = 0;
    int worst_x = 0, worst_y = 0;    ///< where the largest difference is (row 0 at the top)
    double fraction_within_4 = 0.0;  ///< pixels with every channel within four levels
    double mean_levels = 0.0;        ///< mean absolute channel difference, in 8-bit levels

    bool passes() const { return fraction_within >= required_fraction; }
    std::string to_string() const;
};

/// Each channel clamped and rounded to 8 bits (OpenGL's unorm conversion), as value / 255.
image::Image quantize_unorm8(const image::Image& img);

/// Compares two images whose values are already k / 255.
Comparison compare_unorm8(const image::Image& a, const image::Image& b);

/// Writes illum.png, gl.png and diff.png (|illum - gl|, one level = 1/4 grey) into `dir`.
void write_comparison_images(const std::filesystem::path& dir, const image::Image& illum,
                             const image::Image& gl);

/// ILLUM_TEST_OUTPUT_DIR/<test suite>.<test name>, with '/' replaced, for the running test.
std::filesystem::path test_output_dir();

}  // namespace illum::test
