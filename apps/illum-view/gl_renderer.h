// The viewer's renderer: a Scene drawn with OpenGL 3.3 core and GLSL (shaders/) that mirror
// src/shading/illumination.h and src/raster's rules (flat `face` and `provoking`, Gouraud,
// Phong; two-sided lighting; GL_MODULATE textures with the specular added after, sampled from
// illum's own mip chain), into a linear RGBA32F framebuffer object that `read_back` returns as
// an image::Image, so that a screenshot goes through io::write_image like `illum render`.
//
// Needs a current OpenGL 3.3 core context (GlContext) for its whole life.
#pragma once

#include "image/image.h"
#include "scene/scene.h"
#include "shader_sources.h"

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace illum::view {

/// A shader failed to compile or link; what() holds the driver's log.
class ShaderError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// What the viewer shows beyond the scene's own settings.
struct DrawOptions {
    /// Per-term switches; all on draws the scene's equation exactly.
    bool emission = true;
    bool ambient = true;  ///< global ambient and every light's La ka
    bool diffuse = true;
    bool specular = true;
    bool wireframe = false;      ///< triangle edges over the shaded surface
    bool normals = false;        ///< vertex normals as lines
    float normal_length = 0.1f;  ///< world units (before the object's scale)
    /// Shadows: keep the last frame's shadow maps when nothing they depend on (lights, the
    /// shadow settings, geometry, transforms, which materials cast) has changed, as when only
    /// the camera moves. Off: drawn every frame (for timing against the rasterizer, which
    /// draws them every frame).
    bool reuse_shadow_maps = true;
};

class GlRenderer {
public:
    /// Compiles the shaders (built-in ones unless `sources` is given). Throws ShaderError.
    explicit GlRenderer(const ShaderSources& sources = builtin_shader_sources());
    ~GlRenderer();
    GlRenderer(const GlRenderer&) = delete;
    GlRenderer& operator=(const GlRenderer&) = delete;

    /// Recompiles from `sources`; on failure throws ShaderError and keeps the current programs.
    void set_shader_sources(const ShaderSources& sources);

    /// Copies the meshes and textures (every mip level, as linear RGB32F) into GL objects.
    /// Call again when geometry or textures change; lights, materials, camera and settings
    /// are read by `draw` on every frame. Throws std::invalid_argument for what the viewer
    /// cannot draw (an object without one normal per position).
    void upload(const scene::Scene& scene);
    /// Draws the uploaded geometry with `scene`'s camera, lights, materials and settings into
    /// the width x height framebuffer object (made or resized as needed) and waits for nothing.
    /// Throws std::invalid_argument for more than max_lights lights.
    void draw(const scene::Scene& scene, int width, int height, const DrawOptions& options = {});
    /// The last frame, linear, row 0 at the top (glFinish first).
    image::Image read_back();
    /// Waits until the last frame is drawn (glFinish), without reading it back: for timing.
    void finish();
    /// upload + draw at scene.image's size + read_back.
    image::Image render(const scene::Scene& scene, const DrawOptions& options = {});

    /// The RGBA32F colour texture of the last frame, for showing it in a window.
    uint32_t color_texture() const;
    int width() const;
    int height() const;
    /// Copies the last frame onto the currently bound draw framebuffer (the window), encoded
    /// as `encoding` (raw or sRGB), over the viewport (x, y, w, h).
    void present(Encoding encoding, int x, int y, int w, int h);

    static constexpr int max_lights = 16;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace illum::view
