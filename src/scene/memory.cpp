#include "scene/memory.h"

#include "core/text.h"
#include "scene/scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <unistd.h>

namespace illum::scene {

namespace {

/// a * b, saturating: estimates of absurd scenes must stay absurd, not wrap to small.
uint64_t mul(uint64_t a, uint64_t b) {
    if (a != 0 && b > UINT64_MAX / a) return UINT64_MAX;
    return a * b;
}

uint64_t add(uint64_t a, uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }

}  // namespace

MeshSize sphere_size(int stacks, int slices) {
    uint64_t st = static_cast<uint64_t>(std::max(stacks, 2));
    uint64_t sl = static_cast<uint64_t>(std::max(slices, 3));
    return {(st + 1) * (sl + 1), 2 * sl * (st - 1)};
}

MeshSize subdivided_size(MeshSize size, int levels) {
    for (int i = 0; i < levels; ++i) {
        size.vertices = add(size.vertices, add(size.vertices, size.triangles));
        size.triangles = mul(size.triangles, 4);
    }
    return size;
}

uint64_t mesh_bytes(MeshSize size) {
    return add(mul(size.vertices, mesh_bytes_per_vertex),
               mul(size.triangles, mesh_bytes_per_triangle));
}

void MemoryEstimate::add(std::string what, uint64_t bytes) {
    total = scene::add(total, bytes);
    ++count;
    if (largest.size() == kept && bytes <= largest.back().bytes) return;
    auto at = std::find_if(largest.begin(), largest.end(),
                           [&](const MemoryItem& item) { return item.bytes < bytes; });
    largest.insert(at, {std::move(what), bytes});
    if (largest.size() > kept) largest.pop_back();
}

uint64_t frame_bytes(RenderKind kind, int64_t width, int64_t height, int aa) {
    uint64_t pixels = mul(static_cast<uint64_t>(std::max<int64_t>(width, 0)),
                          static_cast<uint64_t>(std::max<int64_t>(height, 0)));
    uint64_t samples = mul(pixels, mul(static_cast<uint64_t>(aa), static_cast<uint64_t>(aa)));
    switch (kind) {
        case RenderKind::Raster:
        case RenderKind::Viewer:
            // The supersampled target exists only with aa > 1.
            return add(aa > 1 ? mul(samples, raster_bytes_per_sample) : 0,
                       mul(pixels, raster_bytes_per_pixel));
        case RenderKind::Whitted: return mul(pixels, whitted_bytes_per_pixel);
        case RenderKind::Path: return mul(pixels, path_bytes_per_pixel);
        case RenderKind::None: return 0;
    }
    return 0;
}

uint64_t renderer_bytes(RenderKind kind, MeshSize size) {
    switch (kind) {
        case RenderKind::Raster:
        case RenderKind::Viewer:
            return add(mul(size.vertices, raster_bytes_per_vertex),
                       mul(size.triangles, raster_bytes_per_triangle));
        case RenderKind::Whitted:
        case RenderKind::Path: return mul(size.triangles, trace_bytes_per_triangle);
        case RenderKind::None: return 0;
    }
    return 0;
}

void add_render_items(MemoryEstimate& estimate, RenderKind kind, MeshSize size, MeshSize spheres,
                      uint64_t objects, int64_t width, int64_t height, int aa) {
    if (objects > 0) {
        estimate.add(fmt::format("records and tables of {} objects", objects),
                     mul(objects, object_bytes));
    }
    if (kind == RenderKind::None) return;
    const char* name = kind == RenderKind::Raster    ? "the rasterizer's"
                       : kind == RenderKind::Viewer  ? "the viewer's"
                       : kind == RenderKind::Whitted ? "the Whitted tracer's (Embree BVH)"
                                                     : "the path tracer's (Embree BVH)";
    const bool tracer = kind == RenderKind::Whitted || kind == RenderKind::Path;
    if (tracer && spheres.triangles > 0) {
        estimate.add(fmt::format("{} world-space copies of the spheres", name),
                     mesh_bytes(spheres));
        size.vertices -= std::min(size.vertices, spheres.vertices);
        size.triangles -= std::min(size.triangles, spheres.triangles);
    }
    if (size.triangles > 0) {
        estimate.add(fmt::format("{} structures for {} triangles", name, size.triangles),
                     renderer_bytes(kind, size));
    }
    estimate.add(aa > 1 ? fmt::format("frame buffers ({} x {}, aa {})", width, height, aa)
                        : fmt::format("frame buffers ({} x {})", width, height),
                 frame_bytes(kind, width, height, aa));
    estimate.add("illum itself (code, libraries, threads)", process_base_bytes);
}

MemoryEstimate estimate_render(const Scene& scene, RenderKind kind, int aa) {
    MemoryEstimate estimate;
    MeshSize all, spheres;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& o = scene.objects[i];
        MeshSize size{o.mesh.vertex_count(), o.mesh.triangle_count()};
        all.vertices = add(all.vertices, size.vertices);
        all.triangles = add(all.triangles, size.triangles);
        if (o.shape == ShapeKind::Sphere) {
            spheres.vertices = add(spheres.vertices, size.vertices);
            spheres.triangles = add(spheres.triangles, size.triangles);
        }
        estimate.add(
            fmt::format("object[{}]{} ({} triangles)", i,
                        o.name.empty() ? "" : fmt::format(" \"{}\"", cut(o.name)), size.triangles),
            mesh_bytes(size));
    }
    for (const Texture& t : scene.textures) {
        uint64_t texels = 0;
        for (const TextureLevel& level : t.levels) texels = add(texels, level.texels.size());
        estimate.add(fmt::format("texture \"{}\" ({} x {})", cut(t.name), t.width(), t.height()),
                     mul(texels, sizeof(Color)));
    }
    add_render_items(estimate, kind, all, spheres, scene.objects.size(), scene.image.width,
                     scene.image.height, aa);
    if ((kind == RenderKind::Raster || kind == RenderKind::Viewer) && scene.render.shadows) {
        // At most six views a light (a cube), 4 bytes a texel (raster/shadow_map.h).
        uint64_t views = 0;
        for (const Light& l : scene.lights) views += l.position.w == 0.0f ? 1 : 6;
        uint64_t side = static_cast<uint64_t>(std::max(scene.render.shadow_map_size, 0));
        estimate.add(fmt::format("shadow maps (up to {} views of {} x {})", views, side, side),
                     mul(views, mul(side * side, 4)));
        // Vertex-lit shading keeps each light's two terms apart per vertex (and per side).
        if (kind == RenderKind::Raster && scene.render.shading != ShadingMode::Phong) {
            const uint64_t sides = scene.render.two_sided ? 2 : 1;
            const uint64_t per_vertex =
                mul(sides, mul(scene.lights.size() + 1, 2 * sizeof(float) * 3));
            estimate.add(fmt::format("the rasterizer's per-light vertex terms ({} lights)",
                                     scene.lights.size()),
                         mul(all.vertices, per_vertex));
        }
    }
    return estimate;
}

uint64_t default_memory_limit() {
    long pages = sysconf(_SC_PHYS_PAGES);
    long page_size = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page_size <= 0) return 0;
    return mul(static_cast<uint64_t>(pages), static_cast<uint64_t>(page_size)) / 4 * 3;
}

MemoryBudget memory_budget(std::optional<uint64_t> limit) {
    MemoryBudget budget;
    if (limit) {
        budget.limit = *limit;
    } else {
        budget.limit = default_memory_limit();
        budget.origin = "the default, 75 % of physical memory; --memory-limit";
    }
    return budget;
}

std::optional<uint64_t> parse_memory_size(std::string_view text) {
    std::string s;
    for (char c : text) {
        if (!std::isspace(static_cast<unsigned char>(c))) {
            s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        }
    }
    if (s == "none") return 0;
    double value = 0.0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end == s.data() || !(value >= 0.0)) return std::nullopt;
    std::string_view unit(end, static_cast<size_t>(s.data() + s.size() - end));
    double scale = 1.0;
    if (!unit.empty() && unit != "b") {
        static constexpr std::string_view prefixes = "kmgt";
        size_t p = prefixes.find(unit[0]);
        std::string_view rest = unit.substr(1);
        if (p == std::string_view::npos || !(rest.empty() || rest == "b" || rest == "ib")) {
            return std::nullopt;
        }
        scale = std::pow(1024.0, static_cast<double>(p + 1));
    }
    double bytes = std::round(value * scale);
    if (!(bytes < 1.8e19)) return std::nullopt;  // beyond uint64_t
    return static_cast<uint64_t>(bytes);
}

std::string format_bytes(uint64_t bytes) {
    static constexpr const char* units[] = {"KB", "MB", "GB", "TB", "PB", "EB"};
    if (bytes < 1024) return fmt::format("{} bytes", bytes);
    double v = static_cast<double>(bytes);
    int u = -1;
    while (v >= 1024.0 && u < 5) {
        v /= 1024.0;
        ++u;
    }
    return fmt::format("{:.1f} {}", v, units[u]);
}

void check_memory(const MemoryEstimate& estimate, const MemoryBudget& budget,
                  std::string_view what) {
    if (budget.limit == 0 || estimate.total <= budget.limit) return;
    std::string list;
    for (const MemoryItem& item : estimate.largest) {
        list +=
            fmt::format("{}{}: {}", list.empty() ? "" : "; ", item.what, format_bytes(item.bytes));
    }
    if (estimate.count > estimate.largest.size()) {
        list += fmt::format("; and {} more", estimate.count - estimate.largest.size());
    }
    throw MemoryLimitError(fmt::format("{} needs ~{}, over the {} memory limit ({}): {}", what,
                                       format_bytes(estimate.total), format_bytes(budget.limit),
                                       budget.origin, list));
}

}  // namespace illum::scene
