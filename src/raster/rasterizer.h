// The software rasterizer: OpenGL's pipeline on the CPU (no OpenGL), with flat, Gouraud and
// Phong shading and the illumination models from shading/.
//
// Pipeline: vertices transformed (and, for Gouraud, lit) in parallel; triangles clipped in
// homogeneous space (near and far planes, and a guard band for the sides), snapped to
// 1/256-pixel fixed point with OpenGL's viewport mapping (pixel centres at +0.5) and binned into
// screen tiles; each tile then rasterizes its triangles in primitive order (top-left fill rule,
// depth test GL_LESS) into a visibility buffer and shades each visible pixel once. Tiles run in
// parallel on oneTBB; since each tile sees its triangles in the same order whatever the thread
// count, the image is the same at any thread count.
#pragma once

#include "core/math.h"
#include "image/image.h"
#include "scene/scene.h"

#include <csignal>
#include <cstdint>
#include <memory>
#include <optional>

namespace illum::raster {

struct RasterOptions {
    int threads = 0;  ///< worker threads; 0 = all cores
    int aa = 1;       ///< N x N samples per pixel, box-filtered; >= 1
    /// Polled after the triangle set-up and before each screen tile: once non-zero (a signal
    /// handler's flag), the render returns early and its image is incomplete, to be dropped.
    const volatile std::sig_atomic_t* stop = nullptr;
};

/// What covers one pixel (its centre), as the rasterizer saw it.
struct PixelProbe {
    uint32_t object = 0;     ///< index into Scene::objects
    uint32_t triangle = 0;   ///< triangle index in that object's mesh
    Vec3 barycentric{0.0f};  ///< perspective-correct weights of the triangle's three vertices
    bool back_facing = false;
    float depth = 0.0f;  ///< window depth in [0, 1]
    /// Textured objects (a loaded texture and texture coordinates): what the pixel samples.
    bool textured = false;
    Vec2 uv{0.0f};                    ///< interpolated, before the material's scale and offset
    Vec2 duv_dx{0.0f}, duv_dy{0.0f};  ///< per pixel, for the mipmap level
    float lod = 0.0f;                 ///< OpenGL's lambda (after scale)
    Color texel{1.0f};                ///< the filtered texture colour
};

/// Holds the frame buffers between frames so that repeated renders reuse their memory.
class Rasterizer {
public:
    Rasterizer();
    ~Rasterizer();
    Rasterizer(const Rasterizer&) = delete;
    Rasterizer& operator=(const Rasterizer&) = delete;

    /// Renders the scene at scene.image.width x height.
    image::Image render(const scene::Scene& scene, const RasterOptions& options = {});
    /// The same into `out`, reusing its memory when it already has the right size (for
    /// repeated frames, as an OpenGL framebuffer is reused).
    void render_into(const scene::Scene& scene, const RasterOptions& options, image::Image& out);

    /// The triangle visible at the centre of pixel (x, y) (row 0 at the top), or nothing when
    /// the background shows there. Same pipeline as `render`, without anti-aliasing.
    std::optional<PixelProbe> probe(const scene::Scene& scene, int x, int y,
                                    const RasterOptions& options = {});

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// One-shot convenience: Rasterizer().render(scene, options).
image::Image render(const scene::Scene& scene, const RasterOptions& options = {});

}  // namespace illum::raster
