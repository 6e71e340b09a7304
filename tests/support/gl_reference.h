// An independent reference renderer: the scene drawn by Mesa's OpenGL (OSMesa, llvmpipe).
//
// The conformance tests compare illum's rasterizer against this. It uses OpenGL's own lighting
// and never calls shading/: the fixed-function pipeline (glLight, glMaterial, glLightModel,
// glShadeModel) for flat and Gouraud shading with model = opengl, and GLSL 1.20 programs that
// read the same GL light and material state (gl_LightSource[], gl_FrontMaterial, gl_LightModel)
// and evaluate OpenGL 2.1's equation (section 2.14.1) per fragment for Phong shading, or the
// lecture's phong / blinn-phong / lambert models per vertex or per fragment.
//
// What OpenGL cannot express is refused with std::invalid_argument rather than drawn wrongly:
// flat_rule = face (GL_FLAT always uses the provoking vertex), more than GL_MAX_LIGHTS lights,
// shininess or spot_exponent outside [0, 128], spot_cutoff outside [0, 90] and not 180.
//
// Output: the 8-bit RGBA framebuffer read back with glReadPixels, row 0 at the top, each value
// stored / 255 (so already clamped and quantised, with no sRGB decoding). The scene's encoding
// is ignored: the framebuffer holds raw values. Environment: nothing is set; llvmpipe reads
// LP_NUM_THREADS (default: all cores) and GALLIUM_DRIVER (llvmpipe or softpipe).
#pragma once

#include "image/image.h"
#include "scene/scene.h"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace illum::test {

/// A texture's source image as 8-bit RGBA, top row first: what the reference uploads for
/// scene.textures[i] (OpenGL decodes it itself, sRGB or linear as the material says).
struct TextureImage {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;
};

struct GlReferenceOptions {
    /// For model = opengl with flat or Gouraud shading: true draws with the fixed-function
    /// pipeline (the reference proper); false uses the GLSL per-vertex program instead, which
    /// lets a test check that program against Mesa's fixed-function lighting.
    bool fixed_function = true;
};

/// One OSMesa context with a width x height RGBA8 colour buffer and a 24-bit depth buffer.
/// Not thread-safe; every call makes its own context current on the calling thread.
class GlReference {
public:
    GlReference(int width, int height, GlReferenceOptions options = {});
    ~GlReference();
    GlReference(const GlReference&) = delete;
    GlReference& operator=(const GlReference&) = delete;

    /// upload + draw + read back. Resizes the frame buffer to scene.image if needed.
    image::Image render(const scene::Scene& scene, std::span<const TextureImage> textures = {});

    /// Copies the meshes (and, for textured objects, textures[material.texture.index]) into GL
    /// objects and keeps the rest of the scene (camera, lights, materials, settings) for `draw`.
    /// Textures: GL_MODULATE with GL_SEPARATE_SPECULAR_COLOR, mipmaps by GL_GENERATE_MIPMAP,
    /// the material's sampler, scale and offset (as the texture matrix). Throws
    /// std::invalid_argument for what GL cannot draw, or a textured object without its image.
    void upload(const scene::Scene& scene, std::span<const TextureImage> textures = {});
    /// Clears, draws the uploaded scene and waits for it (glFinish); no read-back. For
    /// benchmarks: repeated calls re-send no vertex data.
    void draw();
    /// The colour buffer of the last draw, row 0 at the top, values stored / 255.
    image::Image read_back();

    int width() const;
    int height() const;
    /// glGetString(GL_RENDERER), e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    std::string renderer() const;
    /// glGetString(GL_VERSION), e.g. "4.5 (Compatibility Profile) Mesa 22.3.6".
    std::string version() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace illum::test
