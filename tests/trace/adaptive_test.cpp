// The film's feature buffers and half-buffers, adaptive sampling, and the denoiser on the film:
// features against the scene's own values, samples sent where the noise is, the same image at
// any thread count, and the denoised Cornell box against Cycles' converged reference with its
// error falling as the samples grow.
#include "core/sanitizers.h"
#include "image/metrics.h"
#include "io/image_io.h"
#include "io/load_any.h"
#include "path_test_util.h"
#include "trace/film_denoise.h"
#include "trace/path.h"
#include "trace/trace_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

namespace illum::trace {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif
// The quality tests render 256 x 256 images at up to 256 spp: minutes under the thread
// sanitizer (under_thread_sanitizer), which checks nothing there that
// Adaptive.TheSameAtAnyThreadCountAndPassSplit and Apr.TheSameAtAnyThreadCount do not.

TEST(Features, AreTheFirstSurfacesValues) {
    // The floor (albedo 0.5, normal +y) fills the centre of the image; the light is out of view.
    scene::Scene s = test::floor_and_area_light(16, 16);
    TraceScene ts(s);
    PathOptions o;
    o.spp = 4;
    o.keep_features = true;
    o.keep_halves = true;
    PathResult r = render_path(ts, o);
    const Film& f = r.film;
    ASSERT_TRUE(f.features.has_value());
    const size_t c = 8 * 16 + 8;
    EXPECT_NEAR(f.feature_albedo().pixels[c].x, 0.5f, 1e-6f);
    Color n = f.feature_normal().pixels[c];
    EXPECT_NEAR(n.y, 1.0f, 1e-5f);
    // The camera at (0, 2.5, 3) looks at the origin: the centre pixel's hit is near it, on the
    // floor, and its depth is its distance from the eye.
    const Vec3 p = f.feature_position().pixels[c];
    EXPECT_NEAR(p.y, 0.0f, 1e-4f);
    EXPECT_LT(glm::length(p), 0.3f);
    EXPECT_NEAR(f.feature_depth().pixels[c].x, glm::length(p - s.camera.eye), 0.01f);
    EXPECT_EQ(f.features->object[c], 1u);  // object 0, the floor, + 1
    // The half-buffers split the samples: A + B = the whole.
    image::Image a = f.half_image(false), b = f.half_image(true), whole = f.image();
    for (size_t i = 0; i < whole.pixels.size(); ++i) {
        Color mean = 0.5f * (a.pixels[i] + b.pixels[i]);  // 2 + 2 samples
        EXPECT_NEAR(mean.x, whole.pixels[i].x, 1e-5f);
    }
    // The floor shows no emission directly; its radiance is all "residual".
    EXPECT_EQ(f.feature_emission().pixels[c], Color(0.0f));
    // Features change nothing of the image.
    PathOptions plain = o;
    plain.keep_features = false;
    plain.keep_halves = false;
    Film without = render_path(ts, plain).film;
    without.keep_features();
    *without.features = *f.features;
    EXPECT_TRUE(test::same_film(without, f));
}

TEST(Adaptive, SendsSamplesWhereTheNoiseIs) {
    // The floor under a small light: pixels near the light's bright spot are noisier (relative
    // to their value) than none; with a target, counts differ, the brightest region takes more
    // than the dark edge, and every pixel ends below the target or at spp.
    scene::Scene s = test::floor_and_area_light(24, 24);
    TraceScene ts(s);
    PathOptions o;
    o.spp = sanitized ? 64 : 256;
    o.adaptive.target_error = 0.05f;
    PathResult r = render_path(ts, o);
    uint32_t least = r.film.count[0], most = least;
    for (uint32_t c : r.film.count) {
        least = std::min(least, c);
        most = std::max(most, c);
    }
    EXPECT_LT(least, most);
    EXPECT_EQ(r.stats.min_spp, static_cast<int>(least));
    EXPECT_EQ(r.stats.spp, static_cast<int>(most));
    EXPECT_LE(most, static_cast<uint32_t>(o.spp));
    EXPECT_GE(least, std::min(16u, static_cast<uint32_t>(o.spp) / 16u));
    EXPECT_LT(r.stats.mean_spp, 0.9 * o.spp);
    EXPECT_TRUE(r.stats.converged);
    // A loose target stops after the first round; no target is uniform.
    PathOptions loose = o;
    loose.adaptive.target_error = 1.0f;
    PathResult first = render_path(ts, loose);
    for (uint32_t c : first.film.count) EXPECT_EQ(c, first.film.count[0]);
    EXPECT_EQ(first.stats.adaptive_rounds, 1);
}

TEST(Adaptive, TheSameAtAnyThreadCountAndPassSplit) {
    scene::Scene s = test::floor_and_area_light(20, 12);
    TraceScene ts(s);
    PathOptions o;
    o.spp = 64;
    o.adaptive.target_error = 0.03f;
    o.threads = 1;
    PathResult one = render_path(ts, o);
    o.threads = 2;
    o.pass_spp = 3;  // rounds split into passes of at most 3 samples a pixel
    PathResult two = render_path(ts, o);
    EXPECT_TRUE(test::same_film(one.film, two.film));
    // And with the denoiser's feedback and the emission-only camera rays (a background to
    // see: the floor's outline against it is an emission edge).
    s.image.background = Color(0.2f);
    TraceScene lit(s);
    o.keep_features = true;
    o.emission_spp = 64;
    o.adaptive.estimate_error = denoiser_error(scene::Denoiser::Apr, 1);
    o.threads = 1;
    o.pass_spp = 0;
    PathResult a = render_path(lit, o);
    o.adaptive.estimate_error = denoiser_error(scene::Denoiser::Apr, 2);
    o.threads = 2;
    PathResult b = render_path(lit, o);
    EXPECT_TRUE(test::same_film(a.film, b.film));
    EXPECT_GT(a.stats.emission_rays, 0u);
}

TEST(Adaptive, RefusesToContinueAFilm) {
    scene::Scene s = test::floor_and_area_light(8, 8);
    TraceScene ts(s);
    PathOptions o;
    o.spp = 4;
    PathResult r = render_path(ts, o);
    o.spp = 8;
    o.adaptive.target_error = 0.1f;
    EXPECT_THROW(render_path(ts, o, r.film), std::invalid_argument);
    o.adaptive.target_error = -1.0f;
    EXPECT_THROW(render_path(ts, o), std::invalid_argument);
}

TEST(RelativeError, IsTheStandardErrorAgainstTheMean) {
    Film f(2, 1);
    f.add(0, Color(1.0f));
    EXPECT_TRUE(std::isinf(relative_error(f)[0]));  // one sample: unknown
    f.add(0, Color(3.0f));
    // Mean 2 (above white: counts as 1), sample variance 2, of the mean 1: sqrt(1 / (1 + 0.01)).
    EXPECT_NEAR(relative_error(f)[0], std::sqrt(1.0 / 1.01), 1e-6);
    f.add(1, Color(0.1f));
    f.add(1, Color(0.3f));
    // Mean 0.2, of the mean variance 0.01: sqrt(0.01 / (0.04 + 0.01)).
    EXPECT_NEAR(relative_error(f)[1], std::sqrt(0.01 / 0.05), 1e-6);
}

TEST(DenoiserError, CountsTheAlbedosOwnSamplingNoise) {
    // Pixels half black, half white texels (albedo 0 or 0.8 per sample, radiance = albedo):
    // every pixel is alike, so the fit is exact and its variance small, but each pixel's mean
    // albedo is itself an estimate, with variance 0.16 * 8 / 7 / 8 of its mean; that error
    // passes into the result, (y / albedo)^2 var(albedo) = 0.0229, relative to 0.4^2 + 0.01.
    // A second film, of constant albedo, has no such error.
    auto film_of = [](bool texture) {
        Film f(9, 9);
        f.keep_features();
        for (size_t i = 0; i < f.pixel_count(); ++i)
            for (int k = 0; k < 8; ++k) {
                SampleFeatures s;
                const float a = texture ? (k % 2 == 0 ? 0.8f : 0.0f) : 0.4f;
                s.albedo = Color(a);
                s.normal = Vec3(0.0f, 1.0f, 0.0f);
                s.position = Vec3(0.0f);
                s.depth = 1.0f;
                s.object = 1;
                f.features->add(i, s, Color(a), k == 0);
                f.add(i, Color(a));
            }
        return f;
    };
    const size_t centre = 4 * 9 + 4;
    const image::DenoiseResult textured = denoise_film(film_of(true), scene::Denoiser::Apr, 1);
    const float expected = std::sqrt(0.16f * 8.0f / 7.0f / 8.0f / (0.16f + 0.01f));
    EXPECT_NEAR(textured.image.pixels[centre].x, 0.4f, 1e-4f);
    EXPECT_GE(textured.relative_error[centre], expected);
    EXPECT_LT(textured.relative_error[centre], 1.5f * expected);
    const image::DenoiseResult plain = denoise_film(film_of(false), scene::Denoiser::Apr, 1);
    EXPECT_LT(plain.relative_error[centre], 0.01f);
}

/// The Cornell box (examples/cornell, 256 x 256) against Cycles' 8192-spp reference.
class DenoisedCornell : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        const std::filesystem::path root(ILLUM_SOURCE_DIR);
        io::SceneLoadOptions lo;
        scene_ = new scene::Scene(
            io::load_any_scene(root / "examples/cornell/cornell.toml", lo, {}).scene);
        reference_ =
            new image::Image(io::read_image(root / "tests/data/cornell/cycles_cornell_256.exr"));
    }
    static void TearDownTestSuite() {
        delete scene_;
        delete reference_;
    }
    static scene::Scene* scene_;
    static image::Image* reference_;
};
scene::Scene* DenoisedCornell::scene_ = nullptr;
image::Image* DenoisedCornell::reference_ = nullptr;

TEST_F(DenoisedCornell, ErrorFallsAsSamplesGrowAndBeatsMonteCarlo) {
    if (under_thread_sanitizer) GTEST_SKIP() << "an image-quality test: too slow under TSan";
    TraceScene ts(*scene_);
    PathOptions o;
    o.max_depth = scene_->render.max_depth;
    o.keep_features = true;
    o.emission_spp = denoiser_emission_spp;  // as a denoised render takes them
    double previous = 1e9;
    const int counts[] = {16, 64, 256};
    for (int spp : counts) {
        if (sanitized && spp > 64) break;
        o.spp = spp;
        o.seed = 7;
        PathResult r = render_path(ts, o);
        const image::Image noisy = r.film.image();
        image::DenoiseResult d = denoise_film(r.film, scene::Denoiser::Apr, 0);
        const double mc = image::rel_mse(noisy, *reference_);
        const double apr = image::rel_mse(d.image, *reference_);
        std::printf("%d spp: relMSE MC %.4g, APR %.4g (%.1fx)\n", spp, mc, apr, mc / apr);
        EXPECT_LT(apr, previous) << spp << " spp";  // consistent: the error keeps falling
        EXPECT_LT(apr, mc / 5.0) << spp << " spp";
        previous = apr;
        // No energy lost: the mean within 1 % of the reference's.
        double mean = 0.0, ref_mean = 0.0;
        for (size_t i = 0; i < d.image.pixels.size(); ++i) {
            mean += d.image.pixels[i].x + d.image.pixels[i].y + d.image.pixels[i].z;
            ref_mean += reference_->pixels[i].x + reference_->pixels[i].y + reference_->pixels[i].z;
        }
        EXPECT_NEAR(mean / ref_mean, 1.0, 0.01) << spp << " spp";
    }
}

TEST_F(DenoisedCornell, LightEdgesAreSampledApart) {
    // The light's edge is the one part of a pixel APR cannot smooth: emitted light is added
    // back as sampled. The emission-only camera rays sample it apart, at the edges alone; the
    // paths stay as they were.
    if (under_thread_sanitizer) GTEST_SKIP() << "an image-quality test: too slow under TSan";
    TraceScene ts(*scene_);
    PathOptions o;
    o.max_depth = scene_->render.max_depth;
    o.keep_features = true;
    o.spp = 16;
    o.seed = 7;
    PathResult plain = render_path(ts, o);
    o.emission_spp = denoiser_emission_spp;
    PathResult edges = render_path(ts, o);
    EXPECT_EQ(plain.stats.emission_rays, 0u);
    const FeatureFilm& f = *edges.film.features;
    size_t sampled = 0;
    for (uint32_t n : f.seen_count) {
        EXPECT_TRUE(n == 0 || n == static_cast<uint32_t>(denoiser_emission_spp));
        sampled += n > 0;
    }
    EXPECT_EQ(sampled, edges.stats.emission_pixels);
    EXPECT_EQ(edges.stats.emission_rays, sampled * static_cast<size_t>(denoiser_emission_spp));
    // The light's outline (about 55 x 10 pixels; two or three pixels deep) and nothing else:
    // the walls around emit nothing, and no background is in view.
    EXPECT_GT(sampled, 100u);
    EXPECT_LT(sampled, 600u);
    const image::Image before = plain.film.path_emission(), after = edges.film.path_emission();
    EXPECT_EQ(std::memcmp(before.pixels.data(), after.pixels.data(),
                          before.pixels.size() * sizeof(Color)),
              0);
    const double apr_plain =
        image::rel_mse(denoise_film(plain.film, scene::Denoiser::Apr, 0).image, *reference_);
    const double apr_edges =
        image::rel_mse(denoise_film(edges.film, scene::Denoiser::Apr, 0).image, *reference_);
    std::printf("16 spp: relMSE APR %.4g, with the light's edges sampled apart %.4g\n", apr_plain,
                apr_edges);
    EXPECT_LT(apr_edges, 0.5 * apr_plain);
}

/// The denoising scenes of examples/denoising at 128 x 128 against their 4096-spp references
/// (tests/data/denoising/README.md) box-downsampled by 2: a 128 x 128 box-filtered pixel is the
/// mean of the 2 x 2 at 256 x 256. APR's error must fall as the samples grow, and no energy may
/// be lost.
class DenoisedScenes : public ::testing::TestWithParam<const char*> {};

TEST_P(DenoisedScenes, ErrorFallsAsSamplesGrowAndTheMeanStays) {
    if (under_thread_sanitizer) GTEST_SKIP() << "an image-quality test: too slow under TSan";
    const std::filesystem::path root(ILLUM_SOURCE_DIR);
    const std::string name = GetParam();
    scene::Scene s =
        io::load_any_scene(root / "examples/denoising" / (name + ".toml"), {}, {}).scene;
    s.image.width = s.image.height = 128;
    const image::Image full = io::read_image(root / "tests/data/denoising" / (name + "_ref.exr"));
    ASSERT_EQ(full.width, 256);
    image::Image reference(128, 128);
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) {
            Color sum(0.0f);
            for (int k = 0; k < 4; ++k)
                sum += full.pixels[static_cast<size_t>(2 * y + k / 2) * 256 +
                                   static_cast<size_t>(2 * x + k % 2)];
            reference.pixels[static_cast<size_t>(y) * 128 + static_cast<size_t>(x)] = 0.25f * sum;
        }
    TraceScene ts(s);
    PathOptions o;
    o.max_depth = s.render.max_depth;
    o.keep_features = true;
    o.emission_spp = denoiser_emission_spp;
    o.seed = 3;
    double previous = 1e9;
    for (int spp : {16, 64, 256}) {
        if (sanitized && spp > 64) break;
        o.spp = spp;
        PathResult r = render_path(ts, o);
        image::DenoiseResult d = denoise_film(r.film, scene::Denoiser::Apr, 0);
        const double mc = image::rel_mse(r.film.image(), reference);
        const double apr = image::rel_mse(d.image, reference);
        std::printf("%s %d spp: relMSE MC %.4g, APR %.4g (%.1fx)\n", name.c_str(), spp, mc, apr,
                    mc / apr);
        EXPECT_LT(apr, previous) << name << " " << spp << " spp";
        EXPECT_LT(apr, mc) << name << " " << spp << " spp";
        previous = apr;
        // No energy lost: the image's mean within 3 standard errors of the Monte Carlo image's
        // mean (from the film's own variances; caustics make it wide) of the reference's.
        double mean = 0.0, ref_mean = 0.0, var_sum = 0.0;
        const image::Image var = r.film.variance_of_mean();
        for (size_t i = 0; i < d.image.pixels.size(); ++i) {
            mean += d.image.pixels[i].x + d.image.pixels[i].y + d.image.pixels[i].z;
            ref_mean += reference.pixels[i].x + reference.pixels[i].y + reference.pixels[i].z;
            var_sum += var.pixels[i].x + var.pixels[i].y + var.pixels[i].z;
        }
        const double n = 3.0 * static_cast<double>(d.image.pixels.size());
        const double standard_error = std::sqrt(var_sum) / n;
        std::printf("  mean %.5f, reference %.5f, MC standard error %.5f\n", mean / n, ref_mean / n,
                    standard_error);
        EXPECT_LT(std::abs(mean - ref_mean) / n, 3.0 * standard_error)
            << name << " " << spp << " spp";
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, DenoisedScenes, ::testing::Values("glossy", "glass", "texture"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace illum::trace
