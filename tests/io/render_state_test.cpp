// The render state file (io/render_state.h): exact round trip, the checks on reading, and the
// scene digest telling which part of a scene changed.
#include "io/render_state.h"

#include "core/error.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace illum::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
    fs::path dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "render_state";
    fs::create_directories(dir);
    return dir / name;
}

RenderStateInfo sample_info() {
    RenderStateInfo info;
    info.version = "1.2.3";
    info.width = 3;
    info.height = 2;
    info.spp = 17;
    info.seed = 4000000000u;
    info.max_depth = 9;
    info.filter = "tent";
    info.sampler = "independent";
    info.nonfinite_samples = 5;
    info.scene.camera = 0xfedcba9876543210ull;
    info.scene.textures = 1;
    return info;
}

TEST(RenderState, RoundTripIsExact) {
    RenderStateInfo info = sample_info();
    std::vector<DVec3> sum(6), sum_sq(6);
    for (size_t i = 0; i < 6; ++i) {
        sum[i] = DVec3(0.1 * static_cast<double>(i), 1e300, -0.0);
        sum_sq[i] = DVec3(std::nextafter(1.0, 2.0), 3.0, 5e-324);
    }
    fs::path p = scratch("round.illum-state");
    write_render_state(p, info, sum, sum_sq);
    RenderState back = read_render_state(p);
    EXPECT_EQ(back.info.version, "1.2.3");
    EXPECT_EQ(back.info.spp, 17u);
    EXPECT_EQ(back.info.seed, 4000000000u);
    EXPECT_EQ(back.info.filter, "tent");
    EXPECT_EQ(back.info.nonfinite_samples, 5u);
    EXPECT_TRUE(render_state_differences(back.info, info).empty());
    ASSERT_EQ(back.sum.size(), 6u);
    EXPECT_EQ(0, std::memcmp(back.sum.data(), sum.data(), 6 * sizeof(DVec3)));
    EXPECT_EQ(0, std::memcmp(back.sum_sq.data(), sum_sq.data(), 6 * sizeof(DVec3)));
    EXPECT_EQ(render_state_path("out/a.exr"), fs::path("out/a.exr.illum-state"));
}

TEST(RenderState, EveryDamagedByteIsRefused) {
    RenderStateInfo info = sample_info();
    std::vector<DVec3> sum(6, DVec3(1.0)), sum_sq(6, DVec3(2.0));
    fs::path p = scratch("damaged.illum-state");
    write_render_state(p, info, sum, sum_sq);
    std::ifstream in(p, std::ios::binary);
    const std::string good{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    // Each byte flipped in turn, and each length cut short: refused with an IoError, never
    // read as another state (or a crash).
    for (size_t i = 0; i < good.size(); ++i) {
        std::string bad = good;
        bad[i] = static_cast<char>(bad[i] ^ 0x01);
        std::ofstream(p, std::ios::binary) << bad;
        EXPECT_THROW(read_render_state(p), IoError) << "byte " << i;
    }
    for (size_t n = 0; n < good.size(); n += 7) {
        std::ofstream(p, std::ios::binary) << good.substr(0, n);
        EXPECT_THROW(read_render_state(p), IoError) << n << " bytes";
    }
    std::ofstream(p, std::ios::binary) << good << "x";
    EXPECT_THROW(read_render_state(p), IoError);
    try {
        std::ofstream(p, std::ios::binary) << good.substr(0, good.size() - 10);
        read_render_state(p);
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
}

TEST(RenderState, DigestNamesThePartThatChanged) {
    scene::Scene s;
    s.objects.push_back(scene::Object{});
    s.objects[0].mesh = scene::make_cube();
    s.lights.push_back(scene::Light{});
    s.materials.push_back(scene::Material{});
    const SceneDigest base = scene_digest(s);
    RenderStateInfo a = sample_info(), b = sample_info();
    a.scene = base;
    auto changed = [&](const scene::Scene& other) {
        b.scene = scene_digest(other);
        std::vector<std::string> d = render_state_differences(a, b);
        return d.size() == 1 ? d[0] : std::to_string(d.size()) + " differences";
    };
    scene::Scene t = s;
    t.camera.fov += 1.0f;
    EXPECT_EQ(changed(t), "the scene's camera changed");
    t = s;
    t.objects[0].mesh.positions[0].x += 1e-6f;
    EXPECT_EQ(changed(t), "the scene's objects changed");
    t = s;
    t.objects[0].translate.y = 1.0f;
    EXPECT_EQ(changed(t), "the scene's objects changed");
    t = s;
    t.materials[0].diffuse.y = 0.5f;
    EXPECT_EQ(changed(t), "the scene's materials changed");
    t = s;
    t.lights[0].diffuse = Color(2.0f);
    EXPECT_EQ(changed(t), "the scene's lights changed");
    t = s;
    t.image.background = Color(0.1f);
    EXPECT_EQ(changed(t), "the scene's background changed");
    t = s;
    t.render.model = scene::IlluminationModel::Lambert;
    EXPECT_EQ(changed(t), "the scene's [render] settings changed");
    t = s;
    t.textures.push_back(scene::Texture::from_texels("t", 1, 1, {Color(1.0f)}));
    EXPECT_EQ(changed(t), "the scene's textures changed");
    // Names, source positions and the PNG encoding do not count.
    t = s;
    t.objects[0].name = "renamed";
    t.materials[0].name = "renamed";
    t.image.encoding = Encoding::Raw;
    EXPECT_EQ(changed(t), "0 differences");
    b = sample_info();
    b.scene = base;
    b.seed = 1;
    b.width = 4;
    ASSERT_EQ(render_state_differences(a, b).size(), 2u);
    EXPECT_EQ(render_state_differences(a, b)[0], "image size: 3x2 in the state, 4x2 now");
    EXPECT_EQ(render_state_differences(a, b)[1], "seed: 4000000000 in the state, 1 now");
}

}  // namespace
}  // namespace illum::io
