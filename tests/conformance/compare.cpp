#include "conformance/compare.h"

#include "image/encode.h"
#include "image/metrics.h"
#include "io/image_io.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace illum::test {

std::string Comparison::to_string() const {
    return fmt::format(
        "{:.4f} % of {} pixels within 1/255 ({} over), {:.4f} % within 4/255, "
        "mean error {:.3f}/255, max error {}/255 at ({}, {})",
        100.0 * fraction_within, pixels, pixels_over, 100.0 * fraction_within_4, mean_levels,
        max_levels, worst_x, worst_y);
}

image::Image quantize_unorm8(const image::Image& img) {
    image::Image out(img.width, img.height);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            out.pixels[i][c] =
                static_cast<float>(image::unorm8_from_float(img.pixels[i][c])) / 255.0f;
        }
    }
    return out;
}

Comparison compare_unorm8(const image::Image& a, const image::Image& b) {
    Comparison r;
    r.pixels = static_cast<long>(a.pixels.size());
    // k / 255 values: one level apart differ by 1/255 up to float rounding, two by 2/255.
    r.fraction_within = image::fraction_within(a, b, 1.5f / 255.0f);
    r.max_levels = static_cast<int>(std::lround(image::max_error(a, b) * 255.0));
    r.pixels_over = std::lround((1.0 - r.fraction_within) * static_cast<double>(r.pixels));
    r.fraction_within_4 = image::fraction_within(a, b, 4.5f / 255.0f);
    float worst = -1.0f;
    double sum = 0.0;
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            Color d = glm::abs(a.at(x, y) - b.at(x, y));
            sum += static_cast<double>(d.x + d.y + d.z) * 255.0;
            float m = std::max({d.x, d.y, d.z});
            if (m > worst) {
                worst = m;
                r.worst_x = x;
                r.worst_y = y;
            }
        }
    }
    r.mean_levels = sum / (3.0 * static_cast<double>(std::max<long>(r.pixels, 1)));
    return r;
}

void write_comparison_images(const std::filesystem::path& dir, const image::Image& illum,
                             const image::Image& gl) {
    std::filesystem::create_directories(dir);
    io::write_image(illum, dir / "illum.png", Encoding::Raw);
    io::write_image(gl, dir / "gl.png", Encoding::Raw);
    io::write_image(image::difference_image(illum, gl, 4.0f / 255.0f), dir / "diff.png",
                    Encoding::Raw);
}

std::filesystem::path test_output_dir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    return std::filesystem::path(ILLUM_TEST_OUTPUT_DIR) / name;
}

}  // namespace illum::test
