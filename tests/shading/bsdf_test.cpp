// The path tracer's BSDFs against closed forms: chi-square goodness of fit of every sampling
// routine against its pdf (one harness, chi2.h), reciprocity, directional albedo <= 1 (and its
// closed forms at normal incidence), the pdf's integral, the mirror, the dielectric (Fresnel
// frequencies, Snell's law, total internal reflection, 1/eta^2) and the material mapping.
#include "shading/bsdf.h"

#include "chi2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace illum::shading {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int chi2_samples = 200000;
#else
constexpr int chi2_samples = 1000000;
#endif

Vec3 direction(float theta_deg, float phi_deg = 0.0f) {
    float t = radians(theta_deg), p = radians(phi_deg);
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

struct Case {
    std::string name;
    Bsdf bsdf;
};

std::vector<Case> continuous_cases() {
    return {
        {"lambert", Bsdf::lambert(Color(0.5f, 0.6f, 0.7f))},
        {"phong s=1", Bsdf::phong_model(Color(0.3f), Color(0.6f), 1.0f)},
        {"phong s=20", Bsdf::phong_model(Color(0.4f), Color(0.5f), 20.0f)},
        {"phong lobe s=200", Bsdf::phong_model(Color(0.0f), Color(0.9f), 200.0f)},
        {"blinn-phong s=1", Bsdf::blinn_phong_model(Color(0.3f), Color(0.6f), 1.0f)},
        {"blinn-phong s=20", Bsdf::blinn_phong_model(Color(0.4f), Color(0.5f), 20.0f)},
        {"blinn-phong lobe s=200", Bsdf::blinn_phong_model(Color(0.0f), Color(0.9f), 200.0f)},
        {"pbr dielectric rough", Bsdf::pbr_model(Color(0.8f, 0.5f, 0.2f), 0.0f, 0.9f)},
        {"pbr dielectric smooth", Bsdf::pbr_model(Color(0.3f, 0.6f, 0.9f), 0.0f, 0.2f)},
        {"pbr metal", Bsdf::pbr_model(Color(0.95f, 0.7f, 0.3f), 1.0f, 0.4f)},
        {"pbr half metal", Bsdf::pbr_model(Color(0.6f), 0.5f, 0.6f)},
        {"pbr smooth metal", Bsdf::pbr_model(Color(0.9f), 1.0f, 0.15f)},
    };
}

// Outgoing directions: near normal, oblique, grazing, and from the back side (two-sided).
const float wo_thetas[] = {5.0f, 45.0f, 80.0f, 130.0f};

std::vector<Case> chi2_cases() {
    std::vector<Case> cases = continuous_cases();
    Bsdf mixture = Bsdf::phong_model(Color(0.3f), Color(0.3f), 10.0f);
    mixture.mirror = Color(0.2f);
    mixture.finalize();
    cases.push_back({"diffuse + phong + mirror", mixture});
    return cases;
}

class BsdfChi2 : public ::testing::TestWithParam<int> {};

// Every sampling routine against its pdf, for each outgoing direction.
TEST_P(BsdfChi2, SamplingMatchesPdf) {
    const std::vector<Case> cases = chi2_cases();
    const Case& c = cases[static_cast<size_t>(GetParam())];
    // Šidák over every chi-square run of this file.
    const int tests = static_cast<int>(cases.size() * std::size(wo_thetas));
    const double alpha = test::sidak_alpha(0.01, tests);
    int run = GetParam() * static_cast<int>(std::size(wo_thetas));
    for (float theta : wo_thetas) {
        Vec3 wo = direction(theta, 30.0f);
        // The lobe choice from its own generator, independent of the harness's 2D samples.
        std::mt19937 lobe_rng(static_cast<uint32_t>(1234 + run));
        std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
        test::Chi2Options o;
        o.samples = chi2_samples;
        o.seed = static_cast<uint32_t>(run + 1);
        // Enough quadrature points per cell for the sharpest lobe (GGX at alpha 0.0225, a few
        // hundredths of a radian wide; sharper lobes need finer cells than these).
        o.sub = 32;
        auto result = test::chi2_test(
            [&](Vec2 u) -> std::optional<Vec3> {
                auto s = c.bsdf.sample(wo, uniform(lobe_rng), u);
                if (!s || s->delta) return std::nullopt;
                return s->wi;
            },
            [&](const Vec3& wi) { return static_cast<double>(c.bsdf.pdf(wo, wi)); }, o);
        ++run;
        EXPECT_GT(result.p_value, alpha) << c.name << ", theta_o " << theta << ": chi2 "
                                         << result.statistic << ", dof " << result.dof << "\n"
                                         << result.table;
        EXPECT_LE(result.pdf_integral, 1.0 + 2e-3) << c.name << ", theta_o " << theta;
    }
}

INSTANTIATE_TEST_SUITE_P(AllBsdfs, BsdfChi2, ::testing::Range(0, 13));

TEST(BsdfSample, WeightIsValueTimesCosineOverPdf) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    for (const Case& c : continuous_cases()) {
        for (float theta : wo_thetas) {
            Vec3 wo = direction(theta, 10.0f);
            for (int i = 0; i < 1000; ++i) {
                auto s = c.bsdf.sample(wo, uniform(rng), {uniform(rng), uniform(rng)});
                if (!s) continue;
                ASSERT_FALSE(s->delta);
                EXPECT_NEAR(s->pdf, c.bsdf.pdf(wo, s->wi), 1e-3f * s->pdf) << c.name;
                Color f = c.bsdf.eval(wo, s->wi);
                for (int k = 0; k < 3; ++k) {
                    EXPECT_NEAR(s->f[k], f[k], 1e-4f * (1.0f + f[k])) << c.name;
                    EXPECT_NEAR(s->weight[k], f[k] * std::abs(s->wi.z) / s->pdf,
                                1e-3f * (1.0f + s->weight[k]))
                        << c.name;
                }
                EXPECT_GT(s->wi.z * wo.z, 0.0f) << c.name << ": opaque lobes reflect";
            }
        }
    }
}

TEST(BsdfEval, Reciprocity) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    for (const Case& c : continuous_cases()) {
        for (int i = 0; i < 2000; ++i) {
            Vec3 a = square_to_uniform_sphere({uniform(rng), uniform(rng)});
            Vec3 b = square_to_uniform_sphere({uniform(rng), uniform(rng)});
            Color fab = c.bsdf.eval(a, b), fba = c.bsdf.eval(b, a);
            for (int k = 0; k < 3; ++k) {
                ASSERT_NEAR(fab[k], fba[k], 1e-5f * (1.0f + fab[k])) << c.name;
            }
        }
    }
}

/// The directional albedo integral of f |cos theta_i| over the sphere by stratified uniform
/// sphere sampling (independent of the BSDF's own sampling), and its standard error.
std::pair<Color, Color> albedo(const Bsdf& bsdf, const Vec3& wo, int n = 512) {
    Color sum(0.0f), sum_sq(0.0f);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            Vec2 u((static_cast<float>(i) + 0.5f) / static_cast<float>(n),
                   (static_cast<float>(j) + 0.5f) / static_cast<float>(n));
            Vec3 wi = square_to_uniform_sphere(u);
            Color v = bsdf.eval(wo, wi) * std::abs(wi.z) * (4.0f * pi);
            sum += v;
            sum_sq += v * v;
        }
    }
    float count = static_cast<float>(n) * static_cast<float>(n);
    Color mean = sum / count;
    Color se = glm::sqrt(glm::max(sum_sq / count - mean * mean, Color(0.0f)) / count);
    return {mean, se};
}

TEST(BsdfAlbedo, AtMostOneAndClosedFormsAtNormalIncidence) {
    const float shininesses[] = {0.0f, 1.0f, 5.0f, 30.0f, 100.0f};
    for (float s : shininesses) {
        // Energy-conserving extremes: kd + ks = 1.
        Bsdf bsdfs[] = {Bsdf::phong_model(Color(0.0f), Color(1.0f), s),
                        Bsdf::blinn_phong_model(Color(0.0f), Color(1.0f), s),
                        Bsdf::phong_model(Color(0.5f), Color(0.5f), s),
                        Bsdf::blinn_phong_model(Color(0.3f), Color(0.7f), s)};
        for (const Bsdf& b : bsdfs) {
            for (float theta : {0.0f, 30.0f, 60.0f, 85.0f, 150.0f}) {
                auto [a, se] = albedo(b, direction(theta, 20.0f), s >= 30.0f ? 1024 : 512);
                EXPECT_LE(a.x, 1.0f + 3.0f * se.x + 2e-3f)
                    << to_string(b.glossy_model) << " s " << s << " theta " << theta;
            }
            // At normal incidence the lobe's albedo is ks exactly (both normalisations), so the
            // whole BSDF's is kd + ks = 1. The numerical integral is accurate to ~1e-3 here.
            if (s <= 30.0f) {
                auto [a, se] = albedo(b, Vec3(0.0f, 0.0f, 1.0f), 1024);
                EXPECT_NEAR(a.x, 1.0f, 3.0f * se.x + 3e-3f)
                    << to_string(b.glossy_model) << " s " << s;
            }
        }
    }
    auto [a, se] = albedo(Bsdf::lambert(Color(0.25f, 0.5f, 0.75f)), direction(40.0f));
    EXPECT_NEAR(a.x, 0.25f, 1e-3f);
    EXPECT_NEAR(a.y, 0.5f, 1e-3f);
    EXPECT_NEAR(a.z, 0.75f, 1e-3f);
}

// glTF's BRDF. A metal is single-scattering GGX, which only loses energy: no albedo above 1 at
// any angle. The glTF dielectric weights its diffuse part by 1 - F(v.h) (not by the specular
// part's albedo), so its albedo exceeds 1 towards grazing angles (measured: 1.03 at 60 degrees,
// 1.30 at 85 for a white base; docs/path-tracing.md): at most 1 up to 45 degrees from the
// normal. A white metal at normal incidence keeps nearly all of its energy when smooth, and a
// black dielectric reflects only its Fresnel part (about 4 % head-on).
TEST(BsdfAlbedo, PbrAtMostOne) {
    for (float roughness : {0.1f, 0.3f, 0.6f, 1.0f}) {
        for (float metallic : {0.0f, 0.5f, 1.0f}) {
            Bsdf b = Bsdf::pbr_model(Color(1.0f), metallic, roughness);
            for (float theta : {0.0f, 30.0f, 45.0f, 60.0f, 85.0f, 135.0f, 150.0f}) {
                const float from_normal = std::min(theta, 180.0f - theta);
                if (metallic < 1.0f && from_normal > 45.0f) continue;
                auto [a, se] = albedo(b, direction(theta, 20.0f), roughness < 0.3f ? 1024 : 512);
                EXPECT_LE(a.x, 1.0f + 3.0f * se.x + 2e-3f)
                    << "roughness " << roughness << " metallic " << metallic << " theta " << theta;
            }
        }
    }
    auto [white, se_w] = albedo(Bsdf::pbr_model(Color(1.0f), 1.0f, 0.3f), direction(0.0f), 1024);
    EXPECT_GT(white.x, 0.95f);
    auto [black, se_b] = albedo(Bsdf::pbr_model(Color(0.0f), 0.0f, 0.5f), direction(0.0f), 1024);
    EXPECT_NEAR(black.x, 0.04f, 0.01f);
}

/// Midpoint quadrature of f over the sphere in (cos theta, phi), n x 2n cells.
template <class F>
double sphere_integral(F&& f, int n = 1024) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < 2 * n; ++j) {
            double z = -1.0 + 2.0 * (i + 0.5) / n;
            double phi = 2.0 * M_PI * (j + 0.5) / (2 * n);
            double r = std::sqrt(1.0 - z * z);
            Vec3 wi(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                    static_cast<float>(z));
            sum += f(wi);
        }
    }
    return sum * (2.0 / n) * (2.0 * M_PI / (2 * n));
}

// The weak white furnace (Heitz 2014): the visible normals' density, D(h) G1(wo) (wo.h) / wo.z,
// integrates to 1 over the half vectors; as a density of the reflected direction,
// G1 D / (4 wo.z), it integrates to 1 over the whole sphere. This ties D and G1 together.
TEST(PbrLobe, WeakWhiteFurnace) {
    for (float roughness : {0.4f, 0.6f, 0.9f}) {
        PbrLobe lobe{Color(1.0f), Color(1.0f), 1.0f, pbr_alpha(roughness)};
        for (float theta : {0.0f, 40.0f, 75.0f}) {
            const Vec3 wo = direction(theta, 15.0f);
            const double integral = sphere_integral([&](const Vec3& wi) {
                Vec3 h = glm::normalize(wo + wi);
                if (glm::dot(wo, h) <= 0.0f || h.z <= 0.0f) return 0.0;
                return static_cast<double>(lobe.specular_pdf(wo, h));
            });
            EXPECT_NEAR(integral, 1.0, 1e-2) << "roughness " << roughness << " theta " << theta;
        }
    }
}

// Every sampled visible normal faces wo, and faces up.
TEST(PbrLobe, VisibleNormalsFaceTheViewer) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    PbrLobe lobe{Color(1.0f), Color(1.0f), 1.0f, pbr_alpha(0.7f)};
    for (float theta : {1.0f, 45.0f, 89.0f}) {
        const Vec3 wo = direction(theta, 70.0f);
        for (int i = 0; i < 10000; ++i) {
            Vec3 h = lobe.sample_visible_normal(wo, {uniform(rng), uniform(rng)});
            ASSERT_GE(glm::dot(h, wo), -1e-5f);
            ASSERT_GT(h.z, 0.0f);
            ASSERT_NEAR(glm::length(h), 1.0f, 1e-5f);
        }
    }
}

/// Midpoint quadrature of the pdf over the sphere.
double pdf_integral(const Bsdf& b, const Vec3& wo, int n = 1024) {
    return sphere_integral([&](const Vec3& wi) { return b.pdf(wo, wi); }, n);
}

TEST(BsdfPdf, IntegratesToOne) {
    const Vec3 normal(0.0f, 0.0f, 1.0f);
    EXPECT_NEAR(pdf_integral(Bsdf::lambert(Color(0.5f)), direction(60.0f)), 1.0, 1e-4);
    EXPECT_NEAR(pdf_integral(Bsdf::lambert(Color(0.5f)), direction(120.0f)), 1.0, 1e-4);
    for (float s : {1.0f, 10.0f, 50.0f}) {
        // Phong's lobe around the mirror direction of the normal lies above the surface.
        EXPECT_NEAR(pdf_integral(Bsdf::phong_model(Color(0.0f), Color(1.0f), s), normal), 1.0, 2e-3)
            << s;
        // Blinn-Phong at normal incidence: half vectors beyond 45 degrees reflect under the
        // surface, so the pdf integrates to 1 - P(theta_h > 45) = 1 - 2^(-(s + 1) / 2).
        EXPECT_NEAR(pdf_integral(Bsdf::blinn_phong_model(Color(0.0f), Color(1.0f), s), normal),
                    1.0 - std::pow(2.0, -(s + 1.0) / 2.0), 2e-3)
            << s;
        // A mixture with diffuse: p_diffuse * 1 + p_glossy * (the lobe's integral) <= 1.
        EXPECT_LE(pdf_integral(Bsdf::phong_model(Color(0.5f), Color(0.5f), s), direction(70.0f)),
                  1.0 + 1e-3);
    }
}

TEST(Mirror, ReflectsWithItsColour) {
    Bsdf m = Bsdf::perfect_mirror(Color(0.9f, 0.5f, 0.1f));
    Vec3 wo = direction(35.0f, 70.0f);
    auto s = m.sample(wo, 0.3f, {0.2f, 0.7f});
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->delta);
    EXPECT_NEAR(s->wi.x, -wo.x, 1e-6f);
    EXPECT_NEAR(s->wi.y, -wo.y, 1e-6f);
    EXPECT_NEAR(s->wi.z, wo.z, 1e-6f);
    EXPECT_NEAR(s->weight.x, 0.9f, 1e-6f);
    EXPECT_NEAR(s->weight.y, 0.5f, 1e-6f);
    EXPECT_NEAR(s->weight.z, 0.1f, 1e-6f);
    EXPECT_EQ(m.eval(wo, s->wi), Color(0.0f));  // a delta lobe has no finite value
    EXPECT_EQ(m.pdf(wo, s->wi), 0.0f);
}

/// Fresnel for unpolarised light from the closed form (Cook-Torrance), independent of optics.h.
double fresnel_closed_form(double cos_i, double eta) {
    double g2 = eta * eta + cos_i * cos_i - 1.0;
    if (g2 < 0.0) return 1.0;
    double g = std::sqrt(g2), c = cos_i;
    double a = (g - c) / (g + c);
    double b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    return 0.5 * a * a * (1.0 + b * b);
}

TEST(Dielectric, FresnelFrequenciesSnellAndRadianceScaling) {
    const float ior = 1.5f;
    Bsdf glass = Bsdf::dielectric(ior);
    const int n = 200000;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    const int tests = 4;
    for (float theta : {0.0f, 40.0f, 75.0f, 140.0f /* from inside */}) {
        Vec3 wo = direction(theta, 15.0f);
        bool outside = wo.z > 0.0f;
        double eta = outside ? ior : 1.0 / ior;
        double cos_i = std::abs(wo.z);
        double f = fresnel_closed_form(cos_i, eta);
        int reflected = 0;
        for (int i = 0; i < n; ++i) {
            auto s = glass.sample(wo, uniform(rng), {uniform(rng), uniform(rng)});
            ASSERT_TRUE(s);
            ASSERT_TRUE(s->delta);
            if (s->wi.z * wo.z > 0.0f) {
                ++reflected;
                EXPECT_NEAR(s->wi.x, -wo.x, 1e-6f);
                EXPECT_NEAR(s->weight.x, 1.0f, 1e-5f);
            } else {
                // Snell: sin_t = sin_i / eta, in the plane of incidence, opposite side.
                double sin_i = std::sqrt(1.0 - cos_i * cos_i);
                double sin_t = std::sqrt(1.0 - static_cast<double>(s->wi.z) * s->wi.z);
                EXPECT_NEAR(sin_t, sin_i / eta, 1e-5);
                EXPECT_LE(s->wi.x * wo.x, 0.0f);
                // Radiance scaling 1 / eta^2 for transport from the camera.
                EXPECT_NEAR(s->weight.x, 1.0 / (eta * eta), 1e-5);
                EXPECT_NEAR(s->eta, eta, 1e-6);
            }
        }
        // One-degree-of-freedom chi-square (two cells) against F.
        double e_r = n * f, e_t = n * (1.0 - f);
        double chi2 = (reflected - e_r) * (reflected - e_r) / std::max(e_r, 1e-9) +
                      (n - reflected - e_t) * (n - reflected - e_t) / std::max(e_t, 1e-9);
        EXPECT_GT(test::chi2_p_value(chi2, 1), test::sidak_alpha(0.01, tests))
            << "theta " << theta << ": reflected " << reflected << " of " << n << ", F " << f;
    }
}

TEST(Dielectric, TotalInternalReflectionBeyondTheCriticalAngle) {
    Bsdf glass = Bsdf::dielectric(1.5f);
    // From inside (back side), critical angle asin(1 / 1.5) = 41.8 degrees.
    for (float theta_inside : {42.5f, 60.0f, 89.0f}) {
        Vec3 wo = direction(180.0f - theta_inside);
        for (float u : {0.0f, 0.5f, 0.999f}) {
            auto s = glass.sample(wo, u, {0.5f, 0.5f});
            ASSERT_TRUE(s);
            EXPECT_LT(s->wi.z, 0.0f) << "stays inside";
            EXPECT_NEAR(s->weight.x, 1.0f, 1e-5f);
        }
    }
    // Just inside the critical angle some light leaves.
    Vec3 wo = direction(180.0f - 41.0f);
    auto s = glass.sample(wo, 0.999f, {0.5f, 0.5f});
    ASSERT_TRUE(s);
    EXPECT_GT(s->wi.z, 0.0f);
}

TEST(MaterialMapping, KeepsTheLecturesMeaning) {
    scene::Material m;
    m.diffuse = Color(0.6f, 0.3f, 0.2f);
    m.specular = Color(0.3f);
    m.shininess = 20.0f;
    Bsdf phong = bsdf_from_material(m, scene::IlluminationModel::Phong);
    EXPECT_EQ(phong.glossy_model, GlossyModel::Phong);
    EXPECT_EQ(phong.diffuse.albedo, m.diffuse);
    EXPECT_EQ(phong.phong.ks, m.specular);
    EXPECT_EQ(bsdf_from_material(m, scene::IlluminationModel::OpenGL).glossy_model,
              GlossyModel::BlinnPhong);
    EXPECT_EQ(bsdf_from_material(m, scene::IlluminationModel::BlinnPhong).glossy_model,
              GlossyModel::BlinnPhong);
    Bsdf lambert = bsdf_from_material(m, scene::IlluminationModel::Lambert);
    EXPECT_EQ(lambert.glossy_model, GlossyModel::None);
    EXPECT_EQ(lambert.p_glossy, 0.0f);

    // kd + ks + r + t = (1.6, 1.3, 1.2): everything divided by 1.6.
    m.diffuse = Color(0.8f, 0.5f, 0.4f);
    m.specular = Color(0.5f);
    m.reflectivity = Color(0.2f);
    m.transmission = Color(0.1f);
    m.ior = 1.33f;
    Bsdf b = bsdf_from_material(m, scene::IlluminationModel::Phong);
    EXPECT_NEAR(b.diffuse.albedo.x, 0.5f, 1e-6f);
    EXPECT_NEAR(b.phong.ks.x, 0.5f / 1.6f, 1e-6f);
    EXPECT_NEAR(b.mirror.x, 0.2f / 1.6f, 1e-6f);
    EXPECT_NEAR(b.transmission.x, 0.1f / 1.6f, 1e-6f);
    EXPECT_NEAR(b.ior, 1.33f, 1e-6f);
    EXPECT_NEAR(b.p_diffuse + b.p_glossy + b.p_mirror + b.p_dielectric, 1.0f, 1e-6f);

    // A texel modulates kd only.
    scene::Material t;
    t.diffuse = Color(0.5f);
    t.specular = Color(0.2f);
    Bsdf tex = bsdf_from_material(t, scene::IlluminationModel::Phong, Color(1.0f, 0.5f, 0.0f));
    EXPECT_EQ(tex.diffuse.albedo, Color(0.5f, 0.25f, 0.0f));
    EXPECT_EQ(tex.phong.ks, Color(0.2f));

    // Black: nothing to sample.
    scene::Material black;
    black.diffuse = Color(0.0f);
    EXPECT_TRUE(bsdf_from_material(black, scene::IlluminationModel::Lambert).is_black());
}

}  // namespace
}  // namespace illum::shading
