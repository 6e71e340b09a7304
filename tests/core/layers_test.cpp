// The layers of ../shared/ARCHITECTURE.md, enforced: a file of src/LAYER may include headers of
// the layers below it only (and the C++ and third-party headers it links). An upward include
// fails this test with the file, the line and the layer it may not use.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

namespace illum {
namespace {

namespace fs = std::filesystem;

TEST(Layers, NoLayerIncludesAHigherOne) {
    // Each layer and the layers it may include (itself included).
    const std::map<std::string, std::set<std::string>> allowed = {
        {"core", {"core"}},
        {"scene", {"core", "scene"}},
        {"shading", {"core", "scene", "shading"}},
        {"image", {"core", "image"}},
        {"io", {"core", "scene", "image", "io"}},
        {"raster", {"core", "scene", "shading", "image", "raster"}},
        {"trace", {"core", "scene", "shading", "image", "trace"}},
        {"render", {"core", "scene", "shading", "image", "raster", "trace", "render"}},
        {"report", {"core", "scene", "shading", "image", "raster", "trace", "report"}},
    };
    const fs::path src = fs::path(ILLUM_SOURCE_DIR) / "src";
    const std::regex include(R"(^\s*#\s*include\s*"([a-z_]+)/)");
    int files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(src)) {
        std::string ext = entry.path().extension().string();
        if (ext != ".h" && ext != ".cpp") continue;
        const std::string layer = fs::relative(entry.path(), src).begin()->string();
        auto rules = allowed.find(layer);
        ASSERT_NE(rules, allowed.end()) << "src/" << layer << " is not in the table of layers";
        ++files;
        std::ifstream in(entry.path());
        std::string line;
        for (int number = 1; std::getline(in, line); ++number) {
            std::smatch m;
            if (!std::regex_search(line, m, include)) continue;
            EXPECT_TRUE(rules->second.count(m[1].str()))
                << fs::relative(entry.path(), ILLUM_SOURCE_DIR).string() << ":" << number
                << ": the " << layer << " layer includes the " << m[1].str() << " layer: " << line;
        }
    }
    EXPECT_GT(files, 50);
}

}  // namespace
}  // namespace illum
