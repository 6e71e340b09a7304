// render::render, the one entry point: each renderer gives exactly the image its own function
// gives, the path tracer's film continues from a resumed one, and a stop or bad options are
// reported.
#include "render/render.h"

#include "io/scene_toml.h"
#include "raster/rasterizer.h"
#include "trace/path.h"
#include "trace/trace_scene.h"
#include "trace/whitted.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <stdexcept>

namespace illum::render {
namespace {

namespace fs = std::filesystem;

scene::Scene small_scene(const char* example) {
    scene::Scene s = io::load_scene(fs::path(ILLUM_SOURCE_DIR) / "examples" / example);
    s.image.width = 48;
    s.image.height = 36;
    return s;
}

TEST(Render, EachRendererGivesItsOwnFunctionsImage) {
    scene::Scene s = small_scene("lecture/all-three.toml");
    RenderOptions o;
    o.aa = 2;
    raster::RasterOptions ro;
    ro.aa = 2;
    EXPECT_EQ(render(s, Renderer::Raster, o).image.pixels, raster::render(s, ro).pixels);

    trace::WhittedOptions wo;
    wo.aa = 2;
    RenderResult w = render(s, Renderer::Whitted, o);
    trace::WhittedStats stats;
    EXPECT_EQ(w.image.pixels, trace::render_whitted(s, wo, &stats).pixels);
    EXPECT_EQ(w.whitted.total(), stats.total());
    EXPECT_GT(w.whitted.camera_rays, 0u);

    o.spp = 3;
    o.seed = 7;
    RenderResult p = render(s, Renderer::Path, o);
    trace::TraceScene ts(s);
    trace::PathOptions po;
    po.spp = 3;
    po.seed = 7;
    po.max_depth = s.render.max_depth;
    trace::PathResult direct = trace::render_path(ts, po);
    EXPECT_EQ(p.image.pixels, direct.film.image().pixels);
    ASSERT_TRUE(p.film);
    EXPECT_EQ(p.path.spp, 3);
    EXPECT_FALSE(p.stopped);
}

TEST(Render, APathRenderContinuesAResumedFilm) {
    scene::Scene s = small_scene("cornell/cornell.toml");
    RenderOptions o;
    o.spp = 2;
    RenderResult first = render(s, Renderer::Path, o);
    o.spp = 5;
    RenderResult whole = render(s, Renderer::Path, o);
    o.resume = std::move(first.film);
    RenderResult continued = render(s, Renderer::Path, o);
    EXPECT_EQ(continued.path.spp, 5);
    EXPECT_EQ(continued.image.pixels, whole.image.pixels);
}

TEST(Render, AStopIsReported) {
    scene::Scene s = small_scene("lecture/all-three.toml");
    volatile std::sig_atomic_t stop = 1;
    RenderOptions o;
    o.stop = &stop;
    EXPECT_TRUE(render(s, Renderer::Raster, o).stopped);
    EXPECT_TRUE(render(s, Renderer::Whitted, o).stopped);
    RenderResult p = render(s, Renderer::Path, o);
    EXPECT_TRUE(p.stopped);
    EXPECT_EQ(p.path.spp, 0);
}

TEST(Render, BadOptionsThrow) {
    scene::Scene s = small_scene("lecture/all-three.toml");
    RenderOptions o;
    o.aa = 0;
    EXPECT_THROW(render(s, Renderer::Raster, o), std::invalid_argument);
    EXPECT_THROW(render(s, Renderer::Whitted, o), std::invalid_argument);
    o.aa = 1;
    o.spp = 0;  // without a time limit
    EXPECT_THROW(render(s, Renderer::Path, o), std::invalid_argument);
}

TEST(Render, NamesAndMemoryKinds) {
    EXPECT_EQ(parse_enum<Renderer>("whitted"), Renderer::Whitted);
    EXPECT_EQ(enum_choices<Renderer>(), "raster, whitted, path");
    EXPECT_EQ(render_kind(Renderer::Raster), scene::RenderKind::Raster);
    EXPECT_EQ(render_kind(Renderer::Whitted), scene::RenderKind::Whitted);
    EXPECT_EQ(render_kind(Renderer::Path), scene::RenderKind::Path);
}

}  // namespace
}  // namespace illum::render
