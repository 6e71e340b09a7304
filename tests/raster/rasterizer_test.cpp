// The rasterizer against independent references (issue 2, sections 6 and 9): the top-left
// fill rule in exact integer arithmetic, depth order, near-plane clipping and perspective-correct
// interpolation against ray casting in double precision, thread-count independence and the
// anti-aliasing box filter.
#include "raster/rasterizer.h"

#include "raster_test_util.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace illum::raster {
namespace {

using namespace illum::test;

// ---- Fill rule ---------------------------------------------------------------------------------

constexpr int64_t sub = 256;  // 1/256-pixel fixed point, the precision the rasterizer snaps to

struct FixedPoint {
    int64_t x, y;  ///< window coordinates in 1/256 pixel, y down
};

int64_t cross(const FixedPoint& a, const FixedPoint& b, const FixedPoint& p) {
    return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

/// Direct3D's definition, derived here without reference to the rasterizer's orientation: an
/// edge a-b of a triangle whose third vertex is c is a top edge when it is horizontal with the
/// interior below it (y grows downwards), and a left edge when the interior lies on its +x side.
bool is_top_or_left(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c) {
    if (a.y == b.y) return c.y > a.y;
    // Sign of c.x minus the edge's x at height c.y, times (b.y - a.y) to avoid the division.
    int64_t s = (c.x - a.x) * (b.y - a.y) - (b.x - a.x) * (c.y - a.y);
    return b.y > a.y ? s > 0 : s < 0;
}

/// Whether the triangle owns the sample point p under the top-left rule, in either winding.
bool owns(const std::array<FixedPoint, 3>& t, const FixedPoint& p) {
    for (int k = 0; k < 3; ++k) {
        const FixedPoint &a = t[k], &b = t[(k + 1) % 3], &c = t[(k + 2) % 3];
        int64_t side_c = cross(a, b, c);
        if (side_c == 0) return false;  // zero area: no pixel
        int64_t side_p = cross(a, b, p);
        if (side_p == 0) {
            if (!is_top_or_left(a, b, c)) return false;
        } else if ((side_p > 0) != (side_c > 0)) {
            return false;
        }
    }
    return true;
}

/// Whether p lies in the closed triangle (interior or boundary).
bool in_closed(const std::array<FixedPoint, 3>& t, const FixedPoint& p) {
    for (int k = 0; k < 3; ++k) {
        int64_t side_c = cross(t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        int64_t side_p = cross(t[k], t[(k + 1) % 3], p);
        if (side_p != 0 && (side_p > 0) != (side_c > 0)) return false;
    }
    return true;
}

bool on_segment(const FixedPoint& a, const FixedPoint& b, const FixedPoint& p) {
    return cross(a, b, p) == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
           std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

struct Fan {
    FixedPoint centre;
    std::vector<FixedPoint> rim;  ///< counter-clockwise on screen... in world (y up)
    std::vector<bool> flipped;    ///< triangle i wound the other way (a back face)

    std::array<FixedPoint, 3> triangle(size_t i) const {
        const FixedPoint& a = rim[i];
        const FixedPoint& b = rim[(i + 1) % rim.size()];
        return flipped[i] ? std::array<FixedPoint, 3>{centre, b, a}
                          : std::array<FixedPoint, 3>{centre, a, b};
    }
};

/// A closed fan of 3..12 triangles around a centre, vertices on the 1/256 grid, half of them
/// snapped to pixel centres and some spokes made exactly horizontal or vertical, so that many
/// pixel centres fall exactly on shared edges and vertices.
Fan random_fan(std::mt19937& rng, int size) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto snap_to_centre = [](int64_t v) { return (v / sub) * sub + sub / 2; };
    while (true) {
        Fan f;
        int64_t lo = size * sub * 3 / 8, hi = size * sub * 5 / 8;
        f.centre = {lo + static_cast<int64_t>(unit(rng) * static_cast<double>(hi - lo)),
                    lo + static_cast<int64_t>(unit(rng) * static_cast<double>(hi - lo))};
        if (unit(rng) < 0.5) f.centre = {snap_to_centre(f.centre.x), snap_to_centre(f.centre.y)};
        int n = 3 + static_cast<int>(unit(rng) * 10);
        std::vector<double> angles;
        for (int i = 0; i < n; ++i) angles.push_back(unit(rng) * 2.0 * 3.14159265358979);
        std::sort(angles.begin(), angles.end());
        for (int i = 0; i < n; ++i) {
            double r = (4.0 + unit(rng) * (size * 0.45 - 4.0)) * sub;
            FixedPoint v{f.centre.x + std::llround(r * std::cos(angles[i])),
                         f.centre.y - std::llround(r * std::sin(angles[i]))};
            double mode = unit(rng);
            if (mode < 0.5) v = {snap_to_centre(v.x), snap_to_centre(v.y)};
            if (mode < 0.15) v.y = f.centre.y;  // a horizontal spoke
            if (mode > 0.85) v.x = f.centre.x;  // a vertical spoke
            v.x = std::clamp<int64_t>(v.x, 0, size * sub);
            v.y = std::clamp<int64_t>(v.y, 0, size * sub);
            f.rim.push_back(v);
            f.flipped.push_back(unit(rng) < 0.3);
        }
        // Keep fans whose triangles all turn the same way (no overlaps, no slivers of zero
        // area after snapping): then they tile the polygon.
        bool ok = true;
        for (size_t i = 0; i < f.rim.size() && ok; ++i) {
            ok = cross(f.centre, f.rim[i], f.rim[(i + 1) % f.rim.size()]) < 0;  // y down: ccw
        }
        if (ok) return f;
    }
}

/// World position of a window point under pixel_exact_ortho_camera for a size x size image.
Vec3 world_of(const FixedPoint& p, int size, float z) {
    float half = static_cast<float>(size) / 2.0f;
    return {static_cast<float>(p.x) / sub - half, half - static_cast<float>(p.y) / sub, z};
}

/// Renders the fan, one object per triangle, and checks every pixel against the reference.
void check_fan(const Fan& fan, int size, bool later_in_front, const std::string& label) {
    scene::Scene s = unlit_scene(size, size);
    pixel_exact_ortho_camera(s);
    size_t n = fan.rim.size();
    for (size_t i = 0; i < n; ++i) {
        // Different depths per triangle: whichever order the depth test prefers, a pixel drawn
        // twice would show the wrong id in one of the two runs.
        float z = (later_in_front ? 1.0f : -1.0f) * (-1.0f + 0.05f * static_cast<float>(i));
        auto t = fan.triangle(i);
        add_object(s, triangle_mesh(world_of(t[0], size, z), world_of(t[1], size, z),
                                    world_of(t[2], size, z)));
    }
    image::Image img = render(s, {1, 1});
    ASSERT_EQ(img.width, size);
    int mismatches = 0, interior = 0;
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            FixedPoint p{x * sub + sub / 2, y * sub + sub / 2};
            int owners = 0;
            int64_t owner = -1;
            bool inside_polygon = false, on_rim = false;
            for (size_t i = 0; i < n; ++i) {
                auto t = fan.triangle(i);
                if (owns(t, p)) {
                    ++owners;
                    owner = static_cast<int64_t>(i);
                }
                inside_polygon = inside_polygon || in_closed(t, p);
                on_rim = on_rim || on_segment(fan.rim[i], fan.rim[(i + 1) % n], p);
            }
            // The reference itself: never two owners, exactly one strictly inside the polygon.
            ASSERT_LE(owners, 1) << label << " pixel " << x << "," << y;
            if (inside_polygon && !on_rim) {
                ++interior;
                ASSERT_EQ(owners, 1) << label << " reference gap at " << x << "," << y;
            }
            int64_t drawn = decode_id(img.at(x, y));
            if (drawn != owner) {
                ++mismatches;
                ADD_FAILURE() << label << ": pixel (" << x << ", " << y << ") shows triangle "
                              << drawn << ", the top-left rule gives " << owner
                              << (owner < 0 ? " (outside)" : "");
                if (mismatches > 10) return;
            }
        }
    }
    EXPECT_GT(interior, 0) << label;
}

TEST(FillRule, SharedEdgesOfRandomFansAreDrawnExactlyOnce) {
    std::mt19937 rng(20240601);
    constexpr int size = 64;
    for (int i = 0; i < 60; ++i) {
        Fan fan = random_fan(rng, size);
        for (bool later_in_front : {false, true}) {
            check_fan(fan, size, later_in_front,
                      "fan " + std::to_string(i) + (later_in_front ? " (later in front)" : ""));
            if (HasFailure()) return;
        }
    }
}

TEST(FillRule, PixelCentreOnAVertexSharedBySixTriangles) {
    // A regular-ish hexagon fan centred exactly on a pixel centre with spokes through pixel
    // centres: the centre pixel lies on six edges and one vertex; exactly one triangle gets it.
    constexpr int size = 32;
    Fan fan;
    fan.centre = {16 * sub + sub / 2, 16 * sub + sub / 2};
    for (auto [dx, dy] :
         std::vector<std::pair<int, int>>{{8, 0}, {4, -7}, {-4, -7}, {-8, 0}, {-4, 7}, {4, 7}}) {
        fan.rim.push_back({fan.centre.x + dx * sub, fan.centre.y + dy * sub});
        fan.flipped.push_back(false);
    }
    check_fan(fan, size, false, "hexagon");
    check_fan(fan, size, true, "hexagon (later in front)");
}

TEST(FillRule, ProbeAgreesWithTheRenderedImage) {
    std::mt19937 rng(7);
    constexpr int size = 48;
    Fan fan = random_fan(rng, size);
    scene::Scene s = unlit_scene(size, size);
    pixel_exact_ortho_camera(s);
    for (size_t i = 0; i < fan.rim.size(); ++i) {
        auto t = fan.triangle(i);
        add_object(s, triangle_mesh(world_of(t[0], size, 0), world_of(t[1], size, 0),
                                    world_of(t[2], size, 0)));
    }
    Rasterizer r;
    image::Image img = r.render(s);
    for (int y = 0; y < size; y += 3) {
        for (int x = 0; x < size; x += 3) {
            std::optional<PixelProbe> p = r.probe(s, x, y);
            int64_t drawn = decode_id(img.at(x, y));
            ASSERT_EQ(p.has_value(), drawn >= 0) << x << "," << y;
            if (!p) continue;
            EXPECT_EQ(static_cast<int64_t>(p->object), drawn) << x << "," << y;
            EXPECT_EQ(p->triangle, 0u);
            EXPECT_NEAR(p->barycentric.x + p->barycentric.y + p->barycentric.z, 1.0f, 1e-5f);
            EXPECT_EQ(p->back_facing, fan.flipped[p->object]) << x << "," << y;
        }
    }
}

TEST(FillRule, ZeroAreaTriangleDrawsNothing) {
    scene::Scene s = unlit_scene(16, 16);
    pixel_exact_ortho_camera(s);
    // Collinear through pixel centres (0.5, 0.5) ... in world coordinates.
    add_object(s, triangle_mesh(Vec3(-7.5f, 7.5f, 0), Vec3(0.5f, -0.5f, 0), Vec3(4.5f, -4.5f, 0)));
    image::Image img = render(s);
    for (const Color& c : img.pixels) EXPECT_EQ(decode_id(c), -1);
}

// ---- Depth -------------------------------------------------------------------------------------

/// A square facing +z, side 2 * half, centred at (cx, cy, z).
scene::Mesh square(float cx, float cy, float z, float half) {
    scene::Mesh m;
    m.positions = {{cx - half, cy - half, z},
                   {cx + half, cy - half, z},
                   {cx + half, cy + half, z},
                   {cx - half, cy + half, z}};
    m.normals.assign(4, Vec3(0, 0, 1));
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

TEST(InfinitePlane, TheStandInCoversTheGroundUpToTheHorizon) {
    // The Whitted scene's camera over an infinite floor, near 0.001 and far 10^6: every pixel
    // whose centre ray points below the horizon shows the floor, and none above it. A single
    // square of that size crossing the near plane loses the floor to float clipping; the
    // stand-in's fine cells under the eye keep it.
    scene::Scene s = unlit_scene(64, 36);
    s.camera.eye = {0.0f, 1.8f, 7.0f};
    s.camera.target = {0.0f, 0.9f, 0.0f};
    s.camera.up = {0.0f, 1.0f, 0.0f};
    s.camera.fov = 40.0f;
    s.camera.near = 0.001f;
    s.camera.far = 1e6f;
    scene::Object plane;
    plane.shape = scene::ShapeKind::Plane;
    plane.infinite = true;
    plane.scale = {2000.0f, 1.0f, 2000.0f};
    add_object(s, scene::infinite_plane_standin(plane, s.camera));
    s.objects[0].scale = plane.scale;
    const image::Image img = render(s);
    const Mat4 world_from_view = glm::inverse(s.camera.view_from_world());
    const float tan_half = std::tan(radians(s.camera.fov / 2.0f));
    int below = 0;
    for (int y = 0; y < s.image.height; ++y) {
        const float ndc_y = 1.0f - 2.0f * (y + 0.5f) / s.image.height;
        const Vec3 d = Vec3(world_from_view * Vec4(0.0f, ndc_y * tan_half, -1.0f, 0.0f));
        // Rows within a hair of the horizon may go either way.
        if (std::abs(d.y) < 1e-4f) continue;
        for (int x = 0; x < s.image.width; ++x) {
            const int64_t id = decode_id(img.pixels[static_cast<size_t>(y) * 64 + x]);
            EXPECT_EQ(id, d.y < 0.0f ? 0 : -1) << "row " << y << " column " << x;
        }
        below += d.y < 0.0f;
    }
    EXPECT_GT(below, 10);
}

TEST(Input, AMeshWithoutNormalsIsRefusedNotCrashedOn) {
    // A scene built in code may leave out the normals the loaders always make.
    scene::Scene s = unlit_scene(8, 8);
    scene::Mesh m = square(0.0f, 0.0f, 0.0f, 1.0f);
    m.normals.clear();
    add_object(s, m);
    EXPECT_THROW(render(s), std::invalid_argument);
}

TEST(Depth, NearObjectHidesFarWhateverTheDrawOrder) {
    for (bool near_first : {false, true}) {
        scene::Scene s = unlit_scene(40, 40);
        s.camera.eye = Vec3(0, 0, 5);
        s.camera.fov = 45.0f;
        scene::Mesh far_sq = square(-0.4f, 0.0f, -1.0f, 1.0f);  // left, behind
        scene::Mesh near_sq = square(0.4f, 0.0f, 0.5f, 0.6f);   // right, in front
        uint32_t far_id = 0, near_id = 0;
        if (near_first) {
            near_id = add_object(s, near_sq);
            far_id = add_object(s, far_sq);
        } else {
            far_id = add_object(s, far_sq);
            near_id = add_object(s, near_sq);
        }
        image::Image img = render(s);
        int near_pixels = 0, far_pixels = 0;
        // The ray parameter of a hit with one of the squares, or a negative number.
        auto hit = [](const scene::Mesh& m, const Ray& ray) {
            const DVec3 a(m.positions[0]), b(m.positions[1]), c(m.positions[2]), d(m.positions[3]);
            double t = intersect(ray, a, b, c);
            return t > 0 ? t : intersect(ray, a, c, d);
        };
        for (int y = 0; y < 40; ++y) {
            for (int x = 0; x < 40; ++x) {
                Ray ray = pixel_ray(s, x + 0.5, y + 0.5);
                bool on_near = hit(near_sq, ray) > 0, on_far = hit(far_sq, ray) > 0;
                // Skip pixels whose centre is within a small margin of a square's outline.
                bool unsure = false;
                for (double dx : {-0.05, 0.05}) {
                    for (double dy : {-0.05, 0.05}) {
                        Ray nearby = pixel_ray(s, x + 0.5 + dx, y + 0.5 + dy);
                        unsure = unsure || (hit(near_sq, nearby) > 0) != on_near ||
                                 (hit(far_sq, nearby) > 0) != on_far;
                    }
                }
                if (unsure) continue;
                int64_t expected = on_near ? int64_t{near_id} : on_far ? int64_t{far_id} : -1;
                ASSERT_EQ(decode_id(img.at(x, y)), expected)
                    << "pixel " << x << "," << y << (near_first ? " near drawn first" : "");
                near_pixels += expected == near_id;
                far_pixels += expected == far_id;
            }
        }
        EXPECT_GT(near_pixels, 50);
        EXPECT_GT(far_pixels, 50);
    }
}

// ---- Near plane --------------------------------------------------------------------------------

/// Checks coverage of `img` against ray casting of `tris` (world space, double precision), on
/// every pixel whose neighbourhood (±0.1 pixel) agrees, and that every covered pixel carries
/// exactly `expected` (no stray colours from a badly clipped triangle).
void check_coverage(const scene::Scene& s, const image::Image& img,
                    const std::vector<std::array<DVec3, 3>>& tris, int64_t expected_id,
                    int* checked_covered) {
    auto covered = [&](double x, double y) {
        Ray r = pixel_ray(s, x, y);
        for (const auto& t : tris) {
            double hit = intersect(r, t[0], t[1], t[2]);
            // In front of the near plane (the camera looks down f; distance along f).
            if (hit > 0) {
                DVec3 f = glm::normalize(DVec3(s.camera.target) - DVec3(s.camera.eye));
                double depth = hit * glm::dot(r.direction, f);
                if (depth > s.camera.near && depth < s.camera.far) return true;
            }
        }
        return false;
    };
    *checked_covered = 0;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            bool c = covered(x + 0.5, y + 0.5);
            bool sure = true;
            for (double dx : {-0.1, 0.1}) {
                for (double dy : {-0.1, 0.1}) {
                    sure = sure && covered(x + 0.5 + dx, y + 0.5 + dy) == c;
                }
            }
            int64_t drawn = decode_id(img.at(x, y));
            ASSERT_TRUE(drawn == -1 || drawn == expected_id)
                << "pixel " << x << "," << y << " has a stray colour " << to_string(img.at(x, y));
            if (!sure) continue;
            ASSERT_EQ(drawn == expected_id, c) << "pixel " << x << "," << y;
            *checked_covered += c;
        }
    }
}

TEST(NearPlane, FloorExtendingBehindTheCamera) {
    // A floor y = -1 from z = -100 to z = +100 with the camera at the origin looking down -z:
    // both triangles cross the near plane (and their far corners the side planes).
    scene::Scene s = unlit_scene(64, 48);
    s.camera.eye = Vec3(0, 0, 0);
    s.camera.target = Vec3(0, 0, -1);
    s.camera.fov = 60.0f;
    s.camera.near = 0.1f;
    s.camera.far = 1000.0f;
    scene::Mesh floor;
    floor.positions = {{-100, -1, 100}, {100, -1, 100}, {100, -1, -100}, {-100, -1, -100}};
    floor.normals.assign(4, Vec3(0, 1, 0));
    floor.indices = {0, 1, 2, 0, 2, 3};
    uint32_t id = add_object(s, floor);
    image::Image img = render(s);
    std::vector<std::array<DVec3, 3>> tris = {
        {DVec3(floor.positions[0]), DVec3(floor.positions[1]), DVec3(floor.positions[2])},
        {DVec3(floor.positions[0]), DVec3(floor.positions[2]), DVec3(floor.positions[3])}};
    int covered = 0;
    check_coverage(s, img, tris, id, &covered);
    EXPECT_GT(covered, 64 * 20);  // everything below the horizon
    // The bottom row is right under the camera: covered from edge to edge.
    for (int x = 0; x < 64; ++x) EXPECT_EQ(decode_id(img.at(x, 47)), id) << x;
}

TEST(NearPlane, TriangleWithOneVertexBehindTheEye) {
    scene::Scene s = unlit_scene(48, 48);
    s.camera.eye = Vec3(0, 0, 0);
    s.camera.target = Vec3(0, 0, -1);
    s.camera.fov = 70.0f;
    s.camera.near = 0.5f;
    Vec3 a(-3, -2, -4), b(3, -2.5f, -5), c(0.5f, 3, 2);  // c is behind the camera
    uint32_t id = add_object(s, triangle_mesh(a, b, c));
    image::Image img = render(s);
    int covered = 0;
    check_coverage(s, img, {{DVec3(a), DVec3(b), DVec3(c)}}, id, &covered);
    EXPECT_GT(covered, 100);
}

TEST(NearPlane, ShadedTriangleCrossingTheNearPlaneStaysFinite) {
    // The same floor lit and Phong/Gouraud shaded: clipping must not feed NaN or huge weights
    // into the interpolation.
    for (auto mode :
         {scene::ShadingMode::Gouraud, scene::ShadingMode::Phong, scene::ShadingMode::Flat}) {
        scene::Scene s = unlit_scene(64, 48);
        s.camera.eye = Vec3(0, 0, 0);
        s.camera.target = Vec3(0, 0, -1);
        s.render.shading = mode;
        s.render.model = scene::IlluminationModel::Phong;
        scene::Light light;
        light.position = Vec4(0, 3, -5, 1);
        s.lights.push_back(light);
        scene::Mesh floor = scene::make_plane();
        for (Vec3& p : floor.positions) p = p * 100.0f - Vec3(0, 1, 0);
        uint32_t id = add_object(s, floor);
        s.materials[s.objects[id].material].diffuse = Color(0.8f);
        image::Image img = render(s);
        for (const Color& c : img.pixels) {
            ASSERT_TRUE(is_finite(c)) << scene::to_string(mode);
            ASSERT_LE(std::max({c.x, c.y, c.z}), 10.0f) << scene::to_string(mode);
            ASSERT_GE(std::min({c.x, c.y, c.z}), 0.0f) << scene::to_string(mode);
        }
    }
}

// ---- Perspective-correct interpolation -------------------------------------------------------

TEST(Interpolation, PerspectiveCorrectOnATiltedQuad) {
    // A 4x4 quad through the origin tilted 60 degrees about x (its far edge 2 units farther
    // than its near edge), seen from z = 5. For each covered pixel the probe's barycentrics,
    // applied to the triangle's world vertices, must give the point where the pixel's ray meets
    // the plane. Screen-space (affine) weights miss by orders of magnitude more than the
    // tolerance at this tilt (checked below).
    scene::Scene s = unlit_scene(64, 64);
    s.camera.eye = Vec3(0, 0, 5);
    s.camera.fov = 50.0f;
    scene::Mesh quad = scene::make_plane();
    uint32_t id = add_object(s, quad);
    scene::Object& o = s.objects[id];
    o.scale = Vec3(2, 1, 2);
    o.rotate = Vec3(60, 0, 0);
    Mat4 world = o.world_from_object();
    DVec3 normal = glm::normalize(DVec3(glm::transpose(glm::inverse(Mat3(world))) * Vec3(0, 1, 0)));
    DVec3 origin(Vec3(world * Vec4(0, 0, 0, 1)));

    Rasterizer r;
    int checked = 0;
    double worst = 0.0, worst_affine = 0.0;
    for (int y = 0; y < 64; y += 2) {
        for (int x = 0; x < 64; x += 2) {
            std::optional<PixelProbe> p = r.probe(s, x, y);
            if (!p) continue;
            ASSERT_EQ(p->object, id);
            Vec3 b = p->barycentric;
            EXPECT_NEAR(b.x + b.y + b.z, 1.0f, 1e-5f);
            EXPECT_GE(std::min({b.x, b.y, b.z}), -1e-4f) << x << "," << y;
            const uint32_t* idx = &o.mesh.indices[3 * p->triangle];
            DVec3 v[3];
            for (int k = 0; k < 3; ++k) {
                v[k] = DVec3(Vec3(world * Vec4(o.mesh.positions[idx[k]], 1.0f)));
            }
            DVec3 at = double(b.x) * v[0] + double(b.y) * v[1] + double(b.z) * v[2];
            Ray ray = pixel_ray(s, x + 0.5, y + 0.5);
            double t = glm::dot(origin - ray.origin, normal) / glm::dot(ray.direction, normal);
            DVec3 expected = ray.origin + t * ray.direction;
            double err = glm::length(at - expected);
            worst = std::max(worst, err);
            // What screen-space (affine) weights would give, to show the test can tell.
            glm::dvec2 w[3];
            for (int k = 0; k < 3; ++k) w[k] = window_of(s, v[k]);
            glm::dvec2 c(x + 0.5, y + 0.5);
            auto area = [](glm::dvec2 a, glm::dvec2 b2, glm::dvec2 p2) {
                return (b2.x - a.x) * (p2.y - a.y) - (b2.y - a.y) * (p2.x - a.x);
            };
            double total = area(w[0], w[1], w[2]);
            DVec3 affine = area(w[1], w[2], c) / total * v[0] + area(w[2], w[0], c) / total * v[1] +
                           area(w[0], w[1], c) / total * v[2];
            worst_affine = std::max(worst_affine, glm::length(affine - expected));
            EXPECT_LT(err, 2e-4) << "pixel " << x << "," << y << ": interpolated "
                                 << to_string(Vec3(at)) << ", ray-plane "
                                 << to_string(Vec3(expected));
            ++checked;
        }
    }
    EXPECT_GT(checked, 200);
    EXPECT_GT(worst_affine, 50 * 2e-4) << "the scene does not tell perspective from affine";
    RecordProperty("worst_error", std::to_string(worst));
    RecordProperty("worst_affine_error", std::to_string(worst_affine));
}

TEST(Interpolation, DepthIsTheWindowDepthOfTheRayHit) {
    // gluPerspective's window depth of eye-space distance d: (f + n)/(f - n) - 2fn/((f - n) d),
    // mapped from [-1, 1] to [0, 1]. A square facing the camera at distance 4.
    scene::Scene s = unlit_scene(16, 16);
    s.camera.eye = Vec3(0, 0, 5);
    s.camera.near = 0.5f;
    s.camera.far = 20.0f;
    add_object(s, square(0, 0, 1, 5));
    std::optional<PixelProbe> p = Rasterizer().probe(s, 8, 8);
    ASSERT_TRUE(p);
    double n = 0.5, f = 20.0, d = 4.0;
    double ndc = (f + n) / (f - n) - 2.0 * f * n / ((f - n) * d);
    EXPECT_NEAR(p->depth, 0.5 * ndc + 0.5, 1e-5);
}

// ---- Threads and anti-aliasing ---------------------------------------------------------------

scene::Scene lit_spheres(scene::ShadingMode mode) {
    scene::Scene s;
    s.image.width = 160;
    s.image.height = 120;
    s.image.background = Color(0.1f, 0.2f, 0.3f);
    s.camera.eye = Vec3(0.5f, 1.0f, 6.0f);
    s.render.shading = mode;
    s.render.model = scene::IlluminationModel::BlinnPhong;
    scene::Light key;
    key.position = Vec4(2, 4, 5, 1);
    key.attenuation = Vec3(1, 0.05f, 0.01f);
    scene::Light fill;
    fill.position = Vec4(-1, 0.5f, 1, 0);
    fill.diffuse = Color(0.3f, 0.3f, 0.5f);
    s.lights = {key, fill};
    scene::Material m;
    m.diffuse = Color(0.8f, 0.3f, 0.2f);
    m.specular = Color(0.9f);
    m.shininess = 30.0f;
    s.materials = {scene::Material{}, m};
    for (int i = 0; i < 3; ++i) {
        scene::Object o;
        o.shape = scene::ShapeKind::Sphere;
        o.mesh = scene::make_sphere(1.0f, 24, 48);
        o.translate = Vec3(-1.6f + 1.3f * static_cast<float>(i), 0.1f * static_cast<float>(i),
                           -0.8f * static_cast<float>(i));
        o.material = 1;
        s.objects.push_back(o);
    }
    return s;
}

TEST(Threads, SameImageWithOneAndTwoThreads) {
    for (auto mode :
         {scene::ShadingMode::Flat, scene::ShadingMode::Gouraud, scene::ShadingMode::Phong}) {
        scene::Scene s = lit_spheres(mode);
        for (int aa : {1, 2}) {
            image::Image one = render(s, {1, aa});
            image::Image two = render(s, {2, aa});
            image::Image all = render(s, {0, aa});
            ASSERT_EQ(one.pixels.size(), two.pixels.size());
            size_t differ = 0;
            for (size_t i = 0; i < one.pixels.size(); ++i) {
                differ += one.pixels[i] != two.pixels[i] || one.pixels[i] != all.pixels[i];
            }
            EXPECT_EQ(differ, 0u) << scene::to_string(mode) << " aa " << aa;
        }
    }
}

TEST(Threads, RepeatedRendersWithOneRasterizerAreIdentical) {
    scene::Scene s = lit_spheres(scene::ShadingMode::Phong);
    Rasterizer r;
    image::Image first = r.render(s, {2, 1});
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(r.render(s, {2, 1}).pixels == first.pixels) << i;
}

TEST(Stop, ARaisedStopFlagDrawsNoTileAndTheNextFrameIsWhole) {
    // A signal handler's flag (illum render's Ctrl-C): set before the render, no tile is drawn
    // (the image stays zero where a frame shows the background everywhere).
    scene::Scene s = lit_spheres(scene::ShadingMode::Phong);
    volatile std::sig_atomic_t flag = SIGINT;
    RasterOptions options;
    options.stop = &flag;
    Rasterizer r;
    for (int aa : {1, 2}) {
        options.aa = aa;
        image::Image stopped = r.render(s, options);
        EXPECT_TRUE(std::all_of(stopped.pixels.begin(), stopped.pixels.end(),
                                [](const Color& c) { return c == Color(0.0f); }))
            << "aa " << aa;
    }
    flag = 0;
    EXPECT_TRUE(r.render(s, options).pixels == render(s, {0, 2}).pixels);
}

TEST(AntiAliasing, EqualsTheBoxFilterOfATwiceAsLargeRender) {
    for (auto mode : {scene::ShadingMode::Flat, scene::ShadingMode::Phong}) {
        scene::Scene s = lit_spheres(mode);
        image::Image aa = render(s, {0, 2});
        scene::Scene big = s;
        big.image.width *= 2;
        big.image.height *= 2;
        image::Image reference = image::downsample_box(render(big, {0, 1}), 2);
        ASSERT_EQ(aa.width, s.image.width);
        ASSERT_EQ(aa.height, s.image.height);
        ASSERT_EQ(reference.width, aa.width);
        size_t differ = 0;
        for (size_t i = 0; i < aa.pixels.size(); ++i) differ += aa.pixels[i] != reference.pixels[i];
        EXPECT_EQ(differ, 0u) << scene::to_string(mode);
    }
}

TEST(AntiAliasing, SmoothsAnEdge) {
    // Pixel-exact orthographic view of 16x16 units: window x = world x + 8. An emissive white
    // square covering window x in [0, 8] leaves pixel 8 (x in [8, 9)) empty; one covering
    // [0, 8.5] covers the 4x4 samples of pixel 8 at x = 8.125 and 8.375 but not 8.625 and
    // 8.875: 8 of 16, so the box filter gives 0.5.
    scene::Scene s = unlit_scene(16, 16);
    pixel_exact_ortho_camera(s);
    uint32_t id = add_object(s, square(-4.0f, 0, 0, 4.0f));  // world x in [-8, 0]
    s.materials[s.objects[id].material].emission = Color(1.0f);
    image::Image img = render(s, {1, 4});
    EXPECT_EQ(img.at(7, 8).x, 1.0f);
    EXPECT_EQ(img.at(8, 8).x, 0.0f);
    s.objects[id].mesh = square(-3.75f, 0, 0, 4.25f);  // world x in [-8, 0.5]
    image::Image half = render(s, {1, 4});
    EXPECT_EQ(half.at(7, 8).x, 1.0f);
    EXPECT_NEAR(half.at(8, 8).x, 0.5f, 1e-6f);
    EXPECT_EQ(half.at(9, 8).x, 0.0f);
}

}  // namespace
}  // namespace illum::raster
