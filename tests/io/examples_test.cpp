// Every example scene in examples/ loads without errors or warnings and renders something:
// the examples are what users copy, so they must stay valid as the format grows.
#include "io/scene_toml.h"
#include "raster/rasterizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace illum {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> example_scenes() {
    std::vector<std::string> out;
    for (const auto& entry :
         fs::recursive_directory_iterator(fs::path(ILLUM_SOURCE_DIR) / "examples")) {
        if (entry.is_regular_file() && entry.path().extension() == ".toml") {
            out.push_back(fs::relative(entry.path(), ILLUM_SOURCE_DIR).string());
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

class Example : public ::testing::TestWithParam<std::string> {};

TEST_P(Example, LoadsCleanlyAndRenders) {
    fs::path path = fs::path(ILLUM_SOURCE_DIR) / GetParam();
    std::vector<Diagnostic> warnings;
    scene::Scene s;
    try {
        s = io::load_scene(path, &warnings);
    } catch (const InputError& e) {
        std::string all;
        for (const Diagnostic& d : e.diagnostics()) all += d.to_string() + "\n";
        // Examples that read an installed package's file (the bunny, the duck) need it.
        if (all.find("/usr/share/") != std::string::npos) GTEST_SKIP() << all;
        FAIL() << all;
    }
    for (const Diagnostic& w : warnings) ADD_FAILURE() << w.to_string();
    s.image.width = 80;
    s.image.height = 60;
    image::Image img = raster::render(s);
    long shown = std::count_if(img.pixels.begin(), img.pixels.end(),
                               [&](const Color& c) { return c != s.image.background; });
    // Scenes for the ray tracers may be lit by emitters only, which the rasterizer draws
    // unlit: something shows all the same.
    EXPECT_GT(shown, 0) << "the scene should show something";
}

INSTANTIATE_TEST_SUITE_P(Examples, Example, ::testing::ValuesIn(example_scenes()),
                         [](const auto& info) {
                             std::string name = info.param;
                             for (char& c : name) {
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             }
                             return name;
                         });

}  // namespace
}  // namespace illum
