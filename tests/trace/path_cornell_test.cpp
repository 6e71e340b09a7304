// The Cornell box (examples/cornell/cornell.toml) against an independent reference: Blender
// Cycles' render of ../shared/scenes/cornell (tests/data/cornell/README.md says how it was made).
//
// The criterion is the error that the sample counts predict: with A and B two illum renders
// with independent seeds, E[(A - B)^2] / 2 is A's own mean squared error; the reference's is
// its measured noise (README), divided by the number of reference pixels averaged into one
// test pixel. Pass: RMSE(A, reference)^2 <= (MSE_A + MSE_ref) * margin. Renders at a lower
// resolution compare with the reference box-downsampled, which is the same integral (one pixel
// of the low-resolution box filter = the mean of the k x k reference pixels it covers).
// Mismatched conventions (light side, mirrored image, field of view) must fail it, and do.
#include "image/image.h"
#include "image/metrics.h"
#include "io/exr.h"
#include "io/image_io.h"
#include "io/scene_toml.h"
#include "trace/path.h"
#include "trace/trace_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

namespace illum::trace {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int resolution = 32;
constexpr int spp = 32;
#else
constexpr int resolution = 64;
constexpr int spp = 128;
#endif

/// Margin on the predicted mean squared error: the estimate of MSE_A from one pair of renders
/// fluctuates by a few percent over 3 x 64^2 values; a bias whose RMS exceeds ~0.7 of the
/// noise fails.
constexpr double margin = 1.5;

/// Per-pixel-and-channel MSE of the 256 x 256 reference, measured from its two independent
/// halves (README.md): E[(R1 - R2)^2] / 4 for their mean.
constexpr double reference_mse_256 = 3.34e-7;

const std::filesystem::path source_dir = ILLUM_SOURCE_DIR;

image::Image reference() {
    return io::read_exr(source_dir / "tests/data/cornell/cycles_cornell_256.exr");
}

scene::Scene cornell(int res) {
    scene::Scene s = io::load_scene(source_dir / "examples/cornell/cornell.toml");
    s.image.width = s.image.height = res;
    return s;
}

struct Check {
    double mse = 0.0;        ///< MSE(A, reference)
    double predicted = 0.0;  ///< MSE_A + MSE_ref
    bool passes() const { return mse <= predicted * margin; }
};

image::Image flipped_x(const image::Image& img) {
    image::Image out(img.width, img.height);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) out.at(x, y) = img.at(img.width - 1 - x, y);
    return out;
}

Check check(const scene::Scene& s, const image::Image& ref256, const char* label,
            bool flip_x = false, int samples = spp) {
    TraceScene ts(s);
    PathOptions o;
    o.spp = samples;
    o.max_depth = s.render.max_depth;
    o.seed = 1;
    image::Image a = render_path(ts, o).film.image();
    o.seed = 2;
    image::Image b = render_path(ts, o).film.image();
    if (flip_x) {
        a = flipped_x(a);
        b = flipped_x(b);
    }
    const int factor = 256 / s.image.width;
    image::Image ref = image::downsample_box(ref256, factor);
    Check c;
    double rmse = image::rmse(a, ref);
    c.mse = rmse * rmse;
    double ab = image::rmse(a, b);
    double mse_a = ab * ab / 2.0;
    double mse_ref = reference_mse_256 / (factor * factor);
    c.predicted = mse_a + mse_ref;
    std::printf("%s: RMSE %.6f, predicted %.6f (illum %.6f, reference %.6f), ratio %.3f\n", label,
                rmse, std::sqrt(c.predicted), std::sqrt(mse_a), std::sqrt(mse_ref),
                c.mse / c.predicted);
    if (!c.passes()) {
        std::filesystem::path dir = std::filesystem::path(ILLUM_TEST_OUTPUT_DIR) / "cornell";
        std::filesystem::create_directories(dir);
        io::write_image(a, dir / (std::string(label) + "_out.exr"), Encoding::Srgb);
        io::write_image(ref, dir / (std::string(label) + "_ref.exr"), Encoding::Srgb);
        io::write_image(image::difference_image(a, ref, 0.1f),
                        dir / (std::string(label) + "_diff.png"), Encoding::Srgb);
    }
    return c;
}

TEST(CornellBox, MatchesCyclesWithinItsNoise) {
    image::Image ref = reference();
    ASSERT_EQ(ref.width, 256);
    ASSERT_EQ(ref.height, 256);
    Check c = check(cornell(resolution), ref, "cornell");
    EXPECT_TRUE(c.passes()) << "MSE " << c.mse << " > " << margin << " x predicted " << c.predicted
                            << " (images in build/test-output/cornell/)";
}

// Fewer samples: the wrong conventions miss by factors of hundreds, not by noise.
constexpr int quick_spp = spp / 4;

TEST(CornellBox, WrongConventionsFail) {
    image::Image ref = reference();
    {
        // The light emitting upwards (its winding reversed).
        scene::Scene s = cornell(resolution);
        for (scene::Object& o : s.objects) {
            if (o.name != "light") continue;
            for (size_t i = 0; i + 2 < o.mesh.indices.size(); i += 3)
                std::swap(o.mesh.indices[i + 1], o.mesh.indices[i + 2]);
        }
        EXPECT_FALSE(check(s, ref, "light_upwards", false, quick_spp).passes());
    }
    // Mirrored: red wall on the right (image columns in the wrong order).
    EXPECT_FALSE(check(cornell(resolution), ref, "mirrored", true, quick_spp).passes());
    {
        // Upside down: rows in the wrong order (the camera's up reversed).
        scene::Scene s = cornell(resolution);
        s.camera.up = -s.camera.up;
        EXPECT_FALSE(check(s, ref, "upside_down", false, quick_spp).passes());
    }
    {
        // A field of view one degree too wide.
        scene::Scene s = cornell(resolution);
        s.camera.fov += 1.0f;
        EXPECT_FALSE(check(s, ref, "fov_plus_1", false, quick_spp).passes());
    }
}

}  // namespace
}  // namespace illum::trace
