// The path tracer's outputs: OpenEXR round trips (io/exr.h, also through write_image), tone
// mapping (image/tonemap.h) and the pixel filters' offset distributions (trace/film.h).
#include "core/error.h"
#include "image/tonemap.h"
#include "io/exr.h"
#include "io/image_io.h"
#include "trace/film.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace illum {
namespace {

image::Image hdr_image() {
    image::Image img(5, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            img.at(x, y) = Color(0.1f * static_cast<float>(x), 17.0f * static_cast<float>(y),
                                 1e-3f + static_cast<float>(x * y));
    img.at(4, 2) = Color(1e4f, -0.5f, 0.0f);  // unclamped, negative kept
    return img;
}

TEST(Exr, FloatRoundTripIsExactAndRowZeroIsTheTop) {
    std::filesystem::path dir = std::filesystem::path(ILLUM_TEST_OUTPUT_DIR) / "exr";
    std::filesystem::create_directories(dir);
    image::Image img = hdr_image();
    io::write_exr(img, dir / "float.exr");
    image::Image back = io::read_exr(dir / "float.exr");
    ASSERT_EQ(back.width, 5);
    ASSERT_EQ(back.height, 3);
    for (size_t i = 0; i < img.pixels.size(); ++i) EXPECT_EQ(back.pixels[i], img.pixels[i]);
    // Through write_image / read_image by extension, too.
    io::write_image(img, dir / "by_extension.exr", Encoding::Srgb);
    image::Image again = io::read_image(dir / "by_extension.exr");
    for (size_t i = 0; i < img.pixels.size(); ++i) EXPECT_EQ(again.pixels[i], img.pixels[i]);
    // No temporary file left behind.
    for (const auto& e : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos);
}

TEST(Exr, HalfRoundTripWithinHalfPrecision) {
    image::Image img = hdr_image();
    image::Image back = io::decode_exr(io::encode_exr(img, io::ExrPixelType::Half), "half");
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            float v = img.pixels[i][c];
            EXPECT_NEAR(back.pixels[i][c], v, std::abs(v) * 1e-3f + 1e-7f);
        }
    }
}

TEST(Exr, ErrorsNameTheFile) {
    std::vector<unsigned char> junk = {0x76, 0x2f, 0x31, 0x01, 1, 2, 3};
    try {
        io::decode_exr(junk, "junk.exr");
        FAIL() << "no error";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("junk.exr"), std::string::npos) << e.what();
    }
    EXPECT_THROW(io::read_exr("/nonexistent/x.exr"), IoError);
    EXPECT_THROW(io::write_exr(hdr_image(), "/nonexistent/dir/x.exr"), IoError);
}

TEST(Exr, AHugeDataWindowIsRefusedBeforeAllocating) {
    // A valid 2x1 file whose header then claims 32768 x 16385 pixels (more than 2^28), with a
    // line offset table of that many (zero) entries so that OpenEXR opens it: refused with the
    // size, instead of allocating 6 GB of float planes for it.
    std::vector<unsigned char> bytes = io::encode_exr(image::Image(2, 1), io::ExrPixelType::Half);
    const std::string key("dataWindow\0box2i\0", 17);
    auto at = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
    ASSERT_NE(at, bytes.end());
    const int32_t window[4] = {0, 0, 32767, 16384};  // xmin, ymin, xmax, ymax (x86: LE)
    std::memcpy(&*(at + 17 + 4), window, sizeof window);
    // The one-entry offset table follows the header: the entry points just past itself.
    size_t table = 0;
    for (size_t i = 0; i + 8 <= bytes.size(); ++i) {
        uint64_t v = 0;
        std::memcpy(&v, bytes.data() + i, 8);
        if (v == i + 8) {
            table = i;
            break;
        }
    }
    ASSERT_GT(table, 0u);
    bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(table + 8), 16384 * 8, 0);
    try {
        io::decode_exr(bytes, "huge.exr");
        FAIL() << "no error";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("32768x16385"), std::string::npos) << e.what();
    }
}

/// decode_exr refuses `bytes` with an IoError whose message contains `fragment`.
void expect_exr_refused(const std::vector<unsigned char>& bytes, const std::string& fragment) {
    try {
        io::decode_exr(bytes, "bad.exr");
        ADD_FAILURE() << "no error; expected \"" << fragment << "\"";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}

/// An EXR preamble (magic, version 2: one part, scan lines) and one attribute `name` of `type`
/// with `value`, its size as the value's length; the header is left unended, padded with zeros.
std::vector<unsigned char> exr_with_attribute(const std::string& name, const std::string& type,
                                              const std::vector<unsigned char>& value,
                                              std::optional<uint32_t> declared = std::nullopt) {
    std::vector<unsigned char> bytes = {0x76, 0x2f, 0x31, 0x01, 0x02, 0x00, 0x00, 0x00};
    std::string head = name + '\0' + type + '\0';
    bytes.insert(bytes.end(), head.begin(), head.end());
    const uint32_t n = declared.value_or(static_cast<uint32_t>(value.size()));
    for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<unsigned char>(n >> (8 * b)));
    bytes.insert(bytes.end(), value.begin(), value.end());
    bytes.resize(bytes.size() + 64, 0);
    return bytes;
}

TEST(Exr, AnAttributeLargerThanTheFileIsRefusedBeforeOpenExrAllocatesIt) {
    // Found by fuzz_texture: 64 bytes whose first attribute declares 1,852,397,312 bytes of
    // value. OpenEXR allocates and clears that much before it finds the file short (1.8 GB and
    // a second under ASan); illum's walk of the header refuses it first, naming the attribute.
    expect_exr_refused(exr_with_attribute("chanen", "", {}, 0x6e695700u),
                       "attribute 'chanen' claims 1852397312 bytes");
    // Every attribute of a real file fits: the header walk accepts what encode_exr writes.
    auto good = io::encode_exr(image::Image(3, 2), io::ExrPixelType::Float);
    EXPECT_EQ(io::decode_exr(good, "good.exr").width, 3);
    // A name of more than 31 bytes (without the long-names flag) is refused: OpenEXR reads
    // only 32 bytes of it and the rest as the type and size that follow (found by fuzz_texture:
    // a 1.3 KB file that allocated and cleared hundreds of MB that way).
    expect_exr_refused(exr_with_attribute(std::string(40, 'a'), "int", {0, 0, 0, 0}),
                       "longer than 31 bytes");
    // A fixed-size value declared with another size is refused: OpenEXR reads a box2i's 16
    // bytes whatever the size says, and goes on reading the header out of step.
    auto zero_window = good;
    const std::string window_key("dataWindow\0box2i\0", 17);
    auto key_at =
        std::search(zero_window.begin(), zero_window.end(), window_key.begin(), window_key.end());
    ASSERT_NE(key_at, zero_window.end());
    std::fill(key_at + 17, key_at + 21, 0);  // the declared size
    expect_exr_refused(zero_window, "of type box2i is 0 bytes long; that type has 16");
    // The two types that OpenEXR reads by their structure must fill their declared size: a
    // preview's width x height x 4 bytes (OpenEXR allocates that much first) and a channel list.
    expect_exr_refused(
        exr_with_attribute("p", "preview",
                           {0xff, 0xff, 0, 0, 0xff, 0xff, 0, 0, 1, 2, 3, 4}),  // 65535^2 pixels
        "preview 'p' of 65535x65535 pixels is 12 bytes long");
    expect_exr_refused(exr_with_attribute("p", "chlist", {'R', 0, 1, 0, 0, 0}),  // cut short
                       "channel list 'p' has a malformed channel");
    expect_exr_refused(exr_with_attribute("p", "chlist",
                                          {'R', 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0,
                                           0}),  // no end mark
                       "channel list 'p' ends without its end mark");
    // A file cut inside its header is refused by the walk too.
    good.resize(40);
    EXPECT_THROW(io::decode_exr(good, "cut.exr"), IoError);
}

TEST(ToneMap, Operators) {
    using image::ToneMap;
    EXPECT_FLOAT_EQ(image::tone_map_value(ToneMap::None, 0.25f), 0.25f);
    EXPECT_FLOAT_EQ(image::tone_map_value(ToneMap::Reinhard, 1.0f), 0.5f);
    EXPECT_FLOAT_EQ(image::tone_map_value(ToneMap::Reinhard, 3.0f), 0.75f);
    // Narkowicz's ACES fit: x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14).
    EXPECT_NEAR(image::tone_map_value(ToneMap::Aces, 1.0f), 2.54f / 3.16f, 1e-6f);
    EXPECT_FLOAT_EQ(image::tone_map_value(ToneMap::Aces, 1e6f), 1.0f);
    EXPECT_EQ(image::tone_map_value(ToneMap::Aces, 0.0f), 0.0f);
    EXPECT_EQ(image::tone_map_value(ToneMap::Reinhard, std::nanf("")), 0.0f);
    EXPECT_EQ(image::tone_map_value(ToneMap::Reinhard, std::numeric_limits<float>::infinity()),
              1.0f);
    // Exposure in stops, before the operator.
    image::Image img(1, 1, Color(0.5f));
    EXPECT_FLOAT_EQ(image::tone_mapped(img, ToneMap::Reinhard, 1.0f).pixels[0].x, 0.5f);
    EXPECT_EQ(parse_enum<ToneMap>("aces"), ToneMap::Aces);
    EXPECT_FALSE(parse_enum<ToneMap>("filmic"));
}

TEST(PixelFilter, OffsetsFollowTheFilter) {
    using trace::PixelFilter;
    // Moments from a fine stratified grid: box and tent E[x^2] = 1/12 and 1/6; Gaussian
    // truncated at 1.5 = 3 sigma, E[r^2] = 2 sigma^2 (1 - (1 + R^2/2s^2) e^(-R^2/2s^2)) / (1 -
    // e^(-R^2/2s^2)).
    const int n = 400;
    double box2 = 0, tent2 = 0, gauss_r2 = 0, box_max = 0, tent_max = 0, gauss_max = 0;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            Vec2 u((static_cast<float>(i) + 0.5f) / n, (static_cast<float>(j) + 0.5f) / n);
            Vec2 b = trace::sample_pixel_filter(PixelFilter::Box, u);
            Vec2 t = trace::sample_pixel_filter(PixelFilter::Tent, u);
            Vec2 g = trace::sample_pixel_filter(PixelFilter::Gaussian, u);
            box2 += b.x * b.x;
            tent2 += t.x * t.x;
            gauss_r2 += glm::dot(g, g);
            box_max = std::max(box_max, static_cast<double>(std::abs(b.x)));
            tent_max = std::max(tent_max, static_cast<double>(std::abs(t.x)));
            gauss_max = std::max(gauss_max, static_cast<double>(glm::length(g)));
        }
    }
    double count = static_cast<double>(n) * n;
    EXPECT_NEAR(box2 / count, 1.0 / 12.0, 1e-4);
    EXPECT_NEAR(tent2 / count, 1.0 / 6.0, 1e-4);
    double s2 = 0.25, k = 1.5 * 1.5 / (2 * s2), e = std::exp(-k);
    EXPECT_NEAR(gauss_r2 / count, 2 * s2 * (1 - (1 + k) * e) / (1 - e), 1e-3);
    EXPECT_LE(box_max, 0.5);
    EXPECT_LE(tent_max, 1.0);
    EXPECT_LE(gauss_max, 1.5 + 1e-6);
    EXPECT_EQ(parse_enum<PixelFilter>("tent"), PixelFilter::Tent);
}

}  // namespace
}  // namespace illum
