#include "io/texture_io.h"

#include "core/error.h"
#include "support/test_png.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdlib.h>
#include <string>
#include <vector>

namespace illum::io {
namespace {

namespace fs = std::filesystem;
using scene::ColorSpace;
using scene::Texture;
using test::Bytes;
using test::make_png;

Bytes concat(const std::string& header, const Bytes& data) {
    Bytes out(header.begin(), header.end());
    out.insert(out.end(), data.begin(), data.end());
    return out;
}

void expect_color_near(const Color& got, const Color& want, float tol, const std::string& what) {
    EXPECT_NEAR(got.x, want.x, tol) << what;
    EXPECT_NEAR(got.y, want.y, tol) << what;
    EXPECT_NEAR(got.z, want.z, tol) << what;
}

// A fresh, empty folder per test, removed afterwards.
class TextureIo : public ::testing::Test {
protected:
    void SetUp() override {
        std::string tmpl = (fs::temp_directory_path() / "illum-texture-io-XXXXXX").string();
        ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
        m_dir = tmpl;
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(m_dir, ec);
    }
    fs::path write(const std::string& name, const Bytes& bytes) {
        fs::path path = m_dir / name;
        std::ofstream out(path, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
        return path;
    }
    // The IoError message of `f`, or "" when it does not throw one.
    template <typename F>
    static std::string error_of(F f) {
        try {
            f();
        } catch (const IoError& e) {
            return e.what();
        }
        return "";
    }

    fs::path m_dir;
};

TEST_F(TextureIo, PngRowsAreFlippedSoThatRowZeroIsTheBottom) {
    // 2x2 RGB, top row: red, green; bottom row: blue, white.
    Bytes png = make_png(2, 2, 8, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255});
    Texture tex = load_texture(write("flip.png", png), ColorSpace::Linear);
    ASSERT_EQ(tex.width(), 2);
    ASSERT_EQ(tex.height(), 2);
    ASSERT_EQ(tex.levels.size(), 2u);
    const scene::TextureLevel& l = tex.levels[0];
    EXPECT_EQ(l.at(0, 0), Color(0, 0, 1));  // bottom-left: blue
    EXPECT_EQ(l.at(1, 0), Color(1, 1, 1));
    EXPECT_EQ(l.at(0, 1), Color(1, 0, 0));  // top-left: red
    EXPECT_EQ(l.at(1, 1), Color(0, 1, 0));
    EXPECT_EQ(tex.name, (m_dir / "flip.png").string());
    // The mip chain is built: level 1 is the mean, (2, 2, 2) / 4.
    expect_color_near(tex.levels[1].texels[0], Color(0.5f), 1e-6f, "level 1");
}

TEST_F(TextureIo, EightBitValuesAreSrgbDecodedOrDividedBy255) {
    // Grey 128 and 64, one texel each.
    fs::path path = write("grey.png", make_png(2, 1, 8, 0, {128, 64}));
    Texture lin = load_texture(path, ColorSpace::Linear);
    // 128 / 255 = 0.501961, 64 / 255 = 0.250980.
    expect_color_near(lin.levels[0].at(0, 0), Color(0.501961f), 1e-6f, "linear 128");
    expect_color_near(lin.levels[0].at(1, 0), Color(0.250980f), 1e-6f, "linear 64");
    Texture srgb = load_texture(path, ColorSpace::Srgb);
    // ((0.501961 + 0.055) / 1.055)^2.4 = 0.527925^2.4 = 0.215861;
    // ((0.250980 + 0.055) / 1.055)^2.4 = 0.290029^2.4 = 0.051269.
    expect_color_near(srgb.levels[0].at(0, 0), Color(0.215861f), 1e-5f, "srgb 128");
    expect_color_near(srgb.levels[0].at(1, 0), Color(0.051269f), 1e-5f, "srgb 64");
    // 0 and 255 are exact both ways.
    fs::path ends = write("ends.png", make_png(2, 1, 8, 0, {0, 255}));
    for (ColorSpace cs : {ColorSpace::Linear, ColorSpace::Srgb}) {
        Texture t = load_texture(ends, cs);
        EXPECT_EQ(t.levels[0].at(0, 0), Color(0));
        EXPECT_NEAR(t.levels[0].at(1, 0).x, 1.0f, 1e-6f);
    }
}

TEST_F(TextureIo, GreyAlphaExpandsToRgbAndDropsAlpha) {
    // Grey + alpha: (200, 0) and (10, 255).
    Texture tex =
        load_texture(write("ga.png", make_png(2, 1, 8, 4, {200, 0, 10, 255})), ColorSpace::Linear);
    // 200 / 255 = 0.784314, 10 / 255 = 0.039216.
    expect_color_near(tex.levels[0].at(0, 0), Color(0.784314f), 1e-6f, "grey 200");
    expect_color_near(tex.levels[0].at(1, 0), Color(0.039216f), 1e-6f, "grey 10");
    // RGBA: alpha dropped.
    Texture rgba =
        load_texture(write("rgba.png", make_png(1, 1, 8, 6, {255, 0, 255, 7})), ColorSpace::Linear);
    EXPECT_EQ(rgba.levels[0].at(0, 0), Color(1, 0, 1));
}

TEST_F(TextureIo, SixteenBitPngKeepsItsPrecision) {
    // 16-bit grey, big-endian: 32768, 1, 65535, 0 in a 4x1 row.
    Bytes png = make_png(4, 1, 16, 0, {0x80, 0x00, 0x00, 0x01, 0xff, 0xff, 0x00, 0x00});
    fs::path path = write("deep.png", png);
    Texture lin = load_texture(path, ColorSpace::Linear);
    // 32768 / 65535 = 0.5000076; 1 / 65535 = 1.5259e-5 (below 8 bits' 1/255 = 0.0039).
    EXPECT_NEAR(lin.levels[0].at(0, 0).x, 0.5000076f, 1e-7f);
    EXPECT_NEAR(lin.levels[0].at(1, 0).x, 1.5259e-5f, 1e-9f);
    EXPECT_EQ(lin.levels[0].at(2, 0), Color(1));
    EXPECT_EQ(lin.levels[0].at(3, 0), Color(0));
    Texture srgb = load_texture(path, ColorSpace::Srgb);
    // ((0.5000076 + 0.055) / 1.055)^2.4 = 0.214048; 1.5259e-5 / 12.92 = 1.1810e-6.
    EXPECT_NEAR(srgb.levels[0].at(0, 0).x, 0.214048f, 1e-5f);
    EXPECT_NEAR(srgb.levels[0].at(1, 0).x, 1.1810e-6f, 1e-9f);
    EXPECT_NEAR(srgb.levels[0].at(2, 0).x, 1.0f, 1e-6f);
    // 16-bit RGB.
    Texture rgb = load_texture(
        write("rgb16.png", make_png(1, 1, 16, 2, {0xff, 0xff, 0x00, 0x00, 0x80, 0x00})),
        ColorSpace::Linear);
    expect_color_near(rgb.levels[0].at(0, 0), Color(1, 0, 0.5000076f), 1e-7f, "rgb16");
}

TEST_F(TextureIo, SixteenBitGreyPgmAndGreyAlphaPng) {
    // stb_image 2.27 converts a 16-bit PNM to 3 channels with its 8-bit routine (half the
    // buffer: a heap overflow, found by fuzz_texture); illum expands the channels itself.
    // 16-bit binary PGM, big-endian, 3x1: 65535, 32768, 0.
    Texture pgm = load_texture(
        write("deep.pgm", concat("P5\n3 1\n65535\n", {0xff, 0xff, 0x80, 0x00, 0x00, 0x00})),
        ColorSpace::Linear);
    EXPECT_EQ(pgm.levels[0].at(0, 0), Color(1));
    expect_color_near(pgm.levels[0].at(1, 0), Color(0.5000076f), 1e-7f, "pgm16 32768");
    EXPECT_EQ(pgm.levels[0].at(2, 0), Color(0));
    // 16-bit grey + alpha and RGBA PNGs: alpha dropped.
    Texture ga = load_texture(write("ga16.png", make_png(1, 1, 16, 4, {0x80, 0x00, 0x12, 0x34})),
                              ColorSpace::Linear);
    expect_color_near(ga.levels[0].at(0, 0), Color(0.5000076f), 1e-7f, "ga16");
    Texture rgba =
        load_texture(write("rgba16.png",
                           make_png(1, 1, 16, 6, {0x00, 0x00, 0xff, 0xff, 0x80, 0x00, 0x12, 0x34})),
                     ColorSpace::Linear);
    expect_color_near(rgba.levels[0].at(0, 0), Color(0, 1, 0.5000076f), 1e-7f, "rgba16");
    // The fuzzer's input (3x2, 12 of the 12 bytes): decodes without reading past the buffer.
    Texture found = load_texture(
        fs::path(ILLUM_SOURCE_DIR) / "tests/data/fuzz-regressions/texture-pgm16-grey.pgm",
        ColorSpace::Srgb);
    EXPECT_EQ(found.levels[0].width, 3);
}

TEST_F(TextureIo, TruncatedTgaIsRefusedBeforeDecoding) {
    // A run-length coded TGA header claiming 4112x4112 followed by one packet: stb_image would
    // decode it (the missing pixels as zeros) into 200 MB of texels; found by fuzz_texture.
    Bytes tga = {0, 0, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x10, 0x10, 0x10, 0x10, 24, 0, 0x83, 1, 2, 3};
    std::string msg = error_of([&] { load_texture(write("big.tga", tga), ColorSpace::Srgb); });
    EXPECT_NE(msg.find("truncated: the 4112x4112 TGA image needs at least"), std::string::npos)
        << msg;
}

TEST_F(TextureIo, RunLengthHdrIsCheckedBeforeDecoding) {
    // Width 8 is run-length coded: per channel, runs (count + 128, value) or literals.
    std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 8\n";
    Bytes good = concat(header, {2, 2, 0, 8, 136, 128, 136, 64, 136, 32, 136, 129});
    Texture t = load_texture(write("good.hdr", good), ColorSpace::Linear);
    // RGBE (128, 64, 32, 129): mantissa / 256 * 2^(129 - 128) = (1, 0.5, 0.25).
    expect_color_near(t.levels[0].at(7, 0), Color(1, 0.5f, 0.25f), 1e-6f, "rle hdr");
    // A zero-length literal packet: stb_image 2.27 loops on it for minutes (found by
    // fuzz_texture; tests/data/fuzz-regressions/texture-hdr-empty-packet.hdr).
    Bytes empty = concat(header, {2, 2, 0, 8, 136, 128, 136, 64, 0, 8, 136, 128});
    std::string msg = error_of([&] { load_texture(write("empty.hdr", empty), ColorSpace::Srgb); });
    EXPECT_NE(msg.find("an empty run-length packet"), std::string::npos) << msg;
    // Pixel data that ends early (stb_image would fill it with zeros).
    Bytes cut = concat(header, {2, 2, 0, 8, 136, 128, 136, 64});
    msg = error_of([&] { load_texture(write("cut.hdr", cut), ColorSpace::Srgb); });
    EXPECT_NE(msg.find("truncated: the 8x1 Radiance HDR image"), std::string::npos) << msg;
}

TEST_F(TextureIo, PpmPgmAndTga) {
    // Binary PPM, top row first: red; green.
    Texture ppm = load_texture(write("a.ppm", concat("P6\n1 2\n255\n", {255, 0, 0, 0, 255, 0})),
                               ColorSpace::Linear);
    EXPECT_EQ(ppm.levels[0].at(0, 0), Color(0, 1, 0));
    EXPECT_EQ(ppm.levels[0].at(0, 1), Color(1, 0, 0));
    // Binary PGM: 51 / 255 = 0.2.
    Texture pgm = load_texture(write("a.pgm", concat("P5\n1 1\n255\n", {51})), ColorSpace::Linear);
    expect_color_near(pgm.levels[0].at(0, 0), Color(0.2f), 1e-6f, "pgm");
    // Uncompressed 24-bit TGA, stored bottom row first (descriptor 0), BGR: bottom blue, top red.
    Bytes tga = {0, 0, 2,  0, 0, 0,  0, 0,   0, 0, 0,
                 0, 1, 0,  2, 0, 24, 0, 255, 0, 0,  // bottom row, BGR = blue
                 0, 0, 255};                        // top row, red
    Texture t = load_texture(write("a.tga", tga), ColorSpace::Linear);
    EXPECT_EQ(t.levels[0].at(0, 0), Color(0, 0, 1));
    EXPECT_EQ(t.levels[0].at(0, 1), Color(1, 0, 0));
}

TEST_F(TextureIo, RadianceHdrIsLinearAndUnclamped) {
    // Flat (not run-length encoded) RGBE texels: value = mantissa * 2^(exponent - 136).
    // Exponent 130: 128 -> 2, 192 -> 3, 64 -> 1. Exponent 129: 128 -> 1, 64 -> 0.5.
    std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 1\n";
    Bytes hdr = concat(header, {128, 192, 64, 130,  // top: (2, 3, 1)
                                64, 128, 0, 129});  // bottom: (0.5, 1, 0)
    fs::path path = write("a.hdr", hdr);
    for (ColorSpace cs : {ColorSpace::Linear, ColorSpace::Srgb}) {  // cs is ignored
        Texture tex = load_texture(path, cs);
        ASSERT_EQ(tex.height(), 2);
        expect_color_near(tex.levels[0].at(0, 0), Color(0.5f, 1.0f, 0.0f), 1e-6f, "bottom");
        expect_color_near(tex.levels[0].at(0, 1), Color(2.0f, 3.0f, 1.0f), 1e-6f, "top");
        // Level 1 (1x1) is the mean: (1.25, 2, 0.5).
        expect_color_near(tex.levels[1].at(0, 0), Color(1.25f, 2.0f, 0.5f), 1e-6f, "level 1");
    }
}

TEST_F(TextureIo, MissingFileNamesThePathAndTheReason) {
    fs::path path = m_dir / "no-such.png";
    std::string msg = error_of([&] { load_texture(path, ColorSpace::Srgb); });
    EXPECT_NE(msg.find("cannot read '" + path.string() + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
    // A folder is not a file.
    msg = error_of([&] { load_texture(m_dir, ColorSpace::Srgb); });
    EXPECT_NE(msg.find(m_dir.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("Is a directory"), std::string::npos) << msg;
}

TEST_F(TextureIo, CorruptFilesNameThePath) {
    fs::path text = write("text.png", Bytes{'h', 'e', 'l', 'l', 'o'});
    std::string msg = error_of([&] { load_texture(text, ColorSpace::Srgb); });
    EXPECT_NE(msg.find("cannot read '" + text.string() + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not a PNG, JPEG"), std::string::npos) << msg;

    // A PNG cut off in its IDAT: the header reads, the pixels do not.
    Bytes png = make_png(4, 4, 8, 2, Bytes(48, 100));
    png.resize(png.size() - 40);
    fs::path cut = write("cut.png", png);
    msg = error_of([&] { load_texture(cut, ColorSpace::Srgb); });
    EXPECT_NE(msg.find("cannot read '" + cut.string() + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("stb_image"), std::string::npos) << msg;

    fs::path empty = write("empty.png", {});
    EXPECT_NE(error_of([&] { load_texture(empty, ColorSpace::Srgb); }).find(empty.string()),
              std::string::npos);
}

TEST_F(TextureIo, SizesOutsideTheAllowedRangeAreErrors) {
    // The header alone is enough to refuse a 20000 x 1 image.
    fs::path wide = write("wide.ppm", concat("P6\n20000 1\n255\n", Bytes(30, 0)));
    std::string msg = error_of([&] { load_texture(wide, ColorSpace::Srgb); });
    EXPECT_NE(msg.find(wide.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("20000x1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("allowed 1x1 to 16384x16384"), std::string::npos) << msg;
    // A PNG header claiming 0 x 2.
    fs::path zero = write("zero.png", make_png(0, 2, 8, 0, {}));
    msg = error_of([&] { load_texture(zero, ColorSpace::Srgb); });
    EXPECT_NE(msg.find(zero.string()), std::string::npos) << msg;
}

TEST_F(TextureIo, DecodeTextureFromMemory) {
    Bytes png = make_png(1, 2, 8, 2, {255, 0, 0, 0, 0, 255});  // top red, bottom blue
    Texture tex = decode_texture(png, "*0", ColorSpace::Linear);
    EXPECT_EQ(tex.name, "*0");
    EXPECT_EQ(tex.levels[0].at(0, 0), Color(0, 0, 1));
    EXPECT_EQ(tex.levels[0].at(0, 1), Color(1, 0, 0));
    Bytes junk = {1, 2, 3, 4, 5, 6, 7, 8};
    std::string msg = error_of([&] { decode_texture(junk, "model.glb#image1", ColorSpace::Srgb); });
    EXPECT_NE(msg.find("cannot decode texture 'model.glb#image1'"), std::string::npos) << msg;
    EXPECT_NE(error_of([&] { decode_texture({}, "*3", ColorSpace::Srgb); }).find("'*3'"),
              std::string::npos);
}

TEST_F(TextureIo, TextureFromRgba8) {
    // 2x2, top row first: (128, 0, 0, a) (0, 128, 0, a); bottom: (0, 0, 255, a) (255, 255, 255, a).
    Bytes rgba = {128, 0, 0, 9, 0, 128, 0, 9, 0, 0, 255, 9, 255, 255, 255, 0};
    Texture lin = texture_from_rgba8("*1", 2, 2, rgba, ColorSpace::Linear);
    EXPECT_EQ(lin.name, "*1");
    ASSERT_EQ(lin.levels.size(), 2u);
    EXPECT_EQ(lin.levels[0].at(0, 0), Color(0, 0, 1));
    EXPECT_EQ(lin.levels[0].at(1, 0), Color(1, 1, 1));
    expect_color_near(lin.levels[0].at(0, 1), Color(0.501961f, 0, 0), 1e-6f, "top-left");
    Texture srgb = texture_from_rgba8("*1", 2, 2, rgba, ColorSpace::Srgb);
    expect_color_near(srgb.levels[0].at(1, 1), Color(0, 0.215861f, 0), 1e-5f, "top-right");

    std::string msg =
        error_of([&] { texture_from_rgba8("*2", 2, 2, Bytes(15), ColorSpace::Srgb); });
    EXPECT_NE(msg.find("'*2'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected 16"), std::string::npos) << msg;
    msg = error_of([&] { texture_from_rgba8("*2", 0, 2, {}, ColorSpace::Srgb); });
    EXPECT_NE(msg.find("0x2"), std::string::npos) << msg;
    msg = error_of([&] { texture_from_rgba8("*2", 16385, 1, Bytes(4 * 16385), ColorSpace::Srgb); });
    EXPECT_NE(msg.find("16385x1"), std::string::npos) << msg;
}

}  // namespace
}  // namespace illum::io
