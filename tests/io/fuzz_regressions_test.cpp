// Every input the fuzzers (fuzz/, docs/fuzzing.md) found crashing, hanging or exhausting memory
// in illum's own readers, kept in tests/data/fuzz-regressions/ and named after the fuzzer that
// found it: each must now load or end in an IoError that names the file. The assimp-open/
// folder holds crashes inside assimp itself (tests/io/assimp_testmodels_test.cpp).
#include "core/error.h"
#include "io/image_io.h"
#include "io/mesh_import.h"
#include "io/scene_toml.h"
#include "io/texture_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using namespace illum;

namespace {

/// Reads `file` with the reader of the fuzzer its name starts with.
void read_as_found(const fs::path& file) {
    std::string name = file.filename().string();
    auto starts = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
    if (starts("texture-")) {
        io::load_texture(file, scene::ColorSpace::Srgb);
    } else if (starts("image-")) {
        io::read_image(file);
    } else if (starts("obj-") || starts("ply-")) {
        io::import_mesh(file);
    } else if (starts("scene_toml-")) {
        io::load_scene(file);
    } else {
        FAIL() << "no reader for " << name << " (name it after its fuzzer)";
    }
}

TEST(FuzzRegressions, EveryFoundInputLoadsOrGivesAnError) {
    fs::path dir = fs::path(ILLUM_SOURCE_DIR) / "tests/data/fuzz-regressions";
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        ++files;
        SCOPED_TRACE(e.path().string());
        try {
            read_as_found(e.path());
        } catch (const IoError& err) {
            EXPECT_NE(std::string(err.what()).find(e.path().string()), std::string::npos)
                << err.what();
        } catch (const InputError&) {
        }
    }
    EXPECT_GE(files, 3);
}

}  // namespace
