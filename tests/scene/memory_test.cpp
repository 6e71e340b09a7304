// The memory estimate and budget (scene/memory.h) and the image-size rule (scene/limits.h).
#include "scene/memory.h"

#include "scene/limits.h"
#include "scene/primitives.h"
#include "scene/scene.h"
#include "scene/subdivision.h"

#include <gtest/gtest.h>

#include <string>

namespace illum::scene {
namespace {

TEST(MemoryEstimate, SphereSizeIsWhatMakeSphereBuilds) {
    for (auto [stacks, slices] : {std::pair{2, 3}, std::pair{16, 32}, std::pair{7, 100}}) {
        Mesh m = make_sphere(1.0f, stacks, slices);
        MeshSize s = sphere_size(stacks, slices);
        EXPECT_EQ(s.vertices, m.vertex_count()) << stacks << "x" << slices;
        EXPECT_EQ(s.triangles, m.triangle_count()) << stacks << "x" << slices;
    }
}

TEST(MemoryEstimate, SubdivisionQuadruplesTrianglesAndBoundsVertices) {
    Mesh m = make_sphere(1.0f, 8, 16);
    MeshSize s = subdivided_size({m.vertex_count(), m.triangle_count()}, 2);
    Mesh d = subdivide(m, SubdivisionScheme::Midpoint, 2);
    EXPECT_EQ(s.triangles, d.triangle_count());
    // One vertex per edge, edges = vertices + triangles (Euler, for the sphere cut at its seam).
    EXPECT_GE(s.vertices, d.vertex_count());
    EXPECT_LE(s.vertices, 2 * d.vertex_count());
}

TEST(MemoryEstimate, SaturatesInsteadOfWrapping) {
    MeshSize s = subdivided_size({1u << 30, 1u << 30}, 40);
    EXPECT_EQ(s.triangles, UINT64_MAX);
    EXPECT_EQ(mesh_bytes(s), UINT64_MAX);
}

TEST(MemoryEstimate, FrameBuffersFollowTheRenderer) {
    EXPECT_EQ(frame_bytes(RenderKind::Raster, 100, 10, 1), 1000 * raster_bytes_per_pixel);
    EXPECT_EQ(frame_bytes(RenderKind::Raster, 100, 10, 4),
              16000 * raster_bytes_per_sample + 1000 * raster_bytes_per_pixel);
    EXPECT_EQ(frame_bytes(RenderKind::Path, 100, 10, 1), 1000 * path_bytes_per_pixel);
    EXPECT_EQ(frame_bytes(RenderKind::None, 100, 10, 1), 0u);
}

TEST(MemoryEstimate, KeepsTheLargestItemsInOrder) {
    MemoryEstimate e;
    for (int i = 0; i < 100; ++i) e.add("item " + std::to_string(i), static_cast<uint64_t>(i));
    EXPECT_EQ(e.count, 100u);
    EXPECT_EQ(e.total, 4950u);
    ASSERT_EQ(e.largest.size(), MemoryEstimate::kept);
    EXPECT_EQ(e.largest[0].what, "item 99");
    EXPECT_EQ(e.largest[4].what, "item 95");
}

TEST(MemoryEstimate, RenderOfALoadedSceneCountsMeshesAndFrame) {
    Scene s;
    s.image.width = 64;
    s.image.height = 32;
    Object o;
    o.name = "ball";
    o.mesh = make_sphere(1.0f, 16, 32);
    s.objects.push_back(o);
    MemoryEstimate e = estimate_render(s, RenderKind::Whitted);
    uint64_t mesh = mesh_bytes({o.mesh.vertex_count(), o.mesh.triangle_count()});
    EXPECT_EQ(e.total, mesh + object_bytes +
                           renderer_bytes(RenderKind::Whitted,
                                          {o.mesh.vertex_count(), o.mesh.triangle_count()}) +
                           frame_bytes(RenderKind::Whitted, 64, 32, 1) + process_base_bytes);
    EXPECT_EQ(e.count, 5u);
    EXPECT_EQ(renderer_bytes(RenderKind::Whitted, {10, 20}), 20 * trace_bytes_per_triangle);
    EXPECT_EQ(renderer_bytes(RenderKind::Raster, {10, 20}),
              10 * raster_bytes_per_vertex + 20 * raster_bytes_per_triangle);
}

TEST(MemoryBudget, ParsesSizes) {
    EXPECT_EQ(parse_memory_size("4G"), uint64_t{4} << 30);
    EXPECT_EQ(parse_memory_size("512M"), uint64_t{512} << 20);
    EXPECT_EQ(parse_memory_size("512mib"), uint64_t{512} << 20);
    EXPECT_EQ(parse_memory_size("1.5g"), uint64_t{3} << 29);
    EXPECT_EQ(parse_memory_size("100k"), uint64_t{102400});
    EXPECT_EQ(parse_memory_size("123"), uint64_t{123});
    EXPECT_EQ(parse_memory_size("0"), uint64_t{0});
    EXPECT_EQ(parse_memory_size("none"), uint64_t{0});
    EXPECT_FALSE(parse_memory_size(""));
    EXPECT_FALSE(parse_memory_size("-1G"));
    EXPECT_FALSE(parse_memory_size("4X"));
    EXPECT_FALSE(parse_memory_size("G"));
    EXPECT_FALSE(parse_memory_size("1e30"));
}

TEST(MemoryBudget, FormatsBytes) {
    EXPECT_EQ(format_bytes(100), "100 bytes");
    EXPECT_EQ(format_bytes(1536), "1.5 KB");
    EXPECT_EQ(format_bytes(uint64_t{70} << 30), "70.0 GB");
}

TEST(MemoryBudget, DefaultIsThreeQuartersOfPhysicalMemory) {
    uint64_t limit = default_memory_limit();
    EXPECT_GT(limit, uint64_t{64} << 20);
    EXPECT_EQ(memory_budget(std::nullopt).limit, limit);
    EXPECT_EQ(memory_budget(uint64_t{5}).limit, 5u);
}

TEST(MemoryBudget, RefusalNamesTotalLimitAndLargestItems) {
    MemoryEstimate e;
    e.add("object[0] \"a\"", uint64_t{3} << 30);
    e.add("object[1] \"b\"", uint64_t{1} << 30);
    for (int i = 0; i < 7; ++i) e.add("small", 10);
    MemoryBudget b{uint64_t{2} << 30, "--memory-limit"};
    try {
        check_memory(e, b, "rendering x.toml");
        FAIL() << "not refused";
    } catch (const MemoryLimitError& err) {
        std::string m = err.what();
        EXPECT_EQ(m.find("rendering x.toml needs ~4.0 GB, over the 2.0 GB memory limit "
                         "(--memory-limit): object[0] \"a\": 3.0 GB; object[1] \"b\": 1.0 GB;"),
                  0u)
            << m;
        EXPECT_NE(m.find("; and 4 more"), std::string::npos) << m;
    }
    EXPECT_NO_THROW(check_memory(e, MemoryBudget{uint64_t{5} << 30}, "x"));
    EXPECT_NO_THROW(check_memory(e, MemoryBudget{0}, "x"));  // no limit
}

TEST(Limits, ImageSize) {
    EXPECT_EQ(check_image_size(640, 480), "");
    EXPECT_EQ(check_image_size(16384, 16384), "");
    EXPECT_EQ(check_image_size(32768, 8192), "");
    EXPECT_EQ(check_image_size(0, 480), "width 0 is out of range; allowed [1, 32768]");
    EXPECT_EQ(check_image_size(640, 32769), "height 32769 is out of range; allowed [1, 32768]");
    EXPECT_EQ(check_image_size(32768, 32768),
              "32768 x 32768 = 1073741824 pixels is too large; at most 268435456 (2^28) pixels "
              "are allowed");
    EXPECT_NE(check_image_size(16384, 16384, 4).find("at most 1073741824 (2^30)"),
              std::string::npos);
    EXPECT_EQ(check_image_size(8192, 8192, 4), "");
}

}  // namespace
}  // namespace illum::scene
