// `illum compare` end to end (the built binary, ILLUM_EXE), and the scene-file overrides it
// is built on (io::parse_scene_with). The sheet is written as PFM, so that each cell can be
// compared, in linear float and before any encoding, with a single render of the same scene.
#include "core/error.h"
#include "image/metrics.h"
#include "io/image_io.h"
#include "io/scene_toml.h"
#include "raster/rasterizer.h"
#include "report/sheet.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace illum {
namespace {

namespace fs = std::filesystem;
using io::KeyOverride;

// Two small spheres in two materials, small enough to render in milliseconds.
const std::string two_spheres = R"([camera]
eye = [0, 0, 5]
fov = 30

[image]
width = 48
height = 36
background = [0.02, 0.02, 0.05]

[render]
model = "phong"

[[light]]
position = [1, 1, 1, 0]

[[light]]
position = [-1, 0, 1, 0]
diffuse = 0.3

[material.red]
diffuse = [0.8, 0.1, 0.1]
shininess = 10

[material.blue]
diffuse = [0.1, 0.1, 0.8]
shininess = 20

[[object]]
shape = "sphere"
radius = 0.5
stacks = 6
slices = 8
translate = [-0.6, 0, 0]
material = "red"

[[object]]
shape = "sphere"
radius = 0.5
stacks = 6
slices = 8
translate = [0.6, 0, 0]
material = "blue"
)";

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct RunResult {
    int code = -1;
    std::string err;
};

class Compare : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "apps-compare" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
        std::ofstream(m_dir / "spheres.toml", std::ios::binary) << two_spheres;
    }

    RunResult run(const std::string& args) const {
        fs::path err = m_dir / "stderr.txt";
        std::string cmd = "cd '" + m_dir.string() + "' && '" + std::string(ILLUM_EXE) +
                          "' compare spheres.toml " + args + " > /dev/null 2> '" + err.string() +
                          "'";
        int status = std::system(cmd.c_str());
        return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(err)};
    }

    /// The scene as `illum compare` renders it for one cell.
    scene::Scene variant(const std::vector<KeyOverride>& overrides) const {
        return io::parse_scene_with(two_spheres, "spheres.toml", m_dir, overrides);
    }

    fs::path m_dir;
};

/// The spec compare builds, with images of the right sizes: layout_sheet needs nothing else.
/// Two --vary keys give two-line labels.
report::SheetSpec spec_of(int rows, int columns, int w, int h, bool bar = false,
                          const std::string& label = "") {
    report::SheetSpec spec;
    spec.rows = rows;
    spec.columns = columns;
    spec.cells.assign(static_cast<size_t>(rows * columns),
                      report::SheetCell{image::Image(w, h), label});
    if (bar) spec.color_bar = report::ColorBar{};
    return spec;
}

void expect_region_equals(const image::Image& sheet, const report::Rect& r,
                          const image::Image& render, const std::string& what) {
    ASSERT_EQ(r.width, render.width) << what;
    ASSERT_EQ(r.height, render.height) << what;
    int differing = 0;
    for (int y = 0; y < r.height; ++y) {
        for (int x = 0; x < r.width; ++x)
            differing += sheet.at(r.x + x, r.y + y) != render.at(x, y);
    }
    EXPECT_EQ(differing, 0) << what;
}

TEST_F(Compare, OneKeyIsOneRowOfExactRenders) {
    RunResult r = run("--vary shading=flat,gouraud,phong -o sheet.pfm");
    ASSERT_EQ(r.code, 0) << r.err;
    image::Image sheet = io::read_image(m_dir / "sheet.pfm");
    report::SheetLayout L = report::layout_sheet(spec_of(1, 3, 48, 36));
    ASSERT_EQ(sheet.width, L.width);
    ASSERT_EQ(sheet.height, L.height);
    raster::Rasterizer rasterizer;
    const char* values[] = {"flat", "gouraud", "phong"};
    for (size_t i = 0; i < 3; ++i) {
        image::Image single = rasterizer.render(variant({{"shading", values[i]}}));
        expect_region_equals(sheet, L.images[i], single, values[i]);
    }
}

TEST_F(Compare, TwoKeysAreRowsByColumns) {
    RunResult r =
        run("--vary material.red.shininess=3,30 --vary model=phong,blinn-phong,lambert "
            "--threads 2 -o sheet.pfm");
    ASSERT_EQ(r.code, 0) << r.err;
    image::Image sheet = io::read_image(m_dir / "sheet.pfm");
    report::SheetLayout L = report::layout_sheet(spec_of(2, 3, 48, 36, false, "a\nb"));
    ASSERT_EQ(sheet.width, L.width);
    ASSERT_EQ(sheet.height, L.height);
    raster::Rasterizer rasterizer;
    const char* shininess[] = {"3", "30"};
    const char* models[] = {"phong", "blinn-phong", "lambert"};
    for (size_t row = 0; row < 2; ++row) {
        for (size_t col = 0; col < 3; ++col) {
            image::Image single = rasterizer.render(
                variant({{"material.red.shininess", shininess[row]}, {"model", models[col]}}));
            expect_region_equals(sheet, L.images[row * 3 + col], single,
                                 std::string(shininess[row]) + " " + models[col]);
        }
    }
}

TEST_F(Compare, DiffAddsHeatMapsAndAColourBar) {
    RunResult r = run("--vary shininess=5,50 --diff -o sheet.pfm");
    ASSERT_EQ(r.code, 0) << r.err;
    image::Image sheet = io::read_image(m_dir / "sheet.pfm");
    report::SheetLayout L = report::layout_sheet(spec_of(2, 2, 48, 36, /*bar=*/true));
    ASSERT_EQ(sheet.width, L.width);
    ASSERT_EQ(sheet.height, L.height);
    raster::Rasterizer rasterizer;
    image::Image first = rasterizer.render(variant({{"shininess", "5"}}));
    image::Image second = rasterizer.render(variant({{"shininess", "50"}}));
    expect_region_equals(sheet, L.images[0], first, "first");
    expect_region_equals(sheet, L.images[1], second, "second");
    float scale = report::nice_ceiling(static_cast<float>(image::max_error(first, second)));
    expect_region_equals(sheet, L.images[3],
                         report::heat_map(second, first, scale, report::Transfer::Srgb),
                         "heat map");
    EXPECT_NE(r.err.find("largest difference"), std::string::npos) << r.err;
}

TEST_F(Compare, WritesAPngWithTheScenesEncoding) {
    RunResult r = run("--vary shading=flat,phong --width 32 --height 24 --aa 2 -o sheet.png");
    ASSERT_EQ(r.code, 0) << r.err;
    image::Image png = io::read_image(m_dir / "sheet.png");
    report::SheetLayout L = report::layout_sheet(spec_of(1, 2, 32, 24));
    EXPECT_EQ(png.width, L.width);
    EXPECT_EQ(png.height, L.height);
    // The margin holds the background's display value 0.14, stored as 36/255 after sRGB.
    EXPECT_NEAR(png.at(0, 0).x, 36.0f / 255.0f, 0.5f / 255.0f);
}

TEST_F(Compare, UnknownBareKeyIsAUsageErrorListingTheChoices) {
    RunResult r = run("--vary shinyness=3,10 -o sheet.png");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("unknown key \"shinyness\" (did you mean \"shininess\"?)"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("shading, model, global_ambient"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(m_dir / "sheet.png"));
}

TEST_F(Compare, MalformedVaryIsAUsageError) {
    EXPECT_EQ(run("--vary shading -o s.png").code, 2);
    EXPECT_EQ(run("--vary shading=flat, -o s.png").code, 2);
    EXPECT_EQ(run("--vary light[x].position=1 -o s.png").code, 2);
    EXPECT_EQ(run("-o s.png").code, 2);  // --vary is required
    EXPECT_EQ(run("--vary shading=flat --vary model=phong --vary width=8 -o s.png").code, 2);
}

TEST_F(Compare, BadValueIsReportedByTheSceneChecks) {
    RunResult r = run("--vary shininess=10,-1 -o sheet.png");
    EXPECT_EQ(r.code, 1);
    // Once per material that the bare key reached, with the line it made and a caret.
    EXPECT_NE(r.err.find("--vary: error: material.red.shininess: -1 is out of range; allowed >= 0\n"
                         "    material.red.shininess = -1\n"
                         "                             ^"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("material.blue.shininess: -1 is out of range"), std::string::npos);
    EXPECT_FALSE(fs::exists(m_dir / "sheet.png"));
}

TEST_F(Compare, MissingTableOrIndexIsAnInputError) {
    RunResult r = run("--vary material.green.shininess=3 -o s.png");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("\"material.green\" is not in the scene; it has: blue, red"),
              std::string::npos)
        << r.err;
    r = run("--vary light[2].diffuse=1 -o s.png");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("light[2] does not exist; the scene has 2 [[light]] tables"),
              std::string::npos)
        << r.err;
}

// ---- io::parse_scene_with ----------------------------------------------------------------

TEST(SceneOverrides, DottedPathsSetNestedKeys) {
    scene::Scene s = io::parse_scene_with(two_spheres, "s.toml", ".",
                                          {{"material.red.shininess", "7"},
                                           {"light[1].position", "[0, 1, 0, 0]"},
                                           {"render.shading", "flat"},  // a bare word: a string
                                           {"image.background", "[1, 0.5, 0.25]"},
                                           {"object[1].translate", "[0, 2, 0]"},
                                           {"camera.fov", "40.5"}});
    ASSERT_EQ(s.materials.size(), 3u);  // default, red, blue
    EXPECT_EQ(s.materials[1].name, "red");
    EXPECT_FLOAT_EQ(s.materials[1].shininess, 7.0f);
    EXPECT_FLOAT_EQ(s.materials[2].shininess, 20.0f);  // blue untouched
    EXPECT_EQ(s.lights[1].position, Vec4(0, 1, 0, 0));
    EXPECT_EQ(s.lights[0].position, Vec4(1, 1, 1, 0));
    EXPECT_EQ(s.render.shading, scene::ShadingMode::Flat);
    EXPECT_EQ(s.image.background, Color(1.0f, 0.5f, 0.25f));
    EXPECT_EQ(s.objects[1].translate, Vec3(0, 2, 0));
    EXPECT_FLOAT_EQ(s.camera.fov, 40.5f);
}

TEST(SceneOverrides, BareKeysApplyToEveryMaterial) {
    scene::Scene s = io::parse_scene_with(two_spheres, "s.toml", ".",
                                          {{"shininess", "42"}, {"specular", "[0.5, 0.5, 0.5]"}});
    for (size_t i = 1; i < s.materials.size(); ++i) {
        EXPECT_FLOAT_EQ(s.materials[i].shininess, 42.0f) << s.materials[i].name;
        EXPECT_EQ(s.materials[i].specular, Color(0.5f)) << s.materials[i].name;
    }
    // Without any [material], the default material is the one every object uses.
    scene::Scene d = io::parse_scene_with("[[object]]\nshape = \"sphere\"\n", "d.toml", ".",
                                          {{"shininess", "9"}});
    ASSERT_EQ(d.materials.size(), 1u);
    EXPECT_FLOAT_EQ(d.materials[0].shininess, 9.0f);
}

TEST(SceneOverrides, BareRenderAndImageKeysCreateMissingSections) {
    scene::Scene s =
        io::parse_scene_with("[[object]]\nshape = \"cube\"\n", "c.toml", ".",
                             {{"model", "blinn-phong"}, {"width", "20"}, {"local_viewer", "true"}});
    EXPECT_EQ(s.render.model, scene::IlluminationModel::BlinnPhong);
    EXPECT_TRUE(s.render.local_viewer);
    EXPECT_EQ(s.image.width, 20);
}

TEST(SceneOverrides, LaterOverridesWin) {
    scene::Scene s = io::parse_scene_with(two_spheres, "s.toml", ".",
                                          {{"shading", "flat"}, {"render.shading", "\"gouraud\""}});
    EXPECT_EQ(s.render.shading, scene::ShadingMode::Gouraud);
}

TEST(SceneOverrides, ErrorsNameTheOverride) {
    try {
        io::parse_scene_with(two_spheres, "s.toml", ".", {{"image.width", "0", "--vary"}});
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "--vary: error: image.width: 0 is out of range; allowed [1, 32768]\n"
                  "    image.width = 0\n"
                  "                  ^");
    }
    try {
        io::parse_scene_with(two_spheres, "s.toml", ".", {{"render.shadng", "flat"}});
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "override: error: unknown key \"shadng\" in render (did you mean \"shading\"?)\n"
                  "    render.shadng = flat\n"
                  "           ^");
    }
    EXPECT_THROW(io::parse_scene_with(two_spheres, "s.toml", ".", {{"fancy", "1"}}), InputError);
    EXPECT_THROW(io::parse_scene_with(two_spheres, "s.toml", ".", {{"width", "[1,"}}), InputError);
}

TEST(SceneOverrides, CheckOverrideKey) {
    EXPECT_EQ(io::check_override_key("shading"), "");
    EXPECT_EQ(io::check_override_key("light[0].position"), "");
    EXPECT_EQ(io::check_override_key("object[12].subdivide"), "");
    EXPECT_NE(io::check_override_key(""), "");
    EXPECT_NE(io::check_override_key("light[0]"), "");  // must end with a key
    EXPECT_NE(io::check_override_key("render..shading"), "");
    EXPECT_NE(io::check_override_key("light[a].position"), "");
    EXPECT_NE(io::check_override_key("nonsense"), "");
    EXPECT_NE(io::check_override_key("shadin").find("did you mean \"shading\""), std::string::npos);
}

}  // namespace
}  // namespace illum
