// Every size limit of illum in one place: the scene file, the command-line flags, `illum compare
// --vary` and the viewer all check against these (docs/scene-format.md, "Limits").
#pragma once

#include <cstdint>
#include <string>

namespace illum::scene {

/// Each image dimension, in pixels: [1, max_image_side]. 32768 is the largest framebuffer that
/// current OpenGL implementations allow (GL_MAX_RENDERBUFFER_SIZE); a viewer whose OpenGL allows
/// less says so when it draws.
inline constexpr int max_image_side = 32768;
/// width * height: 2^28 pixels (16384 x 16384), so that the float image (12 bytes a pixel,
/// 3 GiB) can be allocated on an ordinary machine.
inline constexpr int64_t max_image_pixels = int64_t{1} << 28;
/// width * height * aa^2: the rasterizer's supersampled frame (12 bytes a sample, 12 GiB).
inline constexpr int64_t max_image_samples = int64_t{1} << 30;
/// --aa N: N x N samples per pixel.
inline constexpr int max_aa = 16;
/// The path tracer's samples per pixel ([render] spp, --spp): 2^24, far beyond convergence of
/// any scene (the film counts in 32 bits, and a pass adds whole samples).
inline constexpr int max_spp = 1 << 24;

/// Sphere stacks and slices.
inline constexpr int max_sphere_divisions = 4096;
/// Subdivision levels, and the triangles one object may have after them.
inline constexpr int max_subdivide = 8;
inline constexpr int64_t max_subdivided_triangles = int64_t{1} << 27;

/// Counts in one scene file. A million objects is far beyond any hand-written or generated scene
/// that renders in reasonable time; lights are evaluated per shading point, so thousands already
/// make every pixel slow.
inline constexpr int64_t max_objects = int64_t{1} << 20;
inline constexpr int64_t max_lights = 4096;
inline constexpr int64_t max_materials = 65536;
/// Bytes of one scene file: toml++ keeps every value as a node with its source position, about
/// 24 times the text (measured, scene/memory.h), so 64 MiB of text is already ~1.5 GB parsed.
/// Hand-written scenes are kilobytes; meshes belong in mesh files.
inline constexpr int64_t max_scene_file_bytes = int64_t{64} << 20;

/// Renders in one `illum compare` sheet (rows x columns).
inline constexpr int64_t max_compare_renders = 1024;

/// Empty when a width x height image (with aa x aa samples a pixel) is within the limits above;
/// otherwise the reason, e.g. "20000 x 20000 = 400000000 pixels is too large; at most 268435456
/// (2^28) pixels are allowed".
std::string check_image_size(int64_t width, int64_t height, int64_t aa = 1);

}  // namespace illum::scene
