// Hand-computed values for every term of every illumination model (issue 2, section 5).
//
// Each expected value is worked out in the comment above it from the equation in
// shading/illumination.h; none is obtained by calling the function under test a second time.
// Geometry is chosen so the numbers are short: n = +z at the origin, lights along simple axes,
// angles of 45, 22.5 and 60 degrees.
#include "shading/illumination.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace illum::shading {
namespace {

using scene::IlluminationModel;

// Float evaluation of sqrt, normalize and pow is accurate to a few ulps near 1.
constexpr float tol = 1e-6f;
const float inv_sqrt2 = 1.0f / std::sqrt(2.0f);  // cos 45°

void expect_color_near(const Color& actual, const Color& expected, float eps = tol) {
    EXPECT_NEAR(actual.x, expected.x, eps) << "actual " << to_string(actual);
    EXPECT_NEAR(actual.y, expected.y, eps) << "actual " << to_string(actual);
    EXPECT_NEAR(actual.z, expected.z, eps) << "actual " << to_string(actual);
}

void expect_vec_near(const Vec3& actual, const Vec3& expected, float eps = tol) {
    expect_color_near(actual, expected, eps);
}

scene::Light directional(Vec3 towards_light) {
    scene::Light l;
    l.position = Vec4(towards_light, 0.0f);
    return l;
}

scene::Light point(Vec3 at) {
    scene::Light l;
    l.position = Vec4(at, 1.0f);
    return l;
}

/// A material that isolates one term: everything zero except what the test sets.
scene::Material black() {
    scene::Material m;
    m.ambient = m.diffuse = m.specular = m.emission = Color(0.0f);
    m.shininess = 0.0f;
    return m;
}

LightTerm term(IlluminationModel model, const scene::Light& light, const scene::Material& m,
               Vec3 p = Vec3(0.0f), Vec3 n = Vec3(0, 0, 1), Vec3 v = Vec3(0, 0, 1)) {
    return light_term(model, p, n, v, m, prepare_light(light));
}

const IlluminationModel all_models[] = {IlluminationModel::Phong, IlluminationModel::BlinnPhong,
                                        IlluminationModel::Lambert, IlluminationModel::OpenGL};

// ---------------------------------------------------------------------------------------------
// prepare_light

TEST(PrepareLight, DirectionalPositionIsNormalised) {
    // w = 0: (0, 3, 4) / 5 = (0, 0.6, 0.8).
    PreparedLight p = prepare_light(directional(Vec3(0, 3, 4)));
    EXPECT_TRUE(p.directional);
    expect_vec_near(p.position, Vec3(0.0f, 0.6f, 0.8f));
}

TEST(PrepareLight, HomogeneousPointIsDividedByW) {
    // (0, 0, 4, 2) is the point (0, 0, 2).
    scene::Light l;
    l.position = Vec4(0, 0, 4, 2);
    PreparedLight p = prepare_light(l);
    EXPECT_FALSE(p.directional);
    expect_vec_near(p.position, Vec3(0, 0, 2));
}

TEST(PrepareLight, SpotConstants) {
    // cutoff 60° -> cos = 0.5; direction (0, 0, -2) -> unit (0, 0, -1); 180 = not a spot.
    scene::Light l = point(Vec3(0, 0, 2));
    l.spot_cutoff = 60.0f;
    l.spot_direction = Vec3(0, 0, -2);
    PreparedLight p = prepare_light(l);
    EXPECT_TRUE(p.spot);
    EXPECT_NEAR(p.cos_cutoff, 0.5f, tol);
    expect_vec_near(p.spot_direction, Vec3(0, 0, -1));
    EXPECT_FALSE(prepare_light(point(Vec3(1))).spot);
}

// ---------------------------------------------------------------------------------------------
// Emission and global ambient: the same in every model, and there without any light.

TEST(Emission, AddedUnlitInEveryModel) {
    // No lights, global ambient 0: I = emission = (0.1, 0.2, 0.3).
    scene::Material m = black();
    m.emission = Color(0.1f, 0.2f, 0.3f);
    for (IlluminationModel model : all_models) {
        Breakdown b =
            shade_explained({model, Color(0.0f)}, Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1), m, {});
        expect_color_near(b.emission, Color(0.1f, 0.2f, 0.3f));
        expect_color_near(b.total, Color(0.1f, 0.2f, 0.3f));
        EXPECT_TRUE(b.lights.empty());
    }
}

TEST(GlobalAmbient, ScalesKa) {
    // global_ambient * ka = 0.2 * (0.5, 0.25, 1) = (0.1, 0.05, 0.2), independent of n and v.
    scene::Material m = black();
    m.ambient = Color(0.5f, 0.25f, 1.0f);
    for (IlluminationModel model : all_models) {
        Breakdown b =
            shade_explained({model, Color(0.2f)}, Vec3(0), Vec3(0, 0, -1), Vec3(1, 0, 0), m, {});
        expect_color_near(b.global_ambient, Color(0.1f, 0.05f, 0.2f));
        expect_color_near(b.total, Color(0.1f, 0.05f, 0.2f));
    }
}

TEST(GlobalAmbient, DefaultIsPointTwo) {
    EXPECT_EQ(LightingSettings{}.global_ambient, Color(0.2f));
    EXPECT_EQ(scene::RenderSettings{}.global_ambient, Color(0.2f));
}

// ---------------------------------------------------------------------------------------------
// Per-light ambient, diffuse and specular.

TEST(LightAmbient, IsLaTimesKaWhateverTheFacing) {
    // La ka = 0.5 * (0.2, 0.4, 0.6) = (0.1, 0.2, 0.3). The light is behind the surface
    // (n.l = -1): the ambient term does not depend on n.l.
    scene::Light light = directional(Vec3(0, 0, -1));
    light.ambient = Color(0.5f);
    scene::Material m = black();
    m.ambient = Color(0.2f, 0.4f, 0.6f);
    for (IlluminationModel model : all_models) {
        LightTerm t = term(model, light, m);
        expect_color_near(t.ambient, Color(0.1f, 0.2f, 0.3f));
        EXPECT_NEAR(t.n_dot_l, -1.0f, tol);
        expect_color_near(t.diffuse, Color(0.0f));
    }
}

TEST(LightDiffuse, LambertCosine) {
    // l = (0, 1, 1) / sqrt 2, n = z: n.l = cos 45° = 0.70710678.
    // Ld kd max(0, n.l) = (1, 0.5, 0.25) * 0.8 * 0.70710678 = (0.56568542, 0.28284271, 0.14142136).
    scene::Light light = directional(Vec3(0, 1, 1));
    light.diffuse = Color(1.0f, 0.5f, 0.25f);
    scene::Material m = black();
    m.diffuse = Color(0.8f);
    for (IlluminationModel model : all_models) {
        LightTerm t = term(model, light, m);
        expect_vec_near(t.l, Vec3(0.0f, inv_sqrt2, inv_sqrt2));
        EXPECT_NEAR(t.n_dot_l, 0.70710678f, tol);
        expect_color_near(t.diffuse, Color(0.56568542f, 0.28284271f, 0.14142136f));
    }
}

TEST(LightDiffuse, ZeroWhenFacingAway) {
    // l = (0, 1, -1) / sqrt 2: n.l = -0.707 -> max(0, n.l) = 0.
    scene::Light light = directional(Vec3(0, 1, -1));
    scene::Material m = black();
    m.diffuse = Color(1.0f);
    for (IlluminationModel model : all_models) {
        expect_color_near(term(model, light, m).diffuse, Color(0.0f));
    }
}

TEST(Phong, ReflectionVectorAndHighlight) {
    // l = (0, 1, 1)/sqrt 2, n = z: r = 2 (n.l) n - l = 2 (1/sqrt 2) z - l = (0, -1, 1)/sqrt 2.
    // With v = r: r.v = 1, so specular = 1^s ks Ls = ks Ls = 0.5 * (1, 0.5, 0.25).
    scene::Light light = directional(Vec3(0, 1, 1));
    light.specular = Color(1.0f, 0.5f, 0.25f);
    scene::Material m = black();
    m.specular = Color(0.5f);
    m.shininess = 10.0f;
    Vec3 v = Vec3(0, -1, 1) * inv_sqrt2;
    LightTerm t = term(IlluminationModel::Phong, light, m, Vec3(0), Vec3(0, 0, 1), v);
    expect_vec_near(t.r_or_h, Vec3(0.0f, -inv_sqrt2, inv_sqrt2));
    EXPECT_NEAR(t.spec_cos, 1.0f, tol);
    EXPECT_TRUE(t.highlight);
    expect_color_near(t.specular, Color(0.5f, 0.25f, 0.125f));
}

TEST(Phong, UsesRDotVNotNDotH) {
    // Same l, v = z. Phong: r.v = (0, -1, 1)/sqrt 2 . z = cos 45°; s = 2 -> 0.5.
    // (Blinn-Phong would give cos^2 22.5° = 0.85355339 here; see the next test.)
    scene::Light light = directional(Vec3(0, 1, 1));
    scene::Material m = black();
    m.specular = Color(1.0f);
    m.shininess = 2.0f;
    LightTerm t = term(IlluminationModel::Phong, light, m);
    EXPECT_NEAR(t.spec_cos, 0.70710678f, tol);
    expect_color_near(t.specular, Color(0.5f));
}

TEST(BlinnPhong, UsesNDotH) {
    // l = (0, 1, 1)/sqrt 2, v = z: l + v = (0, 0.70710678, 1.70710678), |l + v| = 1.84775907,
    // h = (0, 0.38268343, 0.92387953) (the half-angle, 22.5° from n).
    // n.h = cos 22.5° = 0.92387953; s = 2 -> cos^2 22.5° = (1 + cos 45°) / 2 = 0.85355339.
    scene::Light light = directional(Vec3(0, 1, 1));
    scene::Material m = black();
    m.specular = Color(1.0f);
    m.shininess = 2.0f;
    for (IlluminationModel model : {IlluminationModel::BlinnPhong, IlluminationModel::OpenGL}) {
        LightTerm t = term(model, light, m);
        expect_vec_near(t.r_or_h, Vec3(0.0f, 0.38268343f, 0.92387953f));
        EXPECT_NEAR(t.spec_cos, 0.92387953f, tol);
        expect_color_near(t.specular, Color(0.85355339f));
    }
}

TEST(BlinnPhong, HighlightAtHalfway) {
    // n = z, l and v mirrored about n: l = (0, 1, 1)/sqrt 2, v = (0, -1, 1)/sqrt 2.
    // l + v = (0, 0, sqrt 2) exactly (the y parts cancel), so h = z and n.h = 1:
    // specular = 1^s ks Ls = ks Ls exactly, = 0.5 * (1, 0.5, 0.25) = (0.5, 0.25, 0.125).
    scene::Light light = directional(Vec3(0, 1, 1));
    light.specular = Color(1.0f, 0.5f, 0.25f);
    scene::Material m = black();
    m.specular = Color(0.5f);
    m.shininess = 10.0f;
    Vec3 v = Vec3(0, -1, 1) * inv_sqrt2;
    LightTerm t = term(IlluminationModel::BlinnPhong, light, m, Vec3(0), Vec3(0, 0, 1), v);
    EXPECT_EQ(t.r_or_h, Vec3(0, 0, 1));
    EXPECT_EQ(t.spec_cos, 1.0f);
    EXPECT_EQ(t.specular, m.specular * light.specular);
    EXPECT_EQ(t.specular, Color(0.5f, 0.25f, 0.125f));
}

TEST(Lambert, HasNoSpecular) {
    // A perfect highlight for every other model (l = v = n), ks = Ls = 1: Lambert still gives
    // specular 0 and no r/h vector; diffuse = Ld kd (n.l = 1) = 0.8.
    scene::Light light = directional(Vec3(0, 0, 1));
    scene::Material m = black();
    m.diffuse = Color(0.8f);
    m.specular = Color(1.0f);
    m.shininess = 1.0f;
    LightTerm t = term(IlluminationModel::Lambert, light, m);
    expect_color_near(t.specular, Color(0.0f));
    EXPECT_EQ(t.r_or_h, Vec3(0.0f));
    expect_color_near(t.diffuse, Color(0.8f));
    // The same light gives ks Ls = 1 in the other models.
    EXPECT_NEAR(term(IlluminationModel::Phong, light, m).specular.x, 1.0f, tol);
}

// ---------------------------------------------------------------------------------------------
// Point (w = 1) against directional (w = 0), attenuation.

TEST(LightPosition, PointVersusDirectional) {
    // Surface point p = (1, 0, 0), n = z.
    //   w = 1 at (1, 0, 1): l = (light - p)/|light - p| = (0, 0, 1), n.l = 1, d = 1.
    //   w = 0 at (1, 0, 1): l = (1, 0, 1)/sqrt 2 whatever p, n.l = 0.70710678, d unused (0).
    // diffuse = Ld kd n.l with Ld = kd = 1: 1 and 0.70710678.
    scene::Material m = black();
    m.diffuse = Color(1.0f);
    Vec3 p(1, 0, 0);
    LightTerm pt = term(IlluminationModel::OpenGL, point(Vec3(1, 0, 1)), m, p);
    LightTerm dir = term(IlluminationModel::OpenGL, directional(Vec3(1, 0, 1)), m, p);
    expect_vec_near(pt.l, Vec3(0, 0, 1));
    EXPECT_NEAR(pt.distance, 1.0f, tol);
    expect_color_near(pt.diffuse, Color(1.0f));
    expect_vec_near(dir.l, Vec3(inv_sqrt2, 0.0f, inv_sqrt2));
    EXPECT_EQ(dir.distance, 0.0f);
    expect_color_near(dir.diffuse, Color(0.70710678f));
}

TEST(Attenuation, AtDistanceTwo) {
    // Point light at (0, 0, 2), p = 0: d = 2. [kc, kl, kq] = [1, 0.5, 0.25]:
    // f_att = 1 / (1 + 0.5*2 + 0.25*4) = 1/3. It scales all three terms:
    //   ambient  = 1/3 La ka = 1/3 * 0.6 * 0.5 = 0.1
    //   diffuse  = 1/3 Ld kd (n.l = 1) = 1/3 * 0.9 = 0.3
    //   specular = 1/3 Ls ks (h = z, n.h = 1) = 1/3 * 0.3 = 0.1
    scene::Light light = point(Vec3(0, 0, 2));
    light.attenuation = Vec3(1.0f, 0.5f, 0.25f);
    light.ambient = Color(0.6f);
    scene::Material m = black();
    m.ambient = Color(0.5f);
    m.diffuse = Color(0.9f);
    m.specular = Color(0.3f);
    m.shininess = 5.0f;
    for (IlluminationModel model :
         {IlluminationModel::Phong, IlluminationModel::BlinnPhong, IlluminationModel::OpenGL}) {
        LightTerm t = term(model, light, m);
        EXPECT_NEAR(t.distance, 2.0f, tol);
        EXPECT_NEAR(t.attenuation, 1.0f / 3.0f, tol);
        expect_color_near(t.ambient, Color(0.1f));
        expect_color_near(t.diffuse, Color(0.3f));
        expect_color_near(t.specular, Color(0.1f));
    }
}

TEST(Attenuation, EachCoefficient) {
    // d = 2: kc alone 4 -> 1/4; kl alone 2 -> 1/(2*2) = 1/4; kq alone 1 -> 1/(1*4) = 1/4.
    for (Vec3 k : {Vec3(4, 0, 0), Vec3(0, 2, 0), Vec3(0, 0, 1)}) {
        scene::Light light = point(Vec3(0, 0, 2));
        light.attenuation = k;
        EXPECT_NEAR(term(IlluminationModel::OpenGL, light, black()).attenuation, 0.25f, tol)
            << to_string(k);
    }
}

TEST(Attenuation, NotAppliedToDirectionalLights) {
    // w = 0: f_att = 1 whatever the coefficients (OpenGL applies them to positional lights
    // only). diffuse = Ld kd n.l = 1 * 0.9 * 1 = 0.9.
    scene::Light light = directional(Vec3(0, 0, 2));
    light.attenuation = Vec3(1.0f, 0.5f, 0.25f);
    scene::Material m = black();
    m.diffuse = Color(0.9f);
    LightTerm t = term(IlluminationModel::OpenGL, light, m);
    EXPECT_EQ(t.attenuation, 1.0f);
    expect_color_near(t.diffuse, Color(0.9f));
}

// ---------------------------------------------------------------------------------------------
// Spot lights.

/// A spot at (0, 0, 2) pointing down -z with the given cutoff; the surface point on the x axis
/// at angle `theta_deg` off the spot axis as seen from the light: p = (2 tan theta, 0, 0).
LightTerm spot_term(float cutoff_deg, float exponent, float theta_deg, scene::Light light) {
    light.spot_cutoff = cutoff_deg;
    light.spot_exponent = exponent;
    light.spot_direction = Vec3(0, 0, -1);
    scene::Material m = black();
    m.ambient = Color(1.0f);
    m.diffuse = Color(1.0f);
    light.ambient = Color(1.0f);
    Vec3 p(2.0f * std::tan(radians(theta_deg)), 0.0f, 0.0f);
    return term(IlluminationModel::OpenGL, light, m, p);
}

TEST(Spot, JustInsideTheCutoff) {
    // cutoff 30°, point at 29.9°: c = cos 29.9° = 0.86689675 >= cos 30° = 0.86602540, so
    // spot = c^0 = 1 and the light counts in full: ambient = La ka = 1.
    // l from p = (1.15005101, 0, 0) to (0, 0, 2); n.l = cos 29.9° = 0.86689675; d = 2/cos 29.9°
    // = 2.30706.
    LightTerm t = spot_term(30.0f, 0.0f, 29.9f, point(Vec3(0, 0, 2)));
    EXPECT_EQ(t.spot, 1.0f);
    expect_color_near(t.ambient, Color(1.0f));
    EXPECT_NEAR(t.n_dot_l, 0.86689675f, tol);
    expect_color_near(t.diffuse, Color(0.86689675f));
}

TEST(Spot, JustOutsideTheCutoff) {
    // cutoff 30°, point at 30.1°: c = cos 30.1° = 0.86515 < cos 30° -> spot = 0: every term of
    // this light vanishes, the ambient one too (OpenGL multiplies the whole light by spot).
    LightTerm t = spot_term(30.0f, 0.0f, 30.1f, point(Vec3(0, 0, 2)));
    EXPECT_EQ(t.spot, 0.0f);
    expect_color_near(t.ambient, Color(0.0f));
    expect_color_near(t.diffuse, Color(0.0f));
    expect_color_near(t.specular, Color(0.0f));
}

TEST(Spot, Exponent) {
    // cutoff 90°, point at 60°: c = cos 60° = 0.5. exponent 2 -> 0.25, exponent 3 -> 0.125;
    // on the axis (0°) c = 1 -> 1 for any exponent.
    EXPECT_NEAR(spot_term(90.0f, 2.0f, 60.0f, point(Vec3(0, 0, 2))).spot, 0.25f, tol);
    EXPECT_NEAR(spot_term(90.0f, 3.0f, 60.0f, point(Vec3(0, 0, 2))).spot, 0.125f, tol);
    EXPECT_NEAR(spot_term(90.0f, 50.0f, 0.0f, point(Vec3(0, 0, 2))).spot, 1.0f, tol);
    // ambient = spot La ka = 0.125.
    expect_color_near(spot_term(90.0f, 3.0f, 60.0f, point(Vec3(0, 0, 2))).ambient, Color(0.125f));
}

TEST(Spot, GltfSmoothFalloff) {
    // KHR_lights_punctual: inner 20°, outer (cutoff) 40°; spot = ((c - cos 40°) /
    // (cos 20° - cos 40°))^2 between them, 1 inside the inner cone, 0 beyond the cut-off; the
    // exponent is not read.
    scene::Light light = point(Vec3(0, 0, 2));
    light.spot_inner_cutoff = 20.0f;
    const double cos_in = std::cos(20.0 * M_PI / 180.0), cos_out = std::cos(40.0 * M_PI / 180.0);
    for (float theta : {0.0f, 10.0f, 19.9f, 25.0f, 30.0f, 35.0f, 39.9f, 40.1f, 60.0f}) {
        const double c = std::cos(theta * M_PI / 180.0);
        const double x = std::clamp((c - cos_out) / (cos_in - cos_out), 0.0, 1.0);
        const double expected = theta > 40.0f ? 0.0 : x * x;
        EXPECT_NEAR(spot_term(40.0f, 50.0f, theta, light).spot, expected, 1e-5) << theta;
    }
    // The inner cone as wide as the cut-off: a hard edge, as KHR_lights_punctual's reference
    // (its scale is at most 1000).
    light.spot_inner_cutoff = 40.0f;
    EXPECT_NEAR(spot_term(40.0f, 0.0f, 39.0f, light).spot, 1.0f, 1e-5);
    EXPECT_EQ(spot_term(40.0f, 0.0f, 40.1f, light).spot, 0.0f);
}

TEST(Spot, AppliesToDirectionalLights) {
    // w = 0 light from +z: l = z. spot_direction (0, -1, -1) -> unit (0, -1, -1)/sqrt 2.
    // c = max(0, -l . d) = 1/sqrt 2 = cos 45°.
    //   cutoff 60°: 45° inside -> spot = c^1 = 0.70710678; diffuse = spot Ld kd n.l = 0.70710678.
    //   cutoff 30°: 45° outside -> spot = 0.
    scene::Light light = directional(Vec3(0, 0, 1));
    light.spot_direction = Vec3(0, -1, -1);
    light.spot_exponent = 1.0f;
    scene::Material m = black();
    m.diffuse = Color(1.0f);
    light.spot_cutoff = 60.0f;
    LightTerm inside = term(IlluminationModel::OpenGL, light, m);
    EXPECT_NEAR(inside.spot, 0.70710678f, tol);
    EXPECT_EQ(inside.attenuation, 1.0f);
    expect_color_near(inside.diffuse, Color(0.70710678f));
    light.spot_cutoff = 30.0f;
    LightTerm outside = term(IlluminationModel::OpenGL, light, m);
    EXPECT_EQ(outside.spot, 0.0f);
    expect_color_near(outside.diffuse, Color(0.0f));
}

TEST(Spot, CombinesWithAttenuation) {
    // cutoff 90°, exponent 2, point at 60°: spot = 0.25; d = 2 / cos 60° = 4; kq = 1/16 ->
    // f_att = 1/(0 + 0 + 16/16) = 1; with kc = 1 too: 1/2. ambient = 0.5 * 0.25 = 0.125.
    scene::Light light = point(Vec3(0, 0, 2));
    light.attenuation = Vec3(1.0f, 0.0f, 1.0f / 16.0f);
    LightTerm t = spot_term(90.0f, 2.0f, 60.0f, light);
    EXPECT_NEAR(t.distance, 4.0f, 1e-5f);
    EXPECT_NEAR(t.attenuation, 0.5f, tol);
    expect_color_near(t.ambient, Color(0.125f));
}

// ---------------------------------------------------------------------------------------------
// The f_i rule: no highlight where n.l <= 0.

TEST(HighlightRule, NoSpecularWhenNDotLIsZeroEvenIfNDotHIsPositive) {
    // l = x (grazing, n.l = 0), v = z: h = (1, 0, 1)/sqrt 2, n.h = 0.707 > 0, so without the
    // rule the specular term would be (0.707)^1 * 1 = 0.707. f_i = 0 -> specular = 0.
    scene::Light light = directional(Vec3(1, 0, 0));
    scene::Material m = black();
    m.specular = Color(1.0f);
    m.shininess = 1.0f;
    for (IlluminationModel model : {IlluminationModel::BlinnPhong, IlluminationModel::OpenGL}) {
        LightTerm t = term(model, light, m);
        EXPECT_NEAR(t.spec_cos, 0.70710678f, tol);
        EXPECT_FALSE(t.highlight);
        expect_color_near(t.specular, Color(0.0f));
    }
}

TEST(HighlightRule, NoSpecularWhenLightIsBehind) {
    // l = (1, 0, -1)/sqrt 2: n.l = -0.707.
    //  Blinn/OpenGL with v = z: l + v = (0.707, 0, 0.293) -> n.h = 0.38268 > 0.
    //  Phong: r = 2 (n.l) n - l = (0, 0, -1.414) - (0.707, 0, -0.707) = (-0.707, 0, -0.707);
    //         with v = (-1, 0, -1)/sqrt 2 (below the surface), r.v = 1 > 0.
    // Either way f_i = 0 -> specular = 0; also with shininess 0 (where x^0 = 1 would give 1).
    scene::Light light = directional(Vec3(1, 0, -1));
    for (float s : {1.0f, 0.0f}) {
        scene::Material m = black();
        m.specular = Color(1.0f);
        m.shininess = s;
        LightTerm blinn = term(IlluminationModel::OpenGL, light, m);
        EXPECT_NEAR(blinn.spec_cos, 0.38268343f, tol);
        EXPECT_FALSE(blinn.highlight);
        expect_color_near(blinn.specular, Color(0.0f));
        Vec3 v = Vec3(-1, 0, -1) * inv_sqrt2;
        LightTerm phong = term(IlluminationModel::Phong, light, m, Vec3(0), Vec3(0, 0, 1), v);
        EXPECT_NEAR(phong.spec_cos, 1.0f, tol);
        EXPECT_FALSE(phong.highlight);
        expect_color_near(phong.specular, Color(0.0f));
    }
}

// ---------------------------------------------------------------------------------------------
// Local against infinite viewer.

TEST(Viewer, LocalAndInfiniteViewVectors) {
    // Eye at (0, 0, 5) looking at the origin, p = (3, 0, 1):
    //   local:    v = normalize(eye - p) = (-3, 0, 4)/5 = (-0.6, 0, 0.8)
    //   infinite: v = backward = (0, 0, 1) whatever p.
    Viewer local{Vec3(0, 0, 5), Vec3(0, 0, 1), true};
    Viewer infinite{Vec3(0, 0, 5), Vec3(0, 0, 1), false};
    expect_vec_near(local.view_vector(Vec3(3, 0, 1)), Vec3(-0.6f, 0.0f, 0.8f));
    EXPECT_EQ(infinite.view_vector(Vec3(3, 0, 1)), Vec3(0, 0, 1));
}

TEST(Viewer, LocalViewerChangesTheHighlight) {
    // n = z, l = z (w = 0 from +z), s = 2, ks = Ls = 1, p = (3, 0, 1), eye (0, 0, 5).
    //   infinite: v = z, h = z, n.h = 1 -> specular 1.
    //   local:    v = (-0.6, 0, 0.8), l + v = (-0.6, 0, 1.8), |l + v| = sqrt 3.6 = 1.8973666,
    //             n.h = 1.8 / 1.8973666 = 3/sqrt 10 = 0.9486833, ^2 = 0.9.
    scene::Light light = directional(Vec3(0, 0, 1));
    scene::Material m = black();
    m.specular = Color(1.0f);
    m.shininess = 2.0f;
    Vec3 p(3, 0, 1);
    for (bool is_local : {false, true}) {
        Viewer viewer{Vec3(0, 0, 5), Vec3(0, 0, 1), is_local};
        LightTerm t =
            term(IlluminationModel::OpenGL, light, m, p, Vec3(0, 0, 1), viewer.view_vector(p));
        expect_color_near(t.specular, Color(is_local ? 0.9f : 1.0f));
    }
}

// ---------------------------------------------------------------------------------------------
// Shininess 0: x^0 = 1.

TEST(Shininess, ZeroGivesConstantSpecular) {
    // s = 0: spec_cos^0 = 1 wherever f_i = 1, even where spec_cos = 0.
    //   Phong, l = n = z, v = x: r = z, r.v = 0, 0^0 = 1 -> specular = ks Ls = 0.4.
    //   OpenGL, l = z, v = (1, 0, 1)/sqrt 2: n.h = cos 22.5°, ^0 = 1 -> 0.4.
    scene::Light light = directional(Vec3(0, 0, 1));
    scene::Material m = black();
    m.specular = Color(0.4f);
    m.shininess = 0.0f;
    LightTerm phong =
        term(IlluminationModel::Phong, light, m, Vec3(0), Vec3(0, 0, 1), Vec3(1, 0, 0));
    EXPECT_EQ(phong.spec_cos, 0.0f);
    expect_color_near(phong.specular, Color(0.4f));
    LightTerm gl = term(IlluminationModel::OpenGL, light, m, Vec3(0), Vec3(0, 0, 1),
                        Vec3(1, 0, 1) * inv_sqrt2);
    expect_color_near(gl.specular, Color(0.4f));
}

TEST(Shininess, HighExponentNarrowsTheLobe) {
    // n.h = cos 22.5° = 0.92387953 (the UsesNDotH geometry):
    //   s = 10 -> 0.45305764, s = 30 -> 0.09299517.
    scene::Light light = directional(Vec3(0, 1, 1));
    scene::Material m = black();
    m.specular = Color(1.0f);
    m.shininess = 10.0f;
    EXPECT_NEAR(term(IlluminationModel::BlinnPhong, light, m).specular.x, 0.45305764f, 1e-5f);
    m.shininess = 30.0f;
    EXPECT_NEAR(term(IlluminationModel::BlinnPhong, light, m).specular.x, 0.09299517f, 1e-5f);
}

// ---------------------------------------------------------------------------------------------
// Clamping: only `opengl` clamps, and it clamps the sum, not each term.

TEST(Clamping, OpenGLClampsTheSumPerChannel) {
    // emission (0.6, 0.3, 0), diffuse Ld kd n.l = (0.6, 0.3, 0) (l = n), global ambient 0:
    //   unclamped = (1.2, 0.6, 0); opengl total = (1, 0.6, 0); phong total = (1.2, 0.6, 0).
    scene::Material m = black();
    m.emission = Color(0.6f, 0.3f, 0.0f);
    m.diffuse = Color(0.6f, 0.3f, 0.0f);
    std::vector<PreparedLight> lights = {prepare_light(directional(Vec3(0, 0, 1)))};
    Vec3 p(0), n(0, 0, 1), v(0, 0, 1);
    Breakdown gl = shade_explained({IlluminationModel::OpenGL, Color(0)}, p, n, v, m, lights);
    expect_color_near(gl.unclamped, Color(1.2f, 0.6f, 0.0f));
    expect_color_near(gl.total, Color(1.0f, 0.6f, 0.0f));
    expect_color_near(shade({IlluminationModel::OpenGL, Color(0)}, p, n, v, m, lights),
                      Color(1.0f, 0.6f, 0.0f));
    for (IlluminationModel model :
         {IlluminationModel::Phong, IlluminationModel::BlinnPhong, IlluminationModel::Lambert}) {
        expect_color_near(shade({model, Color(0)}, p, n, v, m, lights), Color(1.2f, 0.6f, 0.0f));
    }
}

// ---------------------------------------------------------------------------------------------
// The whole equation at once: the lecture's OpenGL example.

TEST(OpenGL, LectureExample) {
    // Point light at (0, 10, 0, 1), La = 0.1, Ld = Ls = 1; ka = kd = (0.3, 0.8, 0.1), ks = 0.9,
    // s = 30; p = (0, 1, 0) (top of the unit sphere), n = y, infinite viewer v = z.
    //   l = y, d = 9, f_att = 1, spot = 1, n.l = 1
    //   h = (y + z)/sqrt 2, n.h = cos 45°, (cos 45°)^30 = 2^-15 = 3.0517578e-5
    //   emission       = 0
    //   global ambient = 0.2 ka        = (0.06, 0.16, 0.02)
    //   ambient        = La ka         = (0.03, 0.08, 0.01)
    //   diffuse        = Ld kd * 1     = (0.3, 0.8, 0.1)
    //   specular       = 0.9 * 2^-15   = 2.7465820e-5 in each channel
    //   sum = (0.39002747, 1.04002747, 0.13002747) -> clamped (0.39002747, 1, 0.13002747)
    scene::Light light = point(Vec3(0, 10, 0));
    light.ambient = Color(0.1f);
    scene::Material m;
    m.ambient = m.diffuse = Color(0.3f, 0.8f, 0.1f);
    m.specular = Color(0.9f);
    m.shininess = 30.0f;
    std::vector<PreparedLight> lights = {prepare_light(light)};
    LightingSettings s{IlluminationModel::OpenGL, Color(0.2f)};
    Breakdown b = shade_explained(s, Vec3(0, 1, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), m, lights);
    ASSERT_EQ(b.lights.size(), 1u);
    const LightTerm& t = b.lights[0];
    expect_color_near(b.emission, Color(0.0f));
    expect_color_near(b.global_ambient, Color(0.06f, 0.16f, 0.02f));
    EXPECT_NEAR(t.distance, 9.0f, 1e-5f);
    EXPECT_NEAR(t.attenuation, 1.0f, tol);
    EXPECT_EQ(t.spot, 1.0f);
    EXPECT_NEAR(t.n_dot_l, 1.0f, tol);
    EXPECT_NEAR(t.spec_cos, 0.70710678f, tol);
    expect_color_near(t.ambient, Color(0.03f, 0.08f, 0.01f));
    expect_color_near(t.diffuse, Color(0.3f, 0.8f, 0.1f));
    expect_color_near(t.specular, Color(2.7465820e-5f), 1e-9f);
    expect_color_near(b.unclamped, Color(0.39002747f, 1.04002747f, 0.13002747f));
    expect_color_near(b.total, Color(0.39002747f, 1.0f, 0.13002747f));

    // Phong model, same point: r = 2 (n.l) n - l = y, r.v = y.z = 0, 0^30 = 0 -> no highlight.
    s.model = IlluminationModel::Phong;
    Breakdown phong = shade_explained(s, Vec3(0, 1, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), m, lights);
    expect_color_near(phong.lights[0].specular, Color(0.0f));
    expect_color_near(phong.total, Color(0.39f, 1.04f, 0.13f));
}

// ---------------------------------------------------------------------------------------------
// shade_explained agrees with shade.

TEST(ShadeExplained, TermsSumToTheTotalOfShade) {
    // Three lights of every kind at a generic point, every model: the listed terms add up to
    // `unclamped`, `total` is `unclamped` (clamped for opengl), and `total` is what `shade` gives.
    scene::Light a = point(Vec3(2, 3, 4));
    a.ambient = Color(0.1f, 0.2f, 0.3f);
    a.attenuation = Vec3(1.0f, 0.1f, 0.01f);
    scene::Light b = directional(Vec3(-1, 2, 1));
    b.diffuse = Color(0.5f, 0.7f, 0.9f);
    scene::Light c = point(Vec3(0, 0, 3));
    c.spot_cutoff = 45.0f;
    c.spot_exponent = 4.0f;
    c.spot_direction = Vec3(0.1f, 0.0f, -1.0f);
    std::vector<PreparedLight> lights = prepare_lights(std::vector<scene::Light>{a, b, c});
    scene::Material m;
    m.emission = Color(0.05f, 0.0f, 0.1f);
    m.specular = Color(0.7f);
    m.shininess = 12.0f;
    Vec3 p(0.3f, -0.2f, 0.1f);
    Vec3 n = glm::normalize(Vec3(0.2f, 0.1f, 1.0f));
    Vec3 v = glm::normalize(Vec3(-0.3f, 0.4f, 1.0f));
    for (IlluminationModel model : all_models) {
        LightingSettings s{model, Color(0.2f)};
        Breakdown br = shade_explained(s, p, n, v, m, lights);
        ASSERT_EQ(br.lights.size(), 3u);
        Color sum = br.emission + br.global_ambient;
        for (const LightTerm& t : br.lights) sum += t.ambient + t.diffuse + t.specular;
        expect_color_near(sum, br.unclamped);
        Color expected_total =
            model == IlluminationModel::OpenGL ? clamp01(br.unclamped) : br.unclamped;
        expect_color_near(br.total, expected_total);
        EXPECT_EQ(br.total, shade(s, p, n, v, m, lights)) << to_string(model);
    }
}

// The split for texturing: primary (emission, ambient, diffuse) plus secondary (specular) is
// the colour `shade` gives, and modulate multiplies the primary part only.
TEST(SplitColor, PartsSumToShadeAndTheTextureScalesThePrimaryOnly) {
    std::vector<PreparedLight> lights = prepare_lights(
        std::vector<scene::Light>{point(Vec3(1, 2, 3)), directional(Vec3(-1, 1, 2))});
    scene::Material m;
    m.emission = Color(0.1f, 0.0f, 0.05f);
    m.specular = Color(0.9f);
    m.shininess = 8.0f;
    Vec3 p(0.1f, 0.2f, 0.0f);
    Vec3 n = glm::normalize(Vec3(0.3f, 0.4f, 1.0f));
    Vec3 v(0.0f, 0.0f, 1.0f);
    for (IlluminationModel model : all_models) {
        LightingSettings s{model, Color(0.2f)};
        SplitColor c = shade_split(s, p, n, v, m, lights);
        Breakdown br = shade_explained(s, p, n, v, m, lights);
        Color diffuse_part = br.emission + br.global_ambient, specular_part(0.0f);
        for (const LightTerm& t : br.lights) {
            diffuse_part += t.ambient + t.diffuse;
            specular_part += t.specular;
        }
        if (model == IlluminationModel::OpenGL) {
            diffuse_part = clamp01(diffuse_part);
            specular_part = clamp01(specular_part);
        }
        expect_color_near(c.primary, diffuse_part);
        expect_color_near(c.secondary, specular_part);
        // A white texel gives `shade`'s colour (also clamped: for non-negative parts,
        // clamp(clamp(a) + clamp(b)) = clamp(a + b)).
        expect_color_near(modulate(model, c, Color(1.0f)), shade(s, p, n, v, m, lights));
        Color texel(0.5f, 0.25f, 0.0f);
        Color expected = c.primary * texel + c.secondary;
        if (model == IlluminationModel::OpenGL) expected = clamp01(expected);
        expect_color_near(modulate(model, c, texel), expected);
    }
    // A black texel leaves the highlight: the specular colour is added after texturing.
    SplitColor c{Color(0.4f), Color(0.3f)};
    expect_color_near(modulate(IlluminationModel::Phong, c, Color(0.0f)), Color(0.3f));
    expect_color_near(
        modulate(IlluminationModel::OpenGL, SplitColor{Color(0.9f), Color(0.8f)}, Color(1.0f)),
        Color(1.0f));
}

}  // namespace
}  // namespace illum::shading
