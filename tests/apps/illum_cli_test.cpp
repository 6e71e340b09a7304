// End-to-end tests of the `illum` command: they run the built binary (ILLUM_EXE) on small
// scene files written to a scratch folder and check exit codes, messages and outputs.
#include "mini_json.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace illum {
namespace {

namespace fs = std::filesystem;
using test::Json;
using test::JsonParser;

struct RunResult {
    int code = -1;
    std::string out;
    std::string err;
};

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_file(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

/// A scratch folder per test, emptied first.
class IllumCli : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "apps" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }

    fs::path dir() const { return m_dir; }

    fs::path scene(const std::string& name, const std::string& text) const {
        fs::path p = m_dir / name;
        write_file(p, text);
        return p;
    }

    /// Runs `illum args` in the scratch folder (so that relative outputs land there).
    RunResult run(const std::string& args) const {
        fs::path out = m_dir / "stdout.txt", err = m_dir / "stderr.txt";
        std::string cmd = "cd '" + m_dir.string() + "' && '" + std::string(ILLUM_EXE) + "' " +
                          args + " > '" + out.string() + "' 2> '" + err.string() + "'";
        int status = std::system(cmd.c_str());
        RunResult r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = read_file(out);
        r.err = read_file(err);
        return r;
    }

private:
    fs::path m_dir;
};

// A plane facing the camera and filling the view: every pixel sees the same point light
// geometry only at the centre, so the tests below use the centre pixel of an odd-sized image,
// whose ray hits the plane at the origin.
const std::string plane_scene = R"(# one plane facing the camera, one light
[camera]
eye = [0, 0, 5]
target = [0, 0, 0]
up = [0, 1, 0]
fov = 45

[image]
width = 33
height = 33
encoding = "raw"

[render]
shading = "phong"
model = "opengl"

[[light]]
position = [0, 0, 2, 1]
ambient = [0.2, 0.2, 0.2]
attenuation = [1, 0.5, 0.25]

[material.m]
ambient = [0.2, 0.2, 0.2]
diffuse = [0.5, 0.25, 0.125]
specular = [0.25, 0.25, 0.25]
emission = [0.1, 0, 0]
shininess = 10

[[object]]
name = "wall"
shape = "plane"
rotate = [90, 0, 0]
scale = [10, 1, 10]
material = "m"
)";

// The same plane, small: the corners of the image show the background.
const std::string small_plane_scene = R"([camera]
eye = [0, 0, 5]
[image]
width = 33
height = 33
background = [0.25, 0.5, 0.75]
[[object]]
shape = "plane"
rotate = [90, 0, 0]
)";

// spot_cutoff 120 is out of range (allowed [0, 90] or 180): an input error on line 4.
const std::string bad_scene = R"([camera]
eye = [0, 0, 5]
[[light]]
spot_cutoff = 120
)";

bool is_png(const std::string& bytes) { return bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

/// Width and height from a PNG's IHDR chunk (big-endian at bytes 16 and 20).
std::pair<int, int> png_size(const std::string& bytes) {
    auto be32 = [&](size_t at) {
        return (static_cast<unsigned char>(bytes[at]) << 24) |
               (static_cast<unsigned char>(bytes[at + 1]) << 16) |
               (static_cast<unsigned char>(bytes[at + 2]) << 8) |
               static_cast<unsigned char>(bytes[at + 3]);
    };
    return {be32(16), be32(20)};
}

// ---- render ------------------------------------------------------------------------------------

TEST_F(IllumCli, RenderWritesThePngAndASummary) {
    fs::path s = scene("wall.toml", plane_scene);
    RunResult r = run("render '" + s.string() + "' -o out.png");
    ASSERT_EQ(r.code, 0) << r.err;
    std::string png = read_file(dir() / "out.png");
    ASSERT_TRUE(is_png(png));
    EXPECT_EQ(png_size(png), std::make_pair(33, 33));
    // One line on stderr: size, triangles, time.
    EXPECT_NE(r.err.find("33x33"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("2 triangles"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(" s"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(IllumCli, RenderDefaultOutputIsSceneStemInCurrentDirectory) {
    fs::create_directories(dir() / "scenes");
    fs::path s = scene("scenes/wall.toml", plane_scene);
    RunResult r = run("render scenes/wall.toml");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(is_png(read_file(dir() / "wall.png")));
    EXPECT_FALSE(fs::exists(dir() / "scenes" / "wall.png"));
}

TEST_F(IllumCli, RenderFlagsOverrideTheScene) {
    fs::path s = scene("wall.toml", plane_scene);
    // The scene says phong shading, opengl model, raw encoding; names are case-insensitive.
    RunResult r =
        run("render wall.toml -o small.png --width 8 --height 4 --shading FLAT "
            "--model Lambert --aa 2 --threads 1 --encoding sRGB");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(png_size(read_file(dir() / "small.png")), std::make_pair(8, 4));
    EXPECT_NE(r.err.find("8x4"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("flat shading"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("lambert model"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("aa 2"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("srgb"), std::string::npos) << r.err;
    // explain takes the same overrides.
    RunResult e =
        run("explain wall.toml --pixel 7,3 --json --width 8 --height 4 --shading Gouraud "
            "--model BLINN-PHONG");
    ASSERT_EQ(e.code, 0) << e.err;
    Json j = JsonParser::parse(e.out);
    EXPECT_EQ(j["shading"].string(), "gouraud");
    EXPECT_EQ(j["model"].string(), "blinn-phong");
}

// The path tracer's settings are [render] keys, and the flags of the same names override them:
// a scene saying spp = 3, seed = 5, filter = tent renders exactly what the flags give on a scene
// without them, and a flag beats the key.
TEST_F(IllumCli, PathSettingsAreRenderKeysThatFlagsOverride) {
    const std::string keys = "[render]\nspp = 3\nseed = 5\nfilter = \"tent\"\n";
    std::string with_keys = plane_scene;
    size_t at = with_keys.find("[render]\n");
    ASSERT_NE(at, std::string::npos);
    with_keys.replace(at, std::string("[render]\n").size(), keys);
    scene("keys.toml", with_keys);
    scene("plain.toml", plane_scene);
    const std::string common = " --renderer path --width 8 --height 4 --threads 1";
    ASSERT_EQ(run("render keys.toml -o keys.pfm" + common).code, 0);
    RunResult flags = run("render plain.toml -o flags.pfm --spp 3 --seed 5 --filter tent" + common);
    ASSERT_EQ(flags.code, 0) << flags.err;
    EXPECT_EQ(read_file(dir() / "keys.pfm"), read_file(dir() / "flags.pfm"));
    ASSERT_EQ(run("render plain.toml -o other.pfm --spp 3 --seed 6 --filter tent" + common).code,
              0);
    EXPECT_NE(read_file(dir() / "other.pfm"), read_file(dir() / "flags.pfm"));  // the seed counts
    RunResult over = run("render keys.toml -o over.pfm --seed 6" + common);
    ASSERT_EQ(over.code, 0) << over.err;
    EXPECT_EQ(read_file(dir() / "over.pfm"), read_file(dir() / "other.pfm"));
    EXPECT_NE(over.err.find("3 spp"), std::string::npos) << over.err;
    EXPECT_NE(over.err.find("seed 6, filter tent"), std::string::npos) << over.err;
}

TEST_F(IllumCli, RenderPfm) {
    scene("wall.toml", plane_scene);
    RunResult r = run("render wall.toml -o out.pfm");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(read_file(dir() / "out.pfm").substr(0, 3), "PF\n");
}

// ---- errors ------------------------------------------------------------------------------------

TEST_F(IllumCli, BadSceneExitsOneWithThePositionOnStderr) {
    fs::path s = scene("bad.toml", bad_scene);
    RunResult r = run("render bad.toml -o out.png");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("bad.toml:4:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("spot_cutoff"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir() / "out.png"));
    // explain reads the scene the same way.
    RunResult e = run("explain bad.toml --pixel 0,0");
    EXPECT_EQ(e.code, 1);
    EXPECT_NE(e.err.find("bad.toml:4:"), std::string::npos) << e.err;
}

TEST_F(IllumCli, MissingSceneFileExitsOne) {
    RunResult r = run("render nowhere.toml");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("nowhere.toml"), std::string::npos) << r.err;
}

TEST_F(IllumCli, FailedRenderDoesNotClobberAnExistingOutput) {
    write_file(dir() / "out.png", "precious");
    scene("bad.toml", bad_scene);
    EXPECT_EQ(run("render bad.toml -o out.png").code, 1);
    EXPECT_EQ(read_file(dir() / "out.png"), "precious");
    // A write that fails (unknown extension) leaves the file alone too.
    write_file(dir() / "out.xyz", "precious");
    scene("wall.toml", plane_scene);
    RunResult r = run("render wall.toml -o out.xyz");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("out.xyz"), std::string::npos) << r.err;
    EXPECT_EQ(read_file(dir() / "out.xyz"), "precious");
}

TEST_F(IllumCli, MissingOutputFoldersAreCreated) {
    scene("wall.toml", plane_scene);
    RunResult r = run("render wall.toml -o new/sub/folder/out.png");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::is_regular_file(dir() / "new/sub/folder/out.png"));
}

TEST_F(IllumCli, UnwritableOutputExitsOne) {
    // A folder that cannot be made (a regular file is in its way; permissions do not stop root).
    scene("wall.toml", plane_scene);
    scene("blocker", "not a folder");
    RunResult r = run("render wall.toml -o blocker/out.png");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("blocker/out.png"), std::string::npos) << r.err;
}

TEST_F(IllumCli, UsageErrorsExitTwo) {
    scene("wall.toml", plane_scene);
    for (const char* args : {
             "",                         // no subcommand
             "paint wall.toml",          // unknown subcommand
             "render",                   // no scene
             "render wall.toml --aa 0",  // aa in [1, 16]
             "render wall.toml --aa 17",
             "render wall.toml --width 0",  // width, height >= 1
             "render wall.toml --height -3",
             "render wall.toml --threads -1",     // threads >= 0
             "render wall.toml --shading shiny",  // not flat, gouraud, phong
             "render wall.toml --model cook",     // not a model
             "render wall.toml --encoding gamma",
             "render wall.toml --bogus",
             "explain wall.toml",            // --pixel is required
             "explain wall.toml --pixel 3",  // not X,Y
             "explain wall.toml --pixel 3,y",
             "explain wall.toml --pixel -1,0",
             "explain wall.toml --pixel 33,0",  // outside the 33x33 image
             "explain wall.toml --pixel 0,33",
             "explain wall.toml --pixel 10,10 --width 10",  // outside after the override
         }) {
        RunResult r = run(args);
        EXPECT_EQ(r.code, 2) << "illum " << args << "\n" << r.err;
        EXPECT_FALSE(r.err.empty()) << "illum " << args;
    }
}

TEST_F(IllumCli, PixelOutsideTheImageNamesTheSize) {
    scene("wall.toml", plane_scene);
    RunResult r = run("explain wall.toml --pixel 40,2");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("33x33"), std::string::npos) << r.err;
}

TEST_F(IllumCli, HelpOnEveryCommand) {
    for (const char* args : {"--help", "render --help", "explain --help", "render -h"}) {
        RunResult r = run(args);
        EXPECT_EQ(r.code, 0) << args;
        EXPECT_NE(r.out.find("Usage"), std::string::npos) << args << "\n" << r.out;
    }
    EXPECT_NE(run("render --help").out.find("--aa"), std::string::npos);
    EXPECT_NE(run("explain --help").out.find("--pixel"), std::string::npos);
    EXPECT_NE(run("explain --help").out.find("--json"), std::string::npos);
}

// ---- explain -----------------------------------------------------------------------------------

TEST_F(IllumCli, ExplainJsonMatchesHandComputedValues) {
    // Centre pixel (16, 16) of the 33x33 image: the ray hits the plane at the origin, n = z.
    // The point light at (0, 0, 2): l = z, d = 2, att = 1 / (1 + 0.5*2 + 0.25*4) = 1/3.
    // Infinite viewer: v = z, so h = z and n.h = 1. spot = 1 (no spot).
    //   emission       = (0.1, 0, 0)
    //   global ambient = 0.2 * 0.2                       = 0.04
    //   ambient        = 1/3 * La ka = 1/3 * 0.2 * 0.2   = 0.013333
    //   diffuse        = 1/3 * Ld kd * 1                 = (0.166667, 0.083333, 0.041667)
    //   specular       = 1/3 * Ls ks * 1^10 = 1/3 * 0.25 = 0.083333
    //   total = (0.1 + 0.04 + 0.013333 + 0.166667 + 0.083333,
    //            0.04 + 0.013333 + 0.083333 + 0.083333,
    //            0.04 + 0.013333 + 0.041667 + 0.083333)
    //         = (0.403333, 0.22, 0.178333)   (all below 1: the opengl clamp changes nothing)
    scene("wall.toml", plane_scene);
    RunResult r = run("explain wall.toml --pixel 16,16 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    Json j = JsonParser::parse(r.out);
    ASSERT_TRUE(j.is_object());
    for (const char* key : {"pixel", "hit", "object", "triangle", "position", "normal", "view",
                            "lights", "emission", "global_ambient", "total"}) {
        EXPECT_TRUE(j.has(key)) << key;
    }
    EXPECT_EQ(j["pixel"][0].number(), 16);
    EXPECT_EQ(j["pixel"][1].number(), 16);
    EXPECT_TRUE(j["hit"].boolean());
    EXPECT_EQ(j["object"]["name"].string(), "wall");
    EXPECT_EQ(j["object"]["index"].number(), 0);
    EXPECT_TRUE(j["triangle"].is_number());
    constexpr double eps = 1e-4;
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(j["position"][i].number(), 0.0, eps);
        EXPECT_NEAR(j["normal"][i].number(), i == 2 ? 1.0 : 0.0, eps);
        EXPECT_NEAR(j["view"][i].number(), i == 2 ? 1.0 : 0.0, eps);
    }
    ASSERT_EQ(j["lights"].size(), 1u);
    const Json& l = j["lights"][0];
    for (const char* key :
         {"l", "h", "n_dot_l", "attenuation", "spot", "ambient", "diffuse", "specular"}) {
        EXPECT_TRUE(l.has(key)) << key;
    }
    EXPECT_FALSE(l.has("r"));  // opengl uses h, not r
    EXPECT_NEAR(l["l"][2].number(), 1.0, eps);
    EXPECT_NEAR(l["h"][2].number(), 1.0, eps);
    EXPECT_NEAR(l["n_dot_l"].number(), 1.0, eps);
    EXPECT_NEAR(l["attenuation"].number(), 1.0 / 3.0, eps);
    EXPECT_NEAR(l["spot"].number(), 1.0, eps);
    const double diffuse[3] = {0.166667, 0.083333, 0.041667};
    const double total[3] = {0.403333, 0.22, 0.178333};
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(l["ambient"][i].number(), 0.013333, eps);
        EXPECT_NEAR(l["diffuse"][i].number(), diffuse[i], eps);
        EXPECT_NEAR(l["specular"][i].number(), 0.083333, eps);
        EXPECT_NEAR(j["emission"][i].number(), i == 0 ? 0.1 : 0.0, eps);
        EXPECT_NEAR(j["global_ambient"][i].number(), 0.04, eps);
        EXPECT_NEAR(j["total"][i].number(), total[i], eps);
    }
}

TEST_F(IllumCli, ExplainJsonForEveryShadingModeAndModel) {
    // Flat, gouraud and phong all give the same colour on this plane at the centre, because
    // the plane's normal is constant; phong uses r rather than h. The flags override the file.
    scene("wall.toml", plane_scene);
    for (const char* shading : {"flat", "gouraud", "phong"}) {
        RunResult r = run(std::string("explain wall.toml --pixel 16,16 --json --shading ") +
                          shading + " --model phong");
        ASSERT_EQ(r.code, 0) << r.err;
        Json j = JsonParser::parse(r.out);
        EXPECT_EQ(j["shading"].string(), shading);
        EXPECT_EQ(j["model"].string(), "phong");
        EXPECT_TRUE(j["lights"][0].has("r"));
        EXPECT_FALSE(j["lights"][0].has("h"));
        EXPECT_EQ(j["evaluations"].size(), std::string(shading) == "gouraud" ? 3u : 1u);
        // Phong at the centre: r = 2(n.l)n - l = z = v, r.v = 1: the same total as above.
        // Flat evaluates at the centroid and gouraud at the vertices, where the point light
        // is farther away; only phong shading sees the centre itself.
        if (std::string(shading) == "phong") {
            EXPECT_NEAR(j["total"][0].number(), 0.403333, 1e-4);
        }
    }
}

TEST_F(IllumCli, ExplainBackgroundPixel) {
    scene("small.toml", small_plane_scene);
    RunResult r = run("explain small.toml --pixel 0,0 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    Json j = JsonParser::parse(r.out);
    EXPECT_FALSE(j["hit"].boolean());
    EXPECT_NEAR(j["total"][2].number(), 0.75, 1e-6);
    RunResult text = run("explain small.toml --pixel 0,0");
    ASSERT_EQ(text.code, 0) << text.err;
    EXPECT_NE(text.out.find("background"), std::string::npos) << text.out;
    // The centre is covered.
    EXPECT_TRUE(
        JsonParser::parse(run("explain small.toml --pixel 16,16 --json").out)["hit"].boolean());
}

TEST_F(IllumCli, ExplainTextShowsTheEquationFilledIn) {
    scene("wall.toml", plane_scene);
    RunResult r = run("explain wall.toml --pixel 16,16");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* part :
         {"wall", "light 0", "n·l", "n·h", "att", "spot", "ambient", "diffuse", "specular",
          "emission", "global ambient", "final colour", "0.4033", "1/(1 + 0.5·2 + 0.25·4)"}) {
        EXPECT_NE(r.out.find(part), std::string::npos) << part << "\n" << r.out;
    }
}

}  // namespace
}  // namespace illum
