// What a render will need in memory, estimated before anything big is allocated, and the budget
// it is checked against (docs/scene-format.md, "Limits"; README, --memory-limit).
//
// The estimates are upper-end figures for the peak resident memory of the process: the sizes of
// the arrays that loading and rendering allocate, times the growth and temporary copies they
// make, with per-triangle and per-pixel constants measured against /usr/bin/time -v (the
// constants below say how). They are meant to be within a small factor of the truth, never
// far below it, so that a refusal is right and an accepted render does not meet the OOM killer.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace illum::scene {

struct Scene;

// ---- constants (bytes) ---------------------------------------------------------------------

/// A scene::Mesh vertex (position, normal: 12 each; uv: 8) and triangle (3 x uint32).
inline constexpr uint64_t mesh_bytes_per_vertex = 32;
inline constexpr uint64_t mesh_bytes_per_triangle = 12;
/// Peak while a mesh is built: vectors grow by doubling (up to 2x their size) and subdivision
/// holds its input, its output and an edge table at once.
inline constexpr uint64_t mesh_build_factor = 2;
/// Loading a mesh file (OBJ, PLY, glTF through assimp), per byte of the file: the text or
/// buffers, the parsed arrays and the scene::Mesh. Measured (with the rasterizer's arrays):
/// a 18.6 MB binary PLY of 980k triangles, 2.9 bytes of peak RSS per file byte above the empty
/// process; the same grid as a 32.7 MB OBJ, 1.8. A .gltf's buffers are other files: its import
/// is only counted once loaded (estimate_render).
inline constexpr uint64_t mesh_file_bytes_per_byte = 4;
/// Triangles per byte of a mesh file, upper end: binary PLY ~19 bytes a triangle, OBJ ~33.
inline constexpr uint64_t mesh_file_bytes_per_triangle = 16;
/// Each object besides its mesh: the Object itself, its vectors' headers, the renderers'
/// per-object tables, an Embree geometry. Measured: 200k cubes, ~1.3 KB each.
inline constexpr uint64_t object_bytes = 1536;
/// toml++'s parsed tree per byte of scene file text (a node per value, each with its source
/// region). Measured: 3.5 MB of 60k material tables, ~24 bytes of RSS per byte.
inline constexpr uint64_t toml_bytes_per_byte = 24;
/// A decoded texel: linear RGB floats (12 bytes), with the mip chain 4/3 of that, plus the 8- or
/// 16-bit decode buffer (up to 6 bytes for 16-bit RGB) while it is converted.
inline constexpr uint64_t texture_bytes_per_texel = 16 + 6;
/// The rasterizer per vertex (clip and window positions, world positions and normals, lit
/// colours: ~64 bytes) and per triangle (facing, the per-tile setups of the visible ones).
/// Measured: a 980k-triangle grid adds ~26 MB at 64 x 48; 200k cubes (4.8 M vertices) ~3 KB
/// a cube with their meshes and objects.
inline constexpr uint64_t raster_bytes_per_vertex = 64;
inline constexpr uint64_t raster_bytes_per_triangle = 16;
/// The ray tracers per triangle: Embree's BVH (RTC_BUILD_QUALITY_HIGH, its build temporaries
/// included) and the 3 world-space vertices and normals TraceScene keeps per triangle for
/// shading. Measured: the 980k-triangle grid, ~177 bytes a triangle beyond the rasterizer's
/// peak. (Spheres are traced analytically, but are counted as their triangles.)
inline constexpr uint64_t trace_bytes_per_triangle = 200;
/// Frame buffers per sample or pixel, measured at 2000 x 2000 (the written file's encoding
/// buffer included): the rasterizer's colour per sample with --aa > 1 (12: 11.1 measured) and
/// per pixel its depth, visible triangle and output image (24: 23.5 measured); Whitted's image
/// (24: 23 measured); the path tracer's film (sum, sum of squares, count: 52) and its output
/// (84: 78 measured).
inline constexpr uint64_t raster_bytes_per_sample = 12;
inline constexpr uint64_t raster_bytes_per_pixel = 24;
inline constexpr uint64_t whitted_bytes_per_pixel = 24;
inline constexpr uint64_t path_bytes_per_pixel = 84;
/// The process itself: code, libraries, thread stacks, TBB and Embree's arenas. Measured: 13 to
/// 16 MB peak RSS rendering one cube at 64 x 48 with each renderer.
inline constexpr uint64_t process_base_bytes = uint64_t{16} << 20;

// ---- estimates -----------------------------------------------------------------------------

/// Which renderer (and so which frame buffers and acceleration structure) the estimate is for.
enum class RenderKind { Raster, Whitted, Path, Viewer, None };

/// Vertices and triangles of a mesh-to-be.
struct MeshSize {
    uint64_t vertices = 0;
    uint64_t triangles = 0;
};

/// make_sphere(stacks, slices): (stacks + 1)(slices + 1) vertices, 2 slices (stacks - 1) triangles.
MeshSize sphere_size(int stacks, int slices);
/// After `levels` of subdivision: triangles x 4 per level, one new vertex per edge. Edges are
/// counted as vertices + triangles (Euler: exact for a disc, as a sphere cut at its seam is,
/// 3/2 of the triangles for a closed mesh; only triangle soup has more).
MeshSize subdivided_size(MeshSize size, int levels);
/// Bytes of a scene::Mesh of that size (as stored, not while it is built).
uint64_t mesh_bytes(MeshSize size);

/// One consumer of memory, for the list in a refusal.
struct MemoryItem {
    std::string what;  ///< "object \"ball\" (sphere, 4096 x 4096 stacks x slices)"
    uint64_t bytes = 0;
};

/// The estimated peak of a render: the total, and the largest items for the message (a scene of
/// a million objects keeps only these, not a million strings).
struct MemoryEstimate {
    static constexpr size_t kept = 5;

    uint64_t total = 0;
    uint64_t count = 0;               ///< items added
    std::vector<MemoryItem> largest;  ///< at most `kept`, largest first

    void add(std::string what, uint64_t bytes);
};

/// Frame buffers of a width x height render with aa x aa samples a pixel (raster) by `kind`.
uint64_t frame_bytes(RenderKind kind, int64_t width, int64_t height, int aa);
/// The renderer's structures (the rasterizer's vertex and setup arrays, or the tracers' Embree
/// scene and shading copies) for meshes of `size` in all.
uint64_t renderer_bytes(RenderKind kind, MeshSize size);

/// What rendering `scene`, as loaded (its meshes and textures are there), with `kind` at the
/// scene's image size will need: each object's mesh, each texture, the renderer's structures,
/// the frame buffers and the process itself.
MemoryEstimate estimate_render(const Scene& scene, RenderKind kind, int aa = 1);
/// Adds to `estimate` what rendering needs beyond the meshes and textures: the objects' records
/// (object_bytes each), and unless `kind` is None, the renderer's structures for meshes of
/// `size` in all, the frame buffers and the process. `spheres` is the part of `size` that is
/// sphere objects: the tracers intersect those exactly, keeping only a world-space copy of the
/// mesh (mesh_bytes) instead of Embree triangles.
void add_render_items(MemoryEstimate& estimate, RenderKind kind, MeshSize size, MeshSize spheres,
                      uint64_t objects, int64_t width, int64_t height, int aa);

// ---- the budget ----------------------------------------------------------------------------

/// How much a render may use. 0 = no limit.
struct MemoryBudget {
    uint64_t limit = 0;
    /// How the user sets it, for the message: "--memory-limit".
    std::string origin = "--memory-limit";
};

/// The default budget: 75 % of the machine's physical memory (sysconf), 0 when unknown. Not all
/// of it: the rest is for the system, page cache and whatever else runs; the estimates are
/// upper-end, so a render accepted near the limit still fits.
uint64_t default_memory_limit();
/// The budget for a --memory-limit value: nullopt means the default (default_memory_limit()).
MemoryBudget memory_budget(std::optional<uint64_t> limit);

/// "4G", "512M", "1.5G", "100k", "123456" (bytes; K/M/G/T powers of 1024, optional "B" or "iB",
/// case-insensitive), "0" or "none" (no limit). nullopt when not such a size.
std::optional<uint64_t> parse_memory_size(std::string_view text);
/// "70.4 GB", "512 MB", "12 KB", "100 bytes": powers of 1024 with one decimal.
std::string format_bytes(uint64_t bytes);

/// Thrown when an estimate exceeds the budget; what() names the total, the limit and the largest
/// items. Scene content, not usage: the CLI exits with 1.
class MemoryLimitError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Throws MemoryLimitError when estimate.total() > budget.limit (a limit of 0 never throws):
/// "WHAT needs ~70.4 GB, over the 17.2 GB memory limit (--memory-limit): object "s3" (sphere,
/// 4096 x 4096): 1.8 GB; ...; and 37 more". `what` is e.g. "rendering scenes/x.toml".
void check_memory(const MemoryEstimate& estimate, const MemoryBudget& budget,
                  std::string_view what);

}  // namespace illum::scene
