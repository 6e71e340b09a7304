#include "raster/rasterizer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "raster/pipeline.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace illum::raster {

namespace detail {

LightingContext LightingContext::from_scene(const scene::Scene& scene) {
    LightingContext ctx;
    ctx.settings.model = scene.render.model;
    ctx.settings.global_ambient = scene.render.global_ambient;
    ctx.viewer = {scene.camera.eye, scene.camera.backward(), scene.render.local_viewer};
    ctx.lights = shading::prepare_lights(scene.lights);
    ctx.two_sided = scene.render.two_sided;
    if (ctx.two_sided) ctx.back_materials = scene::back_face_materials(scene);
    return ctx;
}

ObjectTransform::ObjectTransform(const scene::Object& object)
    : world_from_object(object.world_from_object()),
      normal_from_object(glm::transpose(glm::inverse(Mat3(world_from_object)))) {}

FacePoint face_point(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
    Vec3 n = glm::cross(p1 - p0, p2 - p0);
    float len = glm::length(n);
    return {(p0 + p1 + p2) / 3.0f, len > 0.0f ? n / len : Vec3(0.0f)};
}

}  // namespace detail

using namespace detail;

namespace {

/// No triangle covers the pixel: the background shows.
constexpr uint32_t no_triangle = std::numeric_limits<uint32_t>::max();

/// A vertex after the perspective division and the viewport mapping.
struct WindowVertex {
    int32_t x, y;  ///< fixed point, 1/256 pixel, row 0 at the top
    float z;       ///< window depth in [0, 1]
    /// Clip-plane bits the vertex is outside of; x, y, z are valid only where this is 0. Kept
    /// here so that triangle setup reads one 16-byte record per vertex.
    uint32_t outcode;
};

/// Clip-plane outcode bits: near, far, then the guard band left, right, bottom, top.
constexpr int n_clip_planes = 6;

/// A triangle ready to rasterize: fixed-point window coordinates ordered so that its doubled
/// signed area is positive, and the pixels whose centres its bounding box holds.
struct TriangleSetup {
    int32_t x[3], y[3];
    float z[3];
    float inv_area;     ///< 1 / doubled area, fixed-point units
    uint32_t triangle;  ///< global index: objects in order, then triangles in mesh order
    bool small;         ///< extent below 2^14 fixed-point units: 32-bit edge functions

    /// The pixels whose centres (x + 0.5) lie in the bounding box, clamped to a frame (not
    /// stored: recomputing it is cheaper than moving it through memory).
    struct Box {
        int x0, y0, x1, y1;  ///< inclusive
        bool empty() const { return x0 > x1 || y0 > y1; }
    };
    Box pixel_box(int width, int height) const {
        constexpr int32_t half = subpixel_one / 2;
        int32_t min_x = std::min({x[0], x[1], x[2]}), max_x = std::max({x[0], x[1], x[2]});
        int32_t min_y = std::min({y[0], y[1], y[2]}), max_y = std::max({y[0], y[1], y[2]});
        return {std::max(0, (min_x - half + subpixel_one - 1) >> subpixel_bits),
                std::max(0, (min_y - half + subpixel_one - 1) >> subpixel_bits),
                std::min(width - 1, (max_x - half) >> subpixel_bits),
                std::min(height - 1, (max_y - half) >> subpixel_bits)};
    }
};

/// Edge function of edge a -> b at P, in fixed point: positive inside a positive-area
/// triangle. 64-bit: coordinates use up to 29 bits.
inline int64_t edge(int32_t ax, int32_t ay, int32_t bx, int32_t by, int64_t px, int64_t py) {
    return static_cast<int64_t>(bx - ax) * (py - ay) - static_cast<int64_t>(by - ay) * (px - ax);
}

/// The top-left fill rule in y-down window coordinates for positive-area (clockwise on screen)
/// triangles: a pixel centre exactly on an edge belongs to the triangle only if the edge is a
/// top edge (horizontal, interior below) or a left edge. Every shared edge is then drawn once.
inline bool is_top_left(int32_t ax, int32_t ay, int32_t bx, int32_t by) {
    return (ay == by && bx > ax) || by < ay;
}

struct Frame {
    int width = 0, height = 0;  ///< render resolution (supersampled)
    int tiles_x = 0, tiles_y = 0;
    float guard = 1.0f;             ///< guard band: clip at |x|, |y| <= guard * w
    std::vector<float> depth;       ///< kept only for a probe
    std::vector<uint32_t> visible;  ///< kept only for a probe: the triangle, or no_triangle

    /// The clip planes as dot(plane, v) >= 0: near, far, and the guard band at the sides.
    std::array<Vec4, n_clip_planes> clip_planes() const {
        return {{{0, 0, 1, 1},
                 {0, 0, -1, 1},
                 {1, 0, 0, guard},
                 {-1, 0, 0, guard},
                 {0, 1, 0, guard},
                 {0, -1, 0, guard}}};
    }
    /// Bit p set when v is outside plane p; all bits set for a NaN or infinite vertex.
    static unsigned outcode(const std::array<Vec4, n_clip_planes>& planes, const Vec4& v) {
        if (!is_finite(v)) return (1u << n_clip_planes) - 1;
        unsigned code = 0;
        for (int p = 0; p < n_clip_planes; ++p) {
            code |= (glm::dot(planes[static_cast<size_t>(p)], v) < 0.0f ? 1u : 0u) << p;
        }
        return code;
    }
    /// Perspective division and OpenGL's viewport mapping, then y flipped so that row 0 is the
    /// top. Only for vertices inside the near plane and the guard band.
    WindowVertex to_window(const Vec4& clip) const {
        float inv_w = 1.0f / clip.w;
        Vec3 ndc = Vec3(clip) * inv_w;
        float fx = (ndc.x * 0.5f + 0.5f) * static_cast<float>(width);
        float fy = (0.5f - ndc.y * 0.5f) * static_cast<float>(height);
        // Round to the nearest 1/256 pixel (lrint: one instruction with -fno-math-errno).
        return {static_cast<int32_t>(std::lrint(fx * subpixel_one)),
                static_cast<int32_t>(std::lrint(fy * subpixel_one)),
                glm::clamp(ndc.z * 0.5f + 0.5f, 0.0f, 1.0f), 0};
    }
    /// Pixel (x, y)'s centre in normalized device coordinates.
    Vec2 ndc_of_pixel(int x, int y) const {
        return {(static_cast<float>(x) + 0.5f) * ndc_per_pixel.x - 1.0f,
                1.0f - (static_cast<float>(y) + 0.5f) * ndc_per_pixel.y};
    }
    Vec2 ndc_per_pixel{0.0f};  ///< (2 / width, 2 / height)
};

/// Per-vertex outputs of the vertex stage, for all objects, in one array each.
struct Vertices {
    std::vector<Vec4> clip;
    std::vector<WindowVertex> window;
    std::vector<Vec3> position;  ///< world space
    std::vector<Vec3> normal;    ///< world space, unit
    std::vector<Color> front;    ///< Gouraud / provoking flat: lit with n
    std::vector<Color> back;     ///< the same lit with -n, two-sided only
    /// Textured objects, vertex-lit: front and back hold the part the texture modulates, these
    /// the specular part added after it. Empty when no object is textured.
    std::vector<Color> front_specular, back_specular;
    /// Vertex-lit with shadows: per vertex, lights + 1 terms apart (shading::shade_split_apart),
    /// lit with n and (two-sided) with -n. Empty without shadows.
    std::vector<shading::SplitColor> front_terms, back_terms;
};

/// The triangles one task set up, and per screen tile which of them touch it, in order.
struct Bins {
    /// Per screen tile, a copy of each triangle that touches it, in order: the tile then reads
    /// its triangles sequentially (most touch one tile only, so little is copied twice).
    std::vector<std::vector<TriangleSetup>> tiles;
};

/// One tile's depth buffer and visible triangle per pixel while it is rasterized: small
/// enough to stay in the L1 cache. Four elements of padding let the last row's SIMD groups
/// read and write (unchanged) past the end.
struct TileBuffer {
    alignas(16) float depth[tile_size * tile_size + 4];
    alignas(16) uint32_t triangle[tile_size * tile_size + 4];

    void clear() {
        std::fill(std::begin(depth), std::end(depth), 1.0f);
        std::fill(std::begin(triangle), std::end(triangle), no_triangle);
    }
};

}  // namespace

struct Rasterizer::Impl {
    std::unique_ptr<tbb::task_arena> arena;
    int arena_concurrency = 0;
    Frame frame;
    Vertices vertices;
    image::Image supersampled;                   ///< the render target when anti-aliasing
    std::vector<uint32_t> object_vertex_base;    ///< prefix sums over objects
    std::vector<uint32_t> object_triangle_base;  ///< prefix sums, one past the end at back
    std::vector<uint8_t> back_facing;            ///< per global triangle
    std::vector<Bins> bins;                      ///< per triangle task
    std::vector<ObjectTexture> object_texture;   ///< per object
    ShadowMaps shadow_maps;                      ///< render.shadows

    template <typename F>
    auto in_arena(int threads, F&& f);
    /// Everything up to binned triangles; `tile_stage` then draws the tiles.
    void prepare(const scene::Scene& scene, int width, int height, const LightingContext& ctx);
    void vertex_stage(const scene::Scene& scene, const Mat4& clip_from_world,
                      const LightingContext& ctx);
    void triangle_stage(const scene::Scene& scene);
    void setup_triangle(Bins& out, uint32_t triangle, const uint32_t corner[3]);
    /// Sets up and bins one (piece of a) triangle; `set_facing`: record its facing from the
    /// window-space orientation (unclipped triangles).
    void emit(Bins& out, uint32_t triangle, const WindowVertex* v, bool set_facing);
    /// Rasterizes and shades one tile into `out` (when given) and, when `keep_visibility`,
    /// copies its depth and visible triangles to the frame's.
    void tile_stage(const scene::Scene& scene, const LightingContext& ctx, int tile,
                    image::Image* out, bool keep_visibility);
    void resolve_tile(const scene::Scene& scene, const LightingContext& ctx, const TileBuffer& b,
                      int x0, int y0, int x1, int y1, image::Image& out) const;

    uint32_t object_of(uint32_t triangle) const {
        return static_cast<uint32_t>(std::upper_bound(object_triangle_base.begin(),
                                                      object_triangle_base.end(), triangle) -
                                     object_triangle_base.begin()) -
               1;
    }
    /// Global vertex indices of a global triangle.
    std::array<uint32_t, 3> corners(const scene::Scene& scene, uint32_t object,
                                    uint32_t triangle) const {
        const uint32_t* idx =
            &scene.objects[object].mesh.indices[3 * (triangle - object_triangle_base[object])];
        uint32_t base = object_vertex_base[object];
        return {base + idx[0], base + idx[1], base + idx[2]};
    }
};

namespace {

/// Adjugate columns of a triangle's clip-space (x, y, w) matrix: the pixel-independent part of
/// its perspective-correct weights (see `perspective_weights`).
struct WeightPlanes {
    Vec3 c0, c1, c2;
};

WeightPlanes weight_planes(const Vec4& a, const Vec4& b, const Vec4& d) {
    Vec3 r0(a.x, a.y, a.w), r1(b.x, b.y, b.w), r2(d.x, d.y, d.w);
    return {glm::cross(r1, r2), glm::cross(r2, r0), glm::cross(r0, r1)};
}

/// Homogeneous rasterization (Olano and Greer 1997): the clip-space point sum(b_i V_i) that
/// projects onto NDC point (X, Y) has b proportional to (X, Y, 1) M^-1, M's rows being the
/// vertices' (x, y, w); the columns of M^-1 are those of the adjugate, up to a common factor.
/// These b weight clip-space-linear attributes, so they are the perspective-correct weights,
/// valid also for a triangle crossing the near plane.
Vec3 perspective_weights(const WeightPlanes& planes, Vec2 ndc) {
    Vec3 p(ndc, 1.0f);
    Vec3 w(glm::dot(p, planes.c0), glm::dot(p, planes.c1), glm::dot(p, planes.c2));
    float sum = w.x + w.y + w.z;
    return sum != 0.0f ? w * (1.0f / sum) : Vec3(1.0f / 3.0f);
}

/// A triangle's texture coordinates, perspective-correct, with their exact screen-space
/// derivatives for the mipmap level. With q_i = (X, Y, 1) . c_i the unnormalised weights and
/// S = q_0 + q_1 + q_2, uv = sum(q_i uv_i) / S, so by the quotient rule
/// d uv / dX = (sum(c_i.x uv_i) - uv sum(c_i.x)) / S (and the same in Y with c_i.y); times the
/// NDC size of a pixel, that is per pixel (OpenGL approximates the same by differences over
/// 2x2 pixel quads).
struct TextureCoordinates {
    Vec2 uv[3]{};
    Vec2 uv_x{0.0f}, uv_y{0.0f};       ///< sum(c_i.x uv_i), sum(c_i.y uv_i)
    float sum_x = 0.0f, sum_y = 0.0f;  ///< sum(c_i.x), sum(c_i.y)
    Vec2 ndc_per_pixel{0.0f};

    TextureCoordinates() = default;
    TextureCoordinates(const WeightPlanes& p, Vec2 uv0, Vec2 uv1, Vec2 uv2, Vec2 pixel)
        : uv{uv0, uv1, uv2},
          uv_x(p.c0.x * uv0 + p.c1.x * uv1 + p.c2.x * uv2),
          uv_y(p.c0.y * uv0 + p.c1.y * uv1 + p.c2.y * uv2),
          sum_x(p.c0.x + p.c1.x + p.c2.x),
          sum_y(p.c0.y + p.c1.y + p.c2.y),
          ndc_per_pixel(pixel) {}

    struct At {
        Vec3 weights;  ///< perspective-correct, summing to 1
        Vec2 uv, duv_dx, duv_dy;
    };
    At at(const WeightPlanes& planes, Vec2 ndc) const {
        Vec3 p(ndc, 1.0f);
        Vec3 q(glm::dot(p, planes.c0), glm::dot(p, planes.c1), glm::dot(p, planes.c2));
        float sum = q.x + q.y + q.z;
        if (sum == 0.0f) return {Vec3(1.0f / 3.0f), (uv[0] + uv[1] + uv[2]) / 3.0f, {}, {}};
        float inv = 1.0f / sum;
        Vec3 w = q * inv;
        Vec2 t = w.x * uv[0] + w.y * uv[1] + w.z * uv[2];
        // Rows go down the image while NDC y goes up; the sign does not matter to the level.
        return {w, t, (uv_x - t * sum_x) * (inv * ndc_per_pixel.x),
                (uv_y - t * sum_y) * (inv * ndc_per_pixel.y)};
    }
};

#if defined(__SSE2__)
/// (0, 1, 2, 3) * d (SSE2 has no 32-bit multiply).
inline __m128i lane_multiples(int32_t d) { return _mm_setr_epi32(0, d, 2 * d, 3 * d); }
#endif

/// Draws triangle `s` over pixels [x0, x1] x [y0, y1] of a tile whose top-left pixel is
/// (tx, ty): the top-left fill rule, then the depth test GL_LESS.
/// Int is the type of the edge functions: int32_t is exact when every coordinate difference
/// within the triangle's bounding box is below 2^14 (values below 2^29), int64_t always.
template <typename Int>
void rasterize(const TriangleSetup& s, int x0, int y0, int x1, int y1, int tx, int ty,
               TileBuffer& tile) {
    constexpr int32_t half = subpixel_one / 2;
    // Edge k is opposite vertex k; a pixel centre on it is inside only on a top-left edge.
    const Int bias0 = is_top_left(s.x[1], s.y[1], s.x[2], s.y[2]) ? 0 : 1;
    const Int bias1 = is_top_left(s.x[2], s.y[2], s.x[0], s.y[0]) ? 0 : 1;
    const Int bias2 = is_top_left(s.x[0], s.y[0], s.x[1], s.y[1]) ? 0 : 1;
    // Per-pixel steps of each edge function.
    const Int dx0 = static_cast<Int>(-(int64_t(s.y[2] - s.y[1]) * subpixel_one));
    const Int dx1 = static_cast<Int>(-(int64_t(s.y[0] - s.y[2]) * subpixel_one));
    const Int dx2 = static_cast<Int>(-(int64_t(s.y[1] - s.y[0]) * subpixel_one));
    const Int dy0 = static_cast<Int>(int64_t(s.x[2] - s.x[1]) * subpixel_one);
    const Int dy1 = static_cast<Int>(int64_t(s.x[0] - s.x[2]) * subpixel_one);
    const Int dy2 = static_cast<Int>(int64_t(s.x[1] - s.x[0]) * subpixel_one);
    int64_t cx = int64_t(x0) * subpixel_one + half;
    int64_t cy = int64_t(y0) * subpixel_one + half;
    Int row0 = static_cast<Int>(edge(s.x[1], s.y[1], s.x[2], s.y[2], cx, cy));
    Int row1 = static_cast<Int>(edge(s.x[2], s.y[2], s.x[0], s.y[0], cx, cy));
    Int row2 = static_cast<Int>(edge(s.x[0], s.y[0], s.x[1], s.y[1], cx, cy));
    // Window depth is linear in screen space (not perspective-corrected): its value at the
    // row's first pixel from the exact edge values, then stepped along the row.
    const float dz1 = (s.z[1] - s.z[0]) * s.inv_area, dz2 = (s.z[2] - s.z[0]) * s.inv_area;
    const float dz_dx = static_cast<float>(dx1) * dz1 + static_cast<float>(dx2) * dz2;
#if defined(__SSE2__)
    // 32-bit edge functions: four pixels at a time, coverage and depth test in SIMD.
    if constexpr (std::is_same_v<Int, int32_t>) {
        __m128i r0 = _mm_add_epi32(_mm_set1_epi32(row0), lane_multiples(dx0));
        __m128i r1 = _mm_add_epi32(_mm_set1_epi32(row1), lane_multiples(dx1));
        __m128i r2 = _mm_add_epi32(_mm_set1_epi32(row2), lane_multiples(dx2));
        const __m128i step0 = _mm_set1_epi32(dx0 * 4), step1 = _mm_set1_epi32(dx1 * 4),
                      step2 = _mm_set1_epi32(dx2 * 4);
        const __m128i down0 = _mm_set1_epi32(dy0), down1 = _mm_set1_epi32(dy1),
                      down2 = _mm_set1_epi32(dy2);
        // e >= bias  <=>  e > bias - 1
        const __m128i min0 = _mm_set1_epi32(bias0 - 1), min1 = _mm_set1_epi32(bias1 - 1),
                      min2 = _mm_set1_epi32(bias2 - 1);
        const __m128i id = _mm_set1_epi32(static_cast<int>(s.triangle));
        const __m128 z_step = _mm_set1_ps(4.0f * dz_dx),
                     z_down =
                         _mm_set1_ps(static_cast<float>(dy1) * dz1 + static_cast<float>(dy2) * dz2);
        const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
        __m128 z_row = _mm_add_ps(
            _mm_set1_ps(s.z[0] + static_cast<float>(row1) * dz1 + static_cast<float>(row2) * dz2),
            _mm_mul_ps(_mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f), _mm_set1_ps(dz_dx)));
        for (int y = y0; y <= y1; ++y) {
            int first = (y - ty) * tile_size + (x0 - tx);
            float* depth = &tile.depth[first];
            uint32_t* tri = &tile.triangle[first];
            __m128i v0 = r0, v1 = r1, v2 = r2;
            __m128 z = z_row;
            for (int x = x0; x <= x1; x += 4, depth += 4, tri += 4) {
                __m128i inside = _mm_and_si128(
                    _mm_and_si128(_mm_cmpgt_epi32(v0, min0), _mm_cmpgt_epi32(v1, min1)),
                    _mm_cmpgt_epi32(v2, min2));
                if (x1 - x < 3) {  // lanes past the box
                    static const int32_t tail[7] = {-1, -1, -1, -1, 0, 0, 0};
                    inside = _mm_and_si128(
                        inside,
                        _mm_loadu_si128(reinterpret_cast<const __m128i*>(&tail[3 - (x1 - x)])));
                }
                if (_mm_movemask_ps(_mm_castsi128_ps(inside))) {
                    __m128 zc = _mm_min_ps(_mm_max_ps(z, zero), one);
                    __m128 old = _mm_loadu_ps(depth);
                    // GL_LESS; the tile sees its triangles in primitive order.
                    __m128i pass = _mm_and_si128(inside, _mm_castps_si128(_mm_cmplt_ps(zc, old)));
                    __m128 pass_ps = _mm_castsi128_ps(pass);
                    _mm_storeu_ps(depth,
                                  _mm_or_ps(_mm_and_ps(pass_ps, zc), _mm_andnot_ps(pass_ps, old)));
                    __m128i old_id = _mm_loadu_si128(reinterpret_cast<const __m128i*>(tri));
                    _mm_storeu_si128(
                        reinterpret_cast<__m128i*>(tri),
                        _mm_or_si128(_mm_and_si128(pass, id), _mm_andnot_si128(pass, old_id)));
                }
                v0 = _mm_add_epi32(v0, step0);
                v1 = _mm_add_epi32(v1, step1);
                v2 = _mm_add_epi32(v2, step2);
                z = _mm_add_ps(z, z_step);
            }
            r0 = _mm_add_epi32(r0, down0);
            r1 = _mm_add_epi32(r1, down1);
            r2 = _mm_add_epi32(r2, down2);
            z_row = _mm_add_ps(z_row, z_down);
        }
        return;
    }
#endif
    for (int y = y0; y <= y1; ++y) {
        Int e0 = row0, e1 = row1, e2 = row2;
        float z = s.z[0] + static_cast<float>(e1) * dz1 + static_cast<float>(e2) * dz2;
        int first = (y - ty) * tile_size + (x0 - tx);
        float* depth = &tile.depth[first];
        uint32_t* tri = &tile.triangle[first];
        for (int x = x0; x <= x1; ++x, ++depth, ++tri) {
            if (e0 >= bias0 && e1 >= bias1 && e2 >= bias2) {
                float zc = glm::clamp(z, 0.0f, 1.0f);
                if (zc < *depth) {  // GL_LESS; the tile sees its triangles in primitive order
                    *depth = zc;
                    *tri = s.triangle;
                }
            }
            e0 += dx0;
            e1 += dx1;
            e2 += dx2;
            z += dz_dx;
        }
        row0 += dy0;
        row1 += dy1;
        row2 += dy2;
    }
}

}  // namespace

Rasterizer::Rasterizer() : m_impl(std::make_unique<Impl>()) {}
Rasterizer::~Rasterizer() = default;

void Rasterizer::Impl::vertex_stage(const scene::Scene& scene, const Mat4& clip_from_world,
                                    const LightingContext& ctx) {
    object_vertex_base.assign(1, 0);
    object_triangle_base.assign(1, 0);
    for (size_t k = 0; k < scene.objects.size(); ++k) {
        // The scene loaders always give one normal per position; a scene built in code may not.
        const scene::Mesh& m = scene.objects[k].mesh;
        if (m.normals.size() != m.positions.size())
            throw std::invalid_argument("rasterizer: object " + std::to_string(k) + " (\"" +
                                        scene.objects[k].name + "\") has " +
                                        std::to_string(m.normals.size()) + " normals for " +
                                        std::to_string(m.positions.size()) +
                                        " positions (scene::compute_normals makes them)");
    }
    for (const scene::Object& o : scene.objects) {
        object_vertex_base.push_back(object_vertex_base.back() +
                                     static_cast<uint32_t>(o.mesh.vertex_count()));
        object_triangle_base.push_back(object_triangle_base.back() +
                                       static_cast<uint32_t>(o.mesh.triangle_count()));
    }
    size_t n = object_vertex_base.back();
    bool lit_per_vertex = scene.render.shading == scene::ShadingMode::Gouraud ||
                          (scene.render.shading == scene::ShadingMode::Flat &&
                           scene.render.flat_rule == scene::FlatRule::Provoking);
    vertices.clip.resize(n);
    vertices.window.resize(n);
    // Shading from the interpolated point (Phong) or the face (flat, face rule) needs the
    // world-space attributes; vertex-lit shading needs only the colours, unless a fragment
    // looks up its shadows.
    const bool shadows = scene.render.shadows;
    const bool keep_attributes = !lit_per_vertex || shadows;
    const bool apart = lit_per_vertex && shadows;
    const size_t terms = ctx.lights.size() + 1;
    // Arrays this frame does not use are freed, not just emptied: a 10-million-triangle mesh
    // switching from Gouraud to Phong would otherwise keep both sets.
    auto size_or_free = [](auto& v, size_t size) {
        if (size == 0) {
            std::remove_reference_t<decltype(v)>().swap(v);
        } else {
            v.resize(size);
        }
    };
    size_or_free(vertices.position, keep_attributes ? n : 0);
    size_or_free(vertices.normal, keep_attributes ? n : 0);
    size_or_free(vertices.front, lit_per_vertex && !apart ? n : 0);
    size_or_free(vertices.back, lit_per_vertex && !apart && ctx.two_sided ? n : 0);
    size_or_free(vertices.front_terms, apart ? n * terms : 0);
    size_or_free(vertices.back_terms, apart && ctx.two_sided ? n * terms : 0);
    object_texture.clear();
    bool any_textured = false;
    for (const scene::Object& o : scene.objects) {
        object_texture.push_back(ObjectTexture::of(scene, o));
        any_textured |= static_cast<bool>(object_texture.back());
    }
    size_or_free(vertices.front_specular, lit_per_vertex && !apart && any_textured ? n : 0);
    size_or_free(vertices.back_specular,
                 lit_per_vertex && !apart && any_textured && ctx.two_sided ? n : 0);

    const auto planes = frame.clip_planes();
    for (size_t o = 0; o < scene.objects.size(); ++o) {
        const scene::Object& object = scene.objects[o];
        const scene::Material& material = scene.materials[object.material];
        const scene::Material& back = ctx.material(scene, object.material, ctx.two_sided);
        ObjectTransform transform(object);
        size_t base = object_vertex_base[o];
        const bool textured = static_cast<bool>(object_texture[o]);
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, object.mesh.vertex_count(), 1024),
            [&](const tbb::blocked_range<size_t>& r) {
                for (size_t i = r.begin(); i != r.end(); ++i) {
                    Vec3 p = transform.position(object.mesh.positions[i]);
                    Vec3 nrm = transform.normal(object.mesh.normals[i]);
                    if (keep_attributes) {
                        vertices.position[base + i] = p;
                        vertices.normal[base + i] = nrm;
                    }
                    Vec4 clip = clip_from_world * Vec4(p, 1.0f);
                    vertices.clip[base + i] = clip;
                    unsigned code = Frame::outcode(planes, clip);
                    WindowVertex& w = vertices.window[base + i];
                    if (code == 0) w = frame.to_window(clip);
                    w.outcode = code;
                    if (apart) {
                        size_t at = (base + i) * terms;
                        ctx.shade_apart(p, nrm, material, {&vertices.front_terms[at], terms});
                        if (ctx.two_sided) {
                            ctx.shade_apart(p, -nrm, back, {&vertices.back_terms[at], terms});
                        }
                    } else if (lit_per_vertex && textured) {
                        // GL_SEPARATE_SPECULAR_COLOR: the two colours interpolated apart.
                        shading::SplitColor c = ctx.shade_split(p, nrm, material);
                        vertices.front[base + i] = c.primary;
                        vertices.front_specular[base + i] = c.secondary;
                        if (ctx.two_sided) {
                            c = ctx.shade_split(p, -nrm, back);
                            vertices.back[base + i] = c.primary;
                            vertices.back_specular[base + i] = c.secondary;
                        }
                    } else if (lit_per_vertex) {
                        vertices.front[base + i] = ctx.shade(p, nrm, material);
                        if (ctx.two_sided) vertices.back[base + i] = ctx.shade(p, -nrm, back);
                    }
                }
            });
    }
}

void Rasterizer::Impl::emit(Bins& out, uint32_t triangle, const WindowVertex* v, bool set_facing) {
    TriangleSetup s;
    for (int k = 0; k < 3; ++k) {
        s.x[k] = v[k].x;
        s.y[k] = v[k].y;
        s.z[k] = v[k].z;
    }
    int64_t area = edge(s.x[0], s.y[0], s.x[1], s.y[1], s.x[2], s.y[2]);
    if (area == 0) return;  // no pixel of a zero-area triangle is drawn
    // Counter-clockwise in OpenGL's y-up window is front: a negative area in y-down rows.
    if (set_facing) back_facing[triangle] = area > 0;  // one task writes each triangle's byte
    if (area < 0) {
        std::swap(s.x[1], s.x[2]);
        std::swap(s.y[1], s.y[2]);
        std::swap(s.z[1], s.z[2]);
        area = -area;
    }
    s.inv_area = 1.0f / static_cast<float>(area);
    s.triangle = triangle;
    TriangleSetup::Box box = s.pixel_box(frame.width, frame.height);
    if (box.empty()) return;  // covers no pixel centre
    s.small = std::max({s.x[0], s.x[1], s.x[2]}) - std::min({s.x[0], s.x[1], s.x[2]}) < (1 << 14) &&
              std::max({s.y[0], s.y[1], s.y[2]}) - std::min({s.y[0], s.y[1], s.y[2]}) < (1 << 14);
    for (int ty = box.y0 / tile_size; ty <= box.y1 / tile_size; ++ty) {
        for (int tx = box.x0 / tile_size; tx <= box.x1 / tile_size; ++tx) {
            out.tiles[static_cast<size_t>(ty * frame.tiles_x + tx)].push_back(s);
        }
    }
}

void Rasterizer::Impl::setup_triangle(Bins& bins_out, uint32_t triangle, const uint32_t corner[3]) {
    WindowVertex w[3] = {vertices.window[corner[0]], vertices.window[corner[1]],
                         vertices.window[corner[2]]};
    if (w[0].outcode & w[1].outcode & w[2].outcode) return;  // outside one plane, or not finite
    unsigned outside_any = w[0].outcode | w[1].outcode | w[2].outcode;
    if (!outside_any) {
        emit(bins_out, triangle, w, true);
        return;
    }
    const Vec4 &a = vertices.clip[corner[0]], &b = vertices.clip[corner[1]],
               &c = vertices.clip[corner[2]];
    if (!is_finite(a) || !is_finite(b) || !is_finite(c)) return;  // NaN or infinite: nothing
    // Facing from the homogeneous determinant det[xyw]: its sign is the window-space
    // orientation of the visible part, also when the triangle crosses the near plane.
    // Counter-clockwise in OpenGL's y-up window is front.
    float det = glm::dot(Vec3(a.x, a.y, a.w), glm::cross(Vec3(b.x, b.y, b.w), Vec3(c.x, c.y, c.w)));
    back_facing[triangle] = det < 0.0f;
    // Sutherland-Hodgman in homogeneous clip space. A triangle clipped by 6 planes has at most
    // 9 vertices.
    const auto planes = frame.clip_planes();
    Vec4 buf_a[12] = {a, b, c}, buf_b[12];
    Vec4* in = buf_a;
    Vec4* out = buf_b;
    int count = 3;
    for (int p = 0; p < n_clip_planes && count > 0; ++p) {
        if (!(outside_any & (1u << p))) continue;
        const Vec4& plane = planes[static_cast<size_t>(p)];
        int n_out = 0;
        for (int i = 0; i < count; ++i) {
            const Vec4& va = in[i];
            const Vec4& vb = in[(i + 1) % count];
            float da = glm::dot(plane, va), db = glm::dot(plane, vb);
            if (da >= 0.0f) out[n_out++] = va;
            if ((da >= 0.0f) != (db >= 0.0f)) out[n_out++] = va + (da / (da - db)) * (vb - va);
        }
        std::swap(in, out);
        count = n_out;
    }
    for (int i = 1; i + 1 < count; ++i) {
        WindowVertex piece[3] = {frame.to_window(in[0]), frame.to_window(in[i]),
                                 frame.to_window(in[i + 1])};
        emit(bins_out, triangle, piece, false);
    }
}

void Rasterizer::Impl::triangle_stage(const scene::Scene& scene) {
    size_t total = object_triangle_base.back();
    back_facing.resize(total);
    size_t n_tiles = static_cast<size_t>(frame.tiles_x) * frame.tiles_y;
    // The split into tasks only affects speed: every tile still receives its triangles in
    // primitive order (tasks in order, each in order), so depth ties resolve as in OpenGL.
    size_t n_tasks = std::clamp<size_t>(total / 1024, 1, 64);
    bins.resize(n_tasks);
    tbb::parallel_for(size_t(0), n_tasks, [&](size_t task) {
        Bins& out = bins[task];
        out.tiles.resize(n_tiles);
        for (auto& tile : out.tiles) tile.clear();
        size_t first = total * task / n_tasks, end = total * (task + 1) / n_tasks;
        uint32_t o = object_of(static_cast<uint32_t>(first));
        for (size_t t = first; t < end; ++t) {
            while (t >= object_triangle_base[o + 1]) ++o;
            auto c = corners(scene, o, static_cast<uint32_t>(t));
            setup_triangle(out, static_cast<uint32_t>(t), c.data());
        }
    });
}

void Rasterizer::Impl::tile_stage(const scene::Scene& scene, const LightingContext& ctx, int tile,
                                  image::Image* out, bool keep_visibility) {
    int tx = (tile % frame.tiles_x) * tile_size, ty = (tile / frame.tiles_x) * tile_size;
    int tx1 = std::min(tx + tile_size, frame.width) - 1;
    int ty1 = std::min(ty + tile_size, frame.height) - 1;
    TileBuffer buffer;
    buffer.clear();
    for (const Bins& b : bins) {
        for (const TriangleSetup& s : b.tiles[static_cast<size_t>(tile)]) {
            TriangleSetup::Box box = s.pixel_box(frame.width, frame.height);
            int x0 = std::max(box.x0, tx), y0 = std::max(box.y0, ty);
            int x1 = std::min(box.x1, tx1), y1 = std::min(box.y1, ty1);
            if (s.small) {
                rasterize<int32_t>(s, x0, y0, x1, y1, tx, ty, buffer);
            } else {
                rasterize<int64_t>(s, x0, y0, x1, y1, tx, ty, buffer);
            }
        }
    }
    if (keep_visibility) {
        for (int y = ty; y <= ty1; ++y) {
            size_t row = static_cast<size_t>(y) * frame.width + tx;
            std::copy_n(&buffer.depth[(y - ty) * tile_size], tx1 - tx + 1, &frame.depth[row]);
            std::copy_n(&buffer.triangle[(y - ty) * tile_size], tx1 - tx + 1, &frame.visible[row]);
        }
    }
    if (out) resolve_tile(scene, ctx, buffer, tx, ty, tx1, ty1, *out);
}

void Rasterizer::Impl::resolve_tile(const scene::Scene& scene, const LightingContext& ctx,
                                    const TileBuffer& buffer, int x0, int y0, int x1, int y1,
                                    image::Image& out) const {
    const scene::ShadingMode mode = scene.render.shading;
    const bool provoking = scene.render.flat_rule == scene::FlatRule::Provoking;
    // What depends on the triangle alone, kept while neighbouring pixels show the same one.
    struct Current {
        uint32_t triangle = std::numeric_limits<uint32_t>::max();
        uint32_t object = 0;
        WeightPlanes planes{};
        Color flat{0.0f};
        Color color[3]{};                 // Gouraud: the vertex colours
        Vec3 position[3]{}, normal[3]{};  // Phong: the vertex attributes
        const scene::Material* material = nullptr;
        bool flip = false;
        // Textured triangles: the colour is split (primary, modulated; secondary, added).
        ObjectTexture texture;
        TextureCoordinates uv;
        Color flat_specular{0.0f};
        Color specular[3]{};  // Gouraud: the vertex specular colours
        // Shadows: the face normal (flat), and the terms apart per vertex (vertex-lit) or of
        // the face (flat, face rule).
        Vec3 face_normal{0.0f};
        const shading::SplitColor* terms[3]{};
        std::vector<shading::SplitColor> face_terms;
    } cur;
    const bool shadows = ctx.shadows != nullptr;
    const size_t n_terms = ctx.lights.size() + 1;
    std::vector<shading::SplitColor> mixed;  // Gouraud with shadows: the interpolated terms
    if (shadows) {
        cur.face_terms.resize(n_terms);
        mixed.resize(n_terms);
    }
    for (int y = y0; y <= y1; ++y) {
        Color* row = &out.at(0, y);
        const uint32_t* visible = &buffer.triangle[(y - y0) * tile_size];
        for (int x = x0; x <= x1; ++x) {
            uint32_t t = visible[x - x0];
            if (t == no_triangle) {
                row[x] = scene.image.background;
                continue;
            }
            if (t != cur.triangle) {
                cur.triangle = t;
                if (t < object_triangle_base[cur.object] ||
                    t >= object_triangle_base[cur.object + 1]) {
                    cur.object = object_of(t);
                }
                auto c = corners(scene, cur.object, t);
                cur.flip = back_facing[t] && ctx.two_sided;
                cur.material = &ctx.material(scene, scene.objects[cur.object].material, cur.flip);
                cur.texture = object_texture[cur.object];
                const bool textured = static_cast<bool>(cur.texture);
                if (mode != scene::ShadingMode::Flat || textured || shadows) {
                    cur.planes = weight_planes(vertices.clip[c[0]], vertices.clip[c[1]],
                                               vertices.clip[c[2]]);
                }
                if (textured) {
                    const auto& uvs = scene.objects[cur.object].mesh.uvs;
                    uint32_t base = object_vertex_base[cur.object];
                    cur.uv = TextureCoordinates(cur.planes, uvs[c[0] - base], uvs[c[1] - base],
                                                uvs[c[2] - base], frame.ndc_per_pixel);
                }
                if (shadows) {
                    for (int k = 0; k < 3; ++k) {
                        cur.position[k] = vertices.position[c[k]];
                        cur.normal[k] = vertices.normal[c[k]];
                    }
                    if (mode == scene::ShadingMode::Flat && !provoking) {
                        FacePoint f = face_point(cur.position[0], cur.position[1], cur.position[2]);
                        cur.face_normal = cur.flip ? -f.normal : f.normal;
                        ctx.shade_apart(f.centroid, cur.face_normal, *cur.material, cur.face_terms);
                    }
                    if (mode == scene::ShadingMode::Gouraud || provoking) {
                        const auto& terms = cur.flip ? vertices.back_terms : vertices.front_terms;
                        for (int k = 0; k < 3; ++k) cur.terms[k] = &terms[c[k] * n_terms];
                    }
                } else {
                    const std::vector<Color>& lit = cur.flip ? vertices.back : vertices.front;
                    const std::vector<Color>& lit_specular =
                        cur.flip ? vertices.back_specular : vertices.front_specular;
                    if (mode == scene::ShadingMode::Flat) {
                        // One evaluation per triangle (recomputed, identically, in another tile).
                        if (provoking) {
                            // GL_FLAT: the colour computed at the triangle's last vertex.
                            cur.flat = lit[c[2]];
                            if (textured) cur.flat_specular = lit_specular[c[2]];
                        } else {
                            FacePoint f =
                                face_point(vertices.position[c[0]], vertices.position[c[1]],
                                           vertices.position[c[2]]);
                            Vec3 n = cur.flip ? -f.normal : f.normal;
                            if (textured) {
                                shading::SplitColor split =
                                    ctx.shade_split(f.centroid, n, *cur.material);
                                cur.flat = split.primary;
                                cur.flat_specular = split.secondary;
                            } else {
                                cur.flat = ctx.shade(f.centroid, n, *cur.material);
                            }
                        }
                    } else {
                        for (int k = 0; k < 3; ++k) {
                            if (mode == scene::ShadingMode::Gouraud) {
                                cur.color[k] = lit[c[k]];
                                if (textured) cur.specular[k] = lit_specular[c[k]];
                            } else {
                                cur.position[k] = vertices.position[c[k]];
                                cur.normal[k] = vertices.normal[c[k]];
                            }
                        }
                    }
                }
            }
            if (shadows) {
                // Shadow maps: the visibility is looked up per pixel at the interpolated point,
                // in every shading mode (as OpenGL's shadow-map texturing follows
                // rasterization); vertex-lit and flat shading scale each light's terms apart.
                Vec3 w;
                Color texel(1.0f);
                if (cur.texture) {
                    TextureCoordinates::At at = cur.uv.at(cur.planes, frame.ndc_of_pixel(x, y));
                    w = at.weights;
                    texel = cur.texture.sample(at.uv, at.duv_dx, at.duv_dy);
                } else {
                    w = perspective_weights(cur.planes, frame.ndc_of_pixel(x, y));
                }
                Vec3 p = w.x * cur.position[0] + w.y * cur.position[1] + w.z * cur.position[2];
                // The normal the light's visibility is looked up with (its normal offset): the
                // face's with the face rule, else the interpolated one (as the viewer's GLSL).
                Vec3 n = cur.face_normal;
                if (mode != scene::ShadingMode::Flat || provoking) {
                    n = glm::normalize(w.x * cur.normal[0] + w.y * cur.normal[1] +
                                       w.z * cur.normal[2]);
                    if (cur.flip) n = -n;
                }
                shading::SplitColor lit;
                if (mode == scene::ShadingMode::Phong) {
                    lit = ctx.shade_split(p, n, *cur.material);
                } else if (mode == scene::ShadingMode::Gouraud) {
                    for (size_t k = 0; k < n_terms; ++k) {
                        mixed[k] = {w.x * cur.terms[0][k].primary + w.y * cur.terms[1][k].primary +
                                        w.z * cur.terms[2][k].primary,
                                    w.x * cur.terms[0][k].secondary +
                                        w.y * cur.terms[1][k].secondary +
                                        w.z * cur.terms[2][k].secondary};
                    }
                    lit = ctx.shadowed_sum(mixed, p, n);
                } else if (provoking) {
                    lit = ctx.shadowed_sum({cur.terms[2], n_terms}, p, n);
                } else {
                    lit = ctx.shadowed_sum(cur.face_terms, p, n);
                }
                row[x] = ctx.modulate(lit, texel);
                continue;
            }
            if (!cur.texture) {
                if (mode == scene::ShadingMode::Flat) {
                    row[x] = cur.flat;
                    continue;
                }
                Vec3 w = perspective_weights(cur.planes, frame.ndc_of_pixel(x, y));
                if (mode == scene::ShadingMode::Gouraud) {
                    row[x] = w.x * cur.color[0] + w.y * cur.color[1] + w.z * cur.color[2];
                    continue;
                }
                // Phong shading: position and normal interpolated, the normal renormalised.
                Vec3 p = w.x * cur.position[0] + w.y * cur.position[1] + w.z * cur.position[2];
                Vec3 n =
                    glm::normalize(w.x * cur.normal[0] + w.y * cur.normal[1] + w.z * cur.normal[2]);
                row[x] = ctx.shade(p, cur.flip ? -n : n, *cur.material);
                continue;
            }
            // Textured: the texture is sampled per pixel in every shading mode (as OpenGL's
            // texturing follows rasterization), then modulates the primary colour.
            TextureCoordinates::At at = cur.uv.at(cur.planes, frame.ndc_of_pixel(x, y));
            Color texel = cur.texture.sample(at.uv, at.duv_dx, at.duv_dy);
            shading::SplitColor lit;
            const Vec3& w = at.weights;
            if (mode == scene::ShadingMode::Flat) {
                lit = {cur.flat, cur.flat_specular};
            } else if (mode == scene::ShadingMode::Gouraud) {
                lit = {w.x * cur.color[0] + w.y * cur.color[1] + w.z * cur.color[2],
                       w.x * cur.specular[0] + w.y * cur.specular[1] + w.z * cur.specular[2]};
            } else {
                Vec3 p = w.x * cur.position[0] + w.y * cur.position[1] + w.z * cur.position[2];
                Vec3 n =
                    glm::normalize(w.x * cur.normal[0] + w.y * cur.normal[1] + w.z * cur.normal[2]);
                lit = ctx.shade_split(p, cur.flip ? -n : n, *cur.material);
            }
            row[x] = ctx.modulate(lit, texel);
        }
    }
}

void Rasterizer::Impl::prepare(const scene::Scene& scene, int width, int height,
                               const LightingContext& ctx) {
    frame.width = width;
    frame.height = height;
    frame.tiles_x = (width + tile_size - 1) / tile_size;
    frame.tiles_y = (height + tile_size - 1) / tile_size;
    frame.ndc_per_pixel = {2.0f / static_cast<float>(width), 2.0f / static_cast<float>(height)};
    // Keep fixed-point coordinates within 2^28 so that edge products fit in 64 bits: window
    // coordinates stay within (guard + 1) / 2 frame sizes of the origin.
    frame.guard = std::max(1.0f, std::floor(static_cast<float>(1 << 20) /
                                            static_cast<float>(std::max(width, height))) -
                                     1.0f);
    float aspect = static_cast<float>(width) / static_cast<float>(height);
    Mat4 clip_from_world = scene.camera.clip_from_view(aspect) * scene.camera.view_from_world();
    vertex_stage(scene, clip_from_world, ctx);
    triangle_stage(scene);
}

template <typename F>
auto Rasterizer::Impl::in_arena(int threads, F&& f) {
    // Kept between frames: making an arena per frame costs thread start-up each time.
    int concurrency = threads > 0 ? threads : tbb::task_arena::automatic;
    if (!arena || arena_concurrency != concurrency) {
        arena = std::make_unique<tbb::task_arena>(concurrency);
        arena_concurrency = concurrency;
    }
    return arena->execute(std::forward<F>(f));
}

void Rasterizer::render_into(const scene::Scene& scene, const RasterOptions& options,
                             image::Image& out) {
    int aa = std::max(1, options.aa);
    int width = scene.image.width * aa, height = scene.image.height * aa;
    LightingContext ctx = LightingContext::from_scene(scene);
    if (scene.render.shadows) {
        ShadowMaps planned = ShadowMaps::plan(scene, ctx.lights);
        planned.reuse_storage(std::move(m_impl->shadow_maps));
        m_impl->shadow_maps = std::move(planned);
    }
    image::Image& target = aa == 1 ? out : m_impl->supersampled;
    if (target.width != width || target.height != height) target = image::Image(width, height);
    auto stopped = [&] { return options.stop != nullptr && *options.stop != 0; };
    m_impl->in_arena(options.threads, [&] {
        if (scene.render.shadows) {
            m_impl->shadow_maps.draw(scene);
            ctx.shadows = &m_impl->shadow_maps;
            if (stopped()) return;
        }
        m_impl->prepare(scene, width, height, ctx);
        if (stopped()) return;
        tbb::parallel_for(0, m_impl->frame.tiles_x * m_impl->frame.tiles_y, [&](int tile) {
            if (!stopped()) m_impl->tile_stage(scene, ctx, tile, &target, false);
        });
    });
    if (aa != 1 && !stopped()) out = image::downsample_box(target, aa);
}

image::Image Rasterizer::render(const scene::Scene& scene, const RasterOptions& options) {
    image::Image out;
    render_into(scene, options, out);
    return out;
}

std::optional<PixelProbe> Rasterizer::probe(const scene::Scene& scene, int x, int y,
                                            const RasterOptions& options) {
    if (x < 0 || y < 0 || x >= scene.image.width || y >= scene.image.height) return std::nullopt;
    LightingContext ctx = LightingContext::from_scene(scene);
    return m_impl->in_arena(options.threads, [&]() -> std::optional<PixelProbe> {
        Impl& impl = *m_impl;
        impl.prepare(scene, scene.image.width, scene.image.height, ctx);
        size_t pixels = static_cast<size_t>(impl.frame.width) * impl.frame.height;
        impl.frame.depth.assign(pixels, 1.0f);
        impl.frame.visible.assign(pixels, no_triangle);
        impl.tile_stage(scene, ctx, (y / tile_size) * impl.frame.tiles_x + x / tile_size, nullptr,
                        true);
        size_t pixel = static_cast<size_t>(y) * scene.image.width + x;
        uint32_t t = impl.frame.visible[pixel];
        if (t == no_triangle) return std::nullopt;
        uint32_t object = m_impl->object_of(t);
        auto c = impl.corners(scene, object, t);
        WeightPlanes planes = weight_planes(impl.vertices.clip[c[0]], impl.vertices.clip[c[1]],
                                            impl.vertices.clip[c[2]]);
        Vec2 ndc = impl.frame.ndc_of_pixel(x, y);
        PixelProbe probe{object, t - impl.object_triangle_base[object],
                         perspective_weights(planes, ndc), impl.back_facing[t] != 0,
                         impl.frame.depth[pixel]};
        if (const ObjectTexture& texture = impl.object_texture[object]) {
            const auto& uvs = scene.objects[object].mesh.uvs;
            uint32_t base = impl.object_vertex_base[object];
            TextureCoordinates tc(planes, uvs[c[0] - base], uvs[c[1] - base], uvs[c[2] - base],
                                  impl.frame.ndc_per_pixel);
            TextureCoordinates::At at = tc.at(planes, ndc);
            probe.textured = true;
            probe.uv = at.uv;
            probe.duv_dx = at.duv_dx;
            probe.duv_dy = at.duv_dy;
            probe.lod = texture.texture->lod(texture.matrix.apply_derivative(at.duv_dx),
                                             texture.matrix.apply_derivative(at.duv_dy));
            probe.texel = texture.sample(at.uv, at.duv_dx, at.duv_dy);
        }
        return probe;
    });
}

image::Image render(const scene::Scene& scene, const RasterOptions& options) {
    return Rasterizer().render(scene, options);
}

}  // namespace illum::raster
