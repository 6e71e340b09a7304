// The path tracer against closed forms and against itself: white furnace, MIS / BSDF-only /
// light-only agreement, 1/sqrt(spp) convergence, determinism, non-finite samples.
#include "trace/path.h"

#include "image/metrics.h"
#include "path_test_util.h"
#include "scene/primitives.h"
#include "trace/trace_scene.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <limits>
#include <numeric>
#include <thread>
#include <utility>
#include <vector>

namespace illum::trace {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif

/// The mean over all pixels of the red channel, and its standard error from the pixels' own
/// sample variances (pixels are independent: each has its own scrambles). One channel only:
/// in a grey scene the three channels are the same random variable, not three samples.
struct MeanEstimate {
    double mean = 0.0;
    double standard_error = 0.0;
};

MeanEstimate image_mean(const Film& film) {
    image::Image img = film.image();
    image::Image var = film.variance_of_mean();
    double sum = 0.0, var_sum = 0.0;
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        sum += img.pixels[i].x;
        var_sum += var.pixels[i].x;
    }
    double n = static_cast<double>(img.pixels.size());
    return {sum / n, std::sqrt(var_sum) / n};
}

void expect_strategies_agree(const scene::Scene& s);

TEST(PathTracer, StrategiesAgreeInExpectation) {
    expect_strategies_agree(test::floor_and_area_light(16, 16));
}

// The same with glTF's BRDF on the floor: its visible-normal sampling and its pdf agree with
// light sampling (a smooth metal, where BSDF sampling carries the highlight, and a rough
// dielectric).
TEST(PathTracer, StrategiesAgreeInExpectationOnPbr) {
    for (scene::PbrMaterial m : {scene::PbrMaterial{Color(0.9f, 0.8f, 0.6f), 1.0f, 0.3f},
                                 scene::PbrMaterial{Color(0.5f, 0.6f, 0.7f), 0.0f, 0.8f}}) {
        scene::Scene s = test::floor_and_area_light(16, 16);
        s.materials[0].pbr = m;
        expect_strategies_agree(s);
    }
}

void expect_strategies_agree(const scene::Scene& s) {
    TraceScene ts(s);
    PathOptions o;
    o.spp = sanitized ? 64 : 256;
    o.sequence = SampleSequence::Independent;  // honest standard errors
    o.max_depth = 4;
    MeanEstimate m[3];
    PathStrategy strategies[3] = {PathStrategy::Mis, PathStrategy::BsdfOnly,
                                  PathStrategy::LightOnly};
    for (int i = 0; i < 3; ++i) {
        o.strategy = strategies[i];
        o.seed = static_cast<uint32_t>(10 + i);
        m[i] = image_mean(render_path(ts, o).film);
        std::printf("strategy %d: mean %.6f +- %.6f\n", i, m[i].mean, m[i].standard_error);
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            double se = std::hypot(m[i].standard_error, m[j].standard_error);
            EXPECT_LT(std::abs(m[i].mean - m[j].mean), 3.0 * se) << i << " vs " << j;
        }
    }
    // MIS has the smallest error of the three here (a small light, diffuse floor).
    EXPECT_LT(m[0].standard_error, m[1].standard_error);
}

/// A closed sphere of radius 1 around the origin, wound inwards (its front side faces the
/// centre), of albedo a and emission le on the inside; the camera at the centre.
scene::Scene furnace(float albedo, float le) {
    scene::Scene s;
    s.image.width = 8;
    s.image.height = 8;
    s.camera.eye = {0.0f, 0.0f, 0.0f};
    s.camera.target = {0.3f, 0.2f, -1.0f};
    s.camera.fov = 90.0f;
    s.camera.near = 0.01f;
    s.render.model = scene::IlluminationModel::Lambert;
    s.materials = {test::lambert_material("furnace", Color(albedo), Color(le))};
    scene::Object o;
    o.shape = scene::ShapeKind::Mesh;  // triangles (not the analytic sphere): a closed mesh
    o.mesh = scene::make_sphere(1.0f, 12, 24);
    o.mesh.normals.clear();  // geometric normals: shading normals would break the closed form
    for (size_t i = 0; i < o.mesh.indices.size(); i += 3)
        std::swap(o.mesh.indices[i + 1], o.mesh.indices[i + 2]);
    s.objects.push_back(o);
    return s;
}

TEST(PathTracer, WhiteFurnaceMatchesTheClosedForm) {
    // L = Le + a L  =>  L = Le / (1 - a), in every direction.
    const std::pair<float, float> cases[] = {{0.5f, 0.5f}, {0.8f, 0.1f}};
    for (auto [a, le] : cases) {
        scene::Scene s = furnace(a, le);
        TraceScene ts(s);
        PathOptions o;
        o.spp = sanitized ? 128 : 1024;
        o.max_depth = 100000;  // no truncation: Russian roulette alone ends the paths
        o.sequence = SampleSequence::Independent;
        PathResult r = render_path(ts, o);
        MeanEstimate m = image_mean(r.film);
        double expected = le / (1.0 - a);
        std::printf("furnace a=%.2f Le=%.2f: %.6f +- %.6f (expected %.6f)\n", a, le, m.mean,
                    m.standard_error, expected);
        EXPECT_LT(std::abs(m.mean - expected), 3.0 * m.standard_error);
        EXPECT_GT(m.standard_error, 0.0);
        EXPECT_EQ(r.stats.nonfinite_samples, 0u);
    }
}

/// A Lambertian floor (kd 0.5) seen straight down through a 1 x 1 image with a tiny field of
/// view, lit by one delta light; no other surface, background 0.
scene::Scene floor_under(const scene::Light& light) {
    scene::Scene s;
    s.image.width = s.image.height = 1;
    s.camera.eye = {0.0f, 3.0f, 0.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.up = {0.0f, 0.0f, -1.0f};
    s.camera.fov = 0.01f;
    s.render.model = scene::IlluminationModel::Lambert;
    s.materials = {test::lambert_material("floor", Color(0.5f))};
    s.objects.push_back(
        test::quad_object("floor", {-5, 0, -5}, {-5, 0, 5}, {5, 0, 5}, {5, 0, -5}, 0));
    s.lights = {light};
    return s;
}

Color render_one_pixel(const scene::Scene& s) {
    TraceScene ts(s);
    PathOptions o;
    o.spp = 4;
    o.max_depth = 2;
    return render_path(ts, o).film.image().pixels[0];
}

TEST(PathTracer, DeltaLightsHaveTheDocumentedRadiometry) {
    // Directional light at 60 degrees from the normal: L = kd / pi * (pi Ld) cos = kd Ld cos,
    // OpenGL's diffuse term.
    scene::Light sun;
    sun.position = {std::sin(radians(60.0f)), std::cos(radians(60.0f)), 0.0f, 0.0f};
    sun.diffuse = Color(0.8f, 0.4f, 0.2f);
    sun.ambient = Color(1.0f);   // ignored
    sun.specular = Color(5.0f);  // ignored
    Color l = render_one_pixel(floor_under(sun));
    EXPECT_NEAR(l.x, 0.5f * 0.8f * 0.5f, 1e-5f);
    EXPECT_NEAR(l.y, 0.5f * 0.4f * 0.5f, 1e-5f);
    EXPECT_NEAR(l.z, 0.5f * 0.2f * 0.5f, 1e-5f);

    // Point light 2 above the point seen: L = kd / pi * (pi Ld) * f_att, OpenGL's
    // f_att = 1 / (kc + kl d + kq d^2): the inverse-square law with [0, 0, 1], none with
    // OpenGL's default [1, 0, 0], and any other as OpenGL has it.
    scene::Light point;
    point.position = {0.0f, 2.0f, 0.0f, 1.0f};
    point.diffuse = Color(1.0f);
    point.attenuation = {0.0f, 0.0f, 1.0f};
    l = render_one_pixel(floor_under(point));
    EXPECT_NEAR(l.x, 0.5f / 4.0f, 1e-4f);
    point.attenuation = {1.0f, 0.0f, 0.0f};
    EXPECT_NEAR(render_one_pixel(floor_under(point)).x, 0.5f, 1e-4f);
    point.attenuation = {1.0f, 3.0f, 7.0f};
    EXPECT_NEAR(render_one_pixel(floor_under(point)).x, 0.5f / (1.0f + 3.0f * 2.0f + 7.0f * 4.0f),
                1e-5f);
    point.attenuation = {0.0f, 0.0f, 1.0f};

    // The same through w = 2 (the point xyz / w), as a spot aimed at it (c = 1: factor 1), and
    // a spot whose cut-off excludes it.
    scene::Light spot = point;
    spot.position = {0.0f, 4.0f, 0.0f, 2.0f};
    spot.spot_direction = {0.0f, -1.0f, 0.0f};
    spot.spot_cutoff = 30.0f;
    spot.spot_exponent = 10.0f;
    l = render_one_pixel(floor_under(spot));
    EXPECT_NEAR(l.x, 0.5f / 4.0f, 1e-4f);
    spot.spot_direction = glm::normalize(Vec3(1.0f, -1.0f, 0.0f));  // 45 degrees off the axis
    l = render_one_pixel(floor_under(spot));
    EXPECT_EQ(l.x, 0.0f);
    // 20 degrees off the axis, inside the cut-off: the factor cos(20)^10, as OpenGL's.
    spot.spot_direction = Vec3(std::sin(radians(20.0f)), -std::cos(radians(20.0f)), 0.0f);
    l = render_one_pixel(floor_under(spot));
    EXPECT_NEAR(l.x, 0.5f / 4.0f * std::pow(std::cos(radians(20.0f)), 10.0f), 1e-4f);

    // OpenGL applies a spot's factor to a directional light too (l is then constant).
    scene::Light spot_sun = sun;
    spot_sun.spot_direction = -Vec3(sun.position);
    spot_sun.spot_cutoff = 45.0f;
    spot_sun.spot_exponent = 2.0f;
    EXPECT_NEAR(render_one_pixel(floor_under(spot_sun)).x, 0.5f * 0.8f * 0.5f, 1e-5f);  // c = 1
    spot_sun.spot_direction = Vec3(0.0f, -1.0f, 0.0f);  // 60 degrees from -l: outside
    EXPECT_EQ(render_one_pixel(floor_under(spot_sun)).x, 0.0f);

    // A light under the floor shines on its back: the floor is two-sided, but the camera sees
    // the top, which the light does not reach.
    point.position = {0.0f, -2.0f, 0.0f, 1.0f};
    l = render_one_pixel(floor_under(point));
    EXPECT_EQ(l.x, 0.0f);
}

TEST(PathTracer, BackgroundRadianceAndEmittersFrontOnly) {
    scene::Scene s = test::floor_and_area_light(8, 8);
    s.objects.clear();
    s.image.background = Color(0.25f, 0.5f, 1.0f);
    TraceScene ts(s);
    PathOptions o;
    o.spp = 2;
    image::Image img = render_path(ts, o).film.image();
    for (const Color& c : img.pixels) EXPECT_EQ(c, Color(0.25f, 0.5f, 1.0f));

    // A camera under an emitting quad sees its front (Le); above, its back (black).
    scene::Scene q = test::floor_and_area_light(1, 1);
    q.objects.erase(q.objects.begin());  // only the light, emitting downward
    q.camera.eye = {0.0f, 0.0f, 0.0f};
    q.camera.target = {0.0f, 1.0f, 0.0f};
    q.camera.up = {0.0f, 0.0f, -1.0f};
    q.camera.fov = 1.0f;
    TraceScene below(q);
    EXPECT_EQ(render_path(below, o).film.image().pixels[0], Color(4.0f));
    q.camera.eye = {0.0f, 2.0f, 0.0f};
    q.camera.target = {0.0f, 0.0f, 0.0f};
    TraceScene above(q);
    EXPECT_EQ(render_path(above, o).film.image().pixels[0], Color(0.0f));
}

TEST(PathTracer, RmseFallsLikeOneOverSqrtSpp) {
    scene::Scene s = test::floor_and_area_light(12, 12);
    TraceScene ts(s);
    PathOptions o;
    o.max_depth = 4;
    o.sequence = SampleSequence::Independent;
    o.seed = 1000;
    o.spp = sanitized ? 2048 : 8192;
    image::Image converged = render_path(ts, o).film.image();
    const int spps[] = {4, 16, 64};
    double xs[3], ys[3];
    for (SampleSequence seq : {SampleSequence::Independent, SampleSequence::Sobol}) {
        for (int i = 0; i < 3; ++i) {
            // Mean squared error over a few seeds: less fluctuation in the fit.
            double mse = 0.0;
            const int seeds = 4;
            for (int k = 0; k < seeds; ++k) {
                o.sequence = seq;
                o.spp = spps[i];
                o.seed = static_cast<uint32_t>(1 + k);
                double e = image::rmse(render_path(ts, o).film.image(), converged);
                mse += e * e / seeds;
            }
            xs[i] = std::log(static_cast<double>(spps[i]));
            ys[i] = 0.5 * std::log(mse);
        }
        double mx = (xs[0] + xs[1] + xs[2]) / 3.0, my = (ys[0] + ys[1] + ys[2]) / 3.0;
        double sxy = 0.0, sxx = 0.0;
        for (int i = 0; i < 3; ++i) {
            sxy += (xs[i] - mx) * (ys[i] - my);
            sxx += (xs[i] - mx) * (xs[i] - mx);
        }
        double slope = sxy / sxx;
        std::printf("%s: log-log slope of RMSE over spp %.3f\n",
                    seq == SampleSequence::Sobol ? "sobol" : "independent", slope);
        if (seq == SampleSequence::Independent) {
            EXPECT_NEAR(slope, -0.5, 0.08);
        } else {
            // Owen-scrambled Sobol converges at least as fast (faster on smooth integrands).
            EXPECT_LT(slope, -0.45);
            EXPECT_GT(slope, -1.0);
        }
    }
}

TEST(PathTracer, SameSeedSameImageAtAnyThreadCount) {
    scene::Scene s = test::floor_and_area_light(24, 20);  // not a multiple of the tile size
    s.materials[0].specular = Color(0.3f);
    s.materials[0].shininess = 20.0f;
    s.render.model = scene::IlluminationModel::Phong;
    TraceScene ts(s);
    PathOptions o;
    o.spp = 8;
    o.seed = 42;
    o.threads = 1;
    PathResult one = render_path(ts, o);
    o.threads = 2;
    PathResult two = render_path(ts, o);
    ASSERT_EQ(one.film.sum.size(), two.film.sum.size());
    EXPECT_EQ(0, std::memcmp(one.film.sum.data(), two.film.sum.data(),
                             one.film.sum.size() * sizeof(DVec3)));
    EXPECT_EQ(one.stats.rays, two.stats.rays);
    // Another seed: another image.
    o.seed = 43;
    PathResult other = render_path(ts, o);
    EXPECT_NE(0, std::memcmp(one.film.sum.data(), other.film.sum.data(),
                             one.film.sum.size() * sizeof(DVec3)));
}

TEST(PathTracer, SameImageForAnySplitIntoPasses) {
    // Samples are a function of their index only (camera rays are traced in packets of 4 x 2
    // pixels at one sample index, whatever the passes): any split gives the same image.
    scene::Scene s = test::floor_and_area_light(13, 10);  // partial blocks at the edges
    TraceScene ts(s);
    PathOptions o;
    o.spp = 13;
    o.seed = 7;
    o.pass_spp = 13;
    PathResult whole = render_path(ts, o);
    for (int pass : {1, 3, 5, 8}) {
        o.pass_spp = pass;
        PathResult split = render_path(ts, o);
        ASSERT_EQ(whole.film.sum.size(), split.film.sum.size());
        EXPECT_EQ(0, std::memcmp(whole.film.sum.data(), split.film.sum.data(),
                                 whole.film.sum.size() * sizeof(DVec3)))
            << "passes of " << pass << " spp";
        EXPECT_EQ(whole.stats.rays, split.stats.rays);
    }
}

TEST(PathTracer, NonFiniteSamplesAreCountedNotWritten) {
    scene::Scene s = test::floor_and_area_light(16, 16);
    // A small patch on the floor that emits NaN upwards (towards the camera), and one infinity.
    s.materials.push_back(test::lambert_material("nan", Color(0.5f), Color(std::nanf(""))));
    s.materials.push_back(
        test::lambert_material("inf", Color(0.5f), Color(std::numeric_limits<float>::infinity())));
    s.objects.push_back(test::quad_object("nan", {-0.3f, 0.01f, -0.3f}, {-0.3f, 0.01f, 0.0f},
                                          {0.0f, 0.01f, 0.0f}, {0.0f, 0.01f, -0.3f}, 2));
    s.objects.push_back(test::quad_object("inf", {0.1f, 0.01f, 0.1f}, {0.1f, 0.01f, 0.3f},
                                          {0.3f, 0.01f, 0.3f}, {0.3f, 0.01f, 0.1f}, 3));
    TraceScene ts(s);
    PathOptions o;
    o.spp = 16;
    PathResult r = render_path(ts, o);
    EXPECT_GT(r.stats.nonfinite_samples, 0u);
    image::Image img = r.film.image();
    for (const Color& c : img.pixels) ASSERT_TRUE(is_finite(c));
    // Every sample is counted in its pixel, the non-finite ones as 0.
    for (uint32_t n : r.film.count) ASSERT_EQ(n, 16u);
}

TEST(PathTracer, TimeLimitAndStopFlag) {
    scene::Scene s = test::floor_and_area_light(8, 8);
    TraceScene ts(s);
    PathOptions o;
    o.spp = 0;
    o.time_limit = 0.3;
    PathResult r = render_path(ts, o);
    EXPECT_TRUE(r.stats.timed_out);
    EXPECT_GT(r.stats.spp, 0);
    EXPECT_LT(r.stats.seconds, 3.0);

    // The stop flag ends rendering after the pass in which it was raised.
    volatile std::sig_atomic_t stop = 0;
    o.spp = 1000000;
    o.time_limit = 0.0;
    o.stop = &stop;
    int passes = 0;
    o.on_pass = [&](const PathProgress& p, const Film& film) {
        ++passes;
        EXPECT_EQ(static_cast<int>(film.count[0]), p.spp_done);
        if (passes == 2) stop = 1;
    };
    r = render_path(ts, o);
    EXPECT_TRUE(r.stats.stopped);
    EXPECT_EQ(passes, 2);
    EXPECT_EQ(static_cast<int>(r.film.count[0]), r.stats.spp);
    EXPECT_THROW(
        [&] {
            PathOptions bad;
            bad.spp = 0;
            render_path(ts, bad);
        }(),
        std::invalid_argument);
}

/// Raises `flag` from another thread after `delay` (atomically, as render_path reads it).
std::thread raise_after(volatile std::sig_atomic_t& flag, std::chrono::milliseconds delay) {
    return std::thread([&flag, delay] {
        std::this_thread::sleep_for(delay);
        __atomic_store_n(&flag, 1, __ATOMIC_RELAXED);
    });
}

TEST(PathTracer, StopInsideAPassDropsThatPass) {
    // One pass of many samples: a stop raised during it is seen at the next tile, and the
    // film is left as before the pass (0 samples), not finished or half-filled.
    scene::Scene s = test::floor_and_area_light(32, 24);
    TraceScene ts(s);
    PathOptions o;
    o.spp = sanitized ? 1000 : 4000;  // 37 MB of pending samples
    o.pass_spp = o.spp;
    volatile std::sig_atomic_t stop = 0;
    o.stop = &stop;
    std::thread raiser = raise_after(stop, std::chrono::milliseconds(30));
    PathResult r = render_path(ts, o);
    raiser.join();
    EXPECT_TRUE(r.stats.stopped);
    EXPECT_EQ(r.stats.spp, 0);
    for (uint32_t n : r.film.count) ASSERT_EQ(n, 0u);
    for (const DVec3& v : r.film.sum) ASSERT_EQ(v, DVec3(0.0));
    // Each tile checks the flag before it starts: raised before the render, no ray is traced.
    PathResult none = render_path(ts, o);
    EXPECT_TRUE(none.stats.stopped);
    EXPECT_EQ(none.stats.rays, 0u);
}

TEST(PathTracer, StoppedAndContinuedRendersEqualUninterruptedOnes) {
    scene::Scene s = test::floor_and_area_light(24, 20);
    TraceScene ts(s);
    PathOptions o;
    o.seed = 5;
    o.spp = 100000;
    o.pass_spp = 3;
    for (int delay_ms : {5, 40, 90}) {
        volatile std::sig_atomic_t stop = 0;
        o.stop = &stop;
        std::thread raiser = raise_after(stop, std::chrono::milliseconds(delay_ms));
        PathResult stopped = render_path(ts, o);
        raiser.join();
        ASSERT_TRUE(stopped.stats.stopped);
        const int k = stopped.stats.spp;
        EXPECT_EQ(k % 3, 0) << "whole passes only";
        for (uint32_t n : stopped.film.count) ASSERT_EQ(n, static_cast<uint32_t>(k));

        PathOptions plain = o;
        plain.stop = nullptr;
        plain.pass_spp = 0;
        plain.spp = std::max(k, 1);
        if (k > 0) {
            EXPECT_TRUE(test::same_film(stopped.film, render_path(ts, plain).film)) << k << " spp";
        }
        // Continued to k + 7 samples (passes of another size): the same as rendering those.
        plain.spp = k + 7;
        PathResult continued = render_path(ts, plain, stopped.film);
        EXPECT_EQ(continued.stats.spp, k + 7);
        EXPECT_TRUE(test::same_film(continued.film, render_path(ts, plain).film))
            << k << " + 7 spp";
    }
    // A film of another size, or with more samples than asked, is refused.
    PathOptions plain;
    plain.spp = 2;
    PathResult two = render_path(ts, plain);
    plain.spp = 1;
    EXPECT_THROW(render_path(ts, plain, two.film), std::invalid_argument);
    EXPECT_THROW(render_path(ts, plain, Film(3, 3)), std::invalid_argument);
    // The same number: nothing to do, the film is returned as it was.
    plain.spp = 2;
    EXPECT_TRUE(test::same_film(render_path(ts, plain, two.film).film, two.film));
}

}  // namespace
}  // namespace illum::trace
