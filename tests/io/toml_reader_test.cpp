// The typed TOML reader (io/toml_reader.h): a table's allowed keys are the keys its reader
// asked for, and the scene format's vocabulary is what the scene parser's tables ask for.
#include "io/toml_reader.h"

#include "io/scene_toml.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace illum::io {
namespace {

std::vector<Diagnostic> errors_of(TomlReader& reader) {
    try {
        reader.finish(nullptr);
    } catch (const InputError& e) {
        return e.diagnostics();
    }
    return {};
}

TEST(TomlReader, KeysNotAskedForAreUnknownWithAHintFromTheAskedOnes) {
    const std::string text = "radius = 2\nraidus = 3\nother = 1\n";
    toml::table root = toml::parse(text, std::string_view("t.toml"));
    TomlReader reader(text, "t.toml");
    float radius = 1.0f;
    int stacks = 16;
    {
        TomlReader::Table t(reader, root, "object[0]", "object");
        EXPECT_TRUE(reader.read_float(t, "radius", radius, Range::above(0.0)));
        EXPECT_TRUE(reader.read_int(t, "stacks", stacks, 2, 10));  // absent: no error
    }
    EXPECT_EQ(radius, 2.0f);
    EXPECT_EQ(stacks, 16);
    std::vector<Diagnostic> errors = errors_of(reader);
    ASSERT_EQ(errors.size(), 2u);
    EXPECT_EQ(errors[0].loc.line, 2);
    EXPECT_EQ(errors[0].message, "unknown key \"raidus\" in object[0] (did you mean \"radius\"?)");
    EXPECT_EQ(errors[1].loc.line, 3);
    EXPECT_EQ(errors[1].message,
              "unknown key \"other\" in object[0]; expected one of: radius, stacks");
    EXPECT_EQ(errors[1].source_line, "other = 1");
}

TEST(TomlReader, FinishReportsOnceAndRecordsTheKeysOfEachKind) {
    const std::string text = "a = 1\nb = true\n";
    toml::table root = toml::parse(text, std::string_view("t.toml"));
    TomlReader reader(text, "t.toml");
    KeyLog log;
    reader.record_keys(&log);
    bool b = false;
    int a = 0;
    {
        TomlReader::Table t(reader, root, "x", "x");
        EXPECT_TRUE(reader.read_bool(t, "b", b));
        EXPECT_TRUE(reader.read_int(t, "a", a, 0, 5));
        t.finish();
        t.finish();
    }
    EXPECT_TRUE(b);
    EXPECT_EQ(a, 1);
    EXPECT_TRUE(errors_of(reader).empty());
    ASSERT_EQ(log.size(), 1u);
    EXPECT_EQ(log[0].first, "x");
    EXPECT_EQ(log[0].second, (std::vector<std::string>{"b", "a"}));
}

TEST(TomlReader, WrongValuesNameTheKeyAndTheRange) {
    const std::string text = "n = 7\ns = 3\n";
    toml::table root = toml::parse(text, std::string_view("t.toml"));
    TomlReader reader(text, "t.toml");
    int n = 1;
    std::string s = "kept";
    {
        TomlReader::Table t(reader, root, "render", "render");
        EXPECT_FALSE(reader.read_int(t, "n", n, 1, 4));
        EXPECT_FALSE(reader.read_string(t, "s", s));
    }
    EXPECT_EQ(n, 1);
    EXPECT_EQ(s, "kept");
    std::vector<Diagnostic> errors = errors_of(reader);
    ASSERT_EQ(errors.size(), 2u);
    EXPECT_EQ(errors[0].message, "render.n: 7 is out of range; allowed [1, 4]");
    EXPECT_EQ(errors[1].message, "render.s: expected a string, got an integer");
}

TEST(SceneVocabulary, EveryKindOfTableWithTheKeysItsParserReads) {
    const TableKeys& vocabulary = scene_vocabulary();
    std::vector<std::string> kinds;
    for (const auto& [kind, keys] : vocabulary) kinds.push_back(kind);
    EXPECT_EQ(kinds,
              (std::vector<std::string>{"", "camera", "image", "render", "light", "material.back",
                                        "material.pbr", "material.texture", "material", "object"}));
    auto keys = [&](const std::string& kind) {
        for (const auto& [k, list] : vocabulary)
            if (k == kind) return list;
        return std::vector<std::string>{};
    };
    EXPECT_EQ(keys(""), (std::vector<std::string>{"camera", "image", "render", "light", "material",
                                                  "object"}));
    EXPECT_EQ(keys("image"),
              (std::vector<std::string>{"width", "height", "background", "encoding"}));
    EXPECT_EQ(keys("material.pbr"),
              (std::vector<std::string>{"base_color", "metallic", "roughness"}));
    // [material.NAME.back] reads the colours of OpenGL's equation, nothing else.
    EXPECT_EQ(keys("material.back"), (std::vector<std::string>{"ambient", "diffuse", "specular",
                                                               "emission", "shininess"}));
    // Every key of every table is one a scene file may set: read without an unknown-key error.
    for (const auto& [kind, list] : vocabulary) {
        for (const std::string& key : list) {
            std::vector<std::string> all = scene_format_keys();
            if (!kind.empty()) {
                EXPECT_NE(std::find(all.begin(), all.end(), kind + "." + key), all.end()) << key;
            }
        }
    }
    // A bare override key is one of the keys that the [render], [material], [image] and
    // [camera] parsers read.
    EXPECT_EQ(check_override_key("exposure"), "");
    EXPECT_EQ(check_override_key("shininess"), "");
    EXPECT_EQ(check_override_key("background"), "");
    EXPECT_NE(check_override_key("spot_cutoff"), "");  // a light's: needs light[N].
}

}  // namespace
}  // namespace illum::io
