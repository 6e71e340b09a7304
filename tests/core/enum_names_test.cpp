// Every enum's name table (core/enum_names.h): names and values one-to-one, the spelling that
// scene files and flags use, and parsing, to_string and the lists derived from it agreeing.
#include "core/enum_names.h"

#include "core/sampler.h"
#include "image/tonemap.h"
#include "scene/camera.h"
#include "scene/light.h"
#include "scene/normals.h"
#include "scene/scene.h"
#include "scene/subdivision.h"
#include "scene/texture.h"
#include "shading/bsdf.h"
#include "trace/film.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace illum {
namespace {

template <NamedEnum E>
void check_table(std::string_view what) {
    SCOPED_TRACE(std::string(what));
    EnumTable<E> table = enum_table<E>();
    ASSERT_FALSE(table.empty());
    std::set<std::string_view> names;
    std::set<int> values;
    for (const EnumName<E>& entry : table) {
        EXPECT_TRUE(names.insert(entry.name).second) << "name twice: " << entry.name;
        EXPECT_TRUE(values.insert(static_cast<int>(entry.value)).second) << entry.name;
        // The scene-file spelling: lower case, digits, '-' and '_'.
        for (char c : entry.name) {
            EXPECT_TRUE((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_')
                << entry.name;
        }
        EXPECT_EQ(parse_enum<E>(entry.name), entry.value);
        EXPECT_EQ(enum_name(entry.value), entry.name);
        EXPECT_EQ(to_string(entry.value), entry.name);
        // Exact: "Phong" and "phong " are not names.
        EXPECT_EQ(parse_enum<E>(std::string(entry.name) + " "), std::nullopt);
        std::string upper(entry.name);
        upper[0] = static_cast<char>(upper[0] - 'a' + 'A');
        EXPECT_EQ(parse_enum<E>(upper), std::nullopt);
    }
    // Every enumerator has a name: the enums are 0, 1, ..., N - 1.
    for (int i = 0; i < static_cast<int>(table.size()); ++i) EXPECT_TRUE(values.count(i)) << i;
    EXPECT_EQ(enum_name(static_cast<E>(table.size())), "?");
    EXPECT_EQ(parse_enum<E>(""), std::nullopt);
    EXPECT_EQ(enum_names<E>().size(), table.size());
    std::string choices = enum_choices<E>();
    EXPECT_EQ(choices.find(table.front().name), 0u);
    EXPECT_EQ(choices.size(), [&] {
        size_t n = 0;
        for (const EnumName<E>& entry : table) n += entry.name.size() + 2;
        return n - 2;
    }());
}

TEST(EnumNames, EveryTableIsOneToOne) {
    check_table<Encoding>("Encoding");
    check_table<scene::ShadingMode>("ShadingMode");
    check_table<scene::IlluminationModel>("IlluminationModel");
    check_table<scene::FlatRule>("FlatRule");
    check_table<scene::ShapeKind>("ShapeKind");
    check_table<scene::LightKind>("LightKind");
    check_table<scene::Projection>("Projection");
    check_table<scene::NormalWeighting>("NormalWeighting");
    check_table<scene::SubdivisionScheme>("SubdivisionScheme");
    check_table<scene::TextureWrap>("TextureWrap");
    check_table<scene::TextureFilter>("TextureFilter");
    check_table<scene::ColorSpace>("ColorSpace");
    check_table<image::ToneMap>("ToneMap");
    check_table<trace::PixelFilter>("PixelFilter");
    check_table<shading::GlossyModel>("GlossyModel");
    check_table<SampleSequence>("SampleSequence");
}

TEST(EnumNames, TheDocumentedSpellings) {
    // docs/scene-format.md names these; a renamed entry would break every scene file using it.
    EXPECT_EQ(parse_enum<scene::IlluminationModel>("blinn-phong"),
              scene::IlluminationModel::BlinnPhong);
    EXPECT_EQ(parse_enum<scene::TextureWrap>("clamp"), scene::TextureWrap::ClampToEdge);
    EXPECT_EQ(parse_enum<scene::TextureFilter>("linear_mipmap_linear"),
              scene::TextureFilter::LinearMipmapLinear);
    EXPECT_EQ(enum_choices<scene::ShadingMode>(), "flat, gouraud, phong");
    EXPECT_EQ(enum_choices<scene::IlluminationModel>(" | "),
              "phong | blinn-phong | lambert | opengl");
}

}  // namespace
}  // namespace illum
