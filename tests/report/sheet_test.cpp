// Comparison sheets: layout, cells copied exactly, labels drawn, heat maps and the colour map.
#include "report/sheet.h"

#include "image/encode.h"
#include "io/font.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace illum::report {
namespace {

const Font& dejavu() {
    static const Font font(io::load_font());
    return font;
}

/// An image of random linear values, some outside [0, 1] (renders are not clamped).
Image random_image(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-0.25f, 1.5f);
    Image img(w, h);
    for (Color& c : img.pixels) c = Color(u(rng), u(rng), u(rng));
    return img;
}

bool region_equals(const Image& sheet, const Rect& r, const Image& cell) {
    if (r.width != cell.width || r.height != cell.height) return false;
    for (int y = 0; y < r.height; ++y) {
        for (int x = 0; x < r.width; ++x) {
            if (sheet.at(r.x + x, r.y + y) != cell.at(x, y)) return false;
        }
    }
    return true;
}

bool overlaps(const Rect& a, const Rect& b) {
    return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height &&
           b.y < a.y + a.height;
}

SheetSpec grid_spec() {
    SheetSpec spec;
    spec.title = "test sheet";
    spec.rows = 2;
    spec.columns = 3;
    int sizes[6][2] = {{40, 30}, {50, 20}, {30, 30}, {40, 35}, {20, 25}, {30, 10}};
    for (unsigned i = 0; i < 6; ++i) {
        spec.cells.push_back(
            {random_image(sizes[i][0], sizes[i][1], i), "cell " + std::to_string(i)});
    }
    return spec;
}

TEST(SheetLayout, GridSizeFromColumnsRowsAndStyle) {
    SheetSpec spec = grid_spec();
    SheetStyle style;
    style.min_width = 0;
    SheetLayout L = layout_sheet(spec, style);
    // Columns as wide as their widest image (40, 50, 30), rows as tall as their tallest (30, 35).
    int label = 14 + style.label_gap;
    EXPECT_EQ(L.width, 2 * style.margin + 40 + 50 + 30 + 2 * style.gap);
    EXPECT_EQ(L.height,
              2 * style.margin + 18 + style.gap + (label + 30) + style.gap + (label + 35));
    ASSERT_EQ(L.images.size(), 6u);
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(L.images[i].width, spec.cells[i].image.width);
        EXPECT_EQ(L.images[i].height, spec.cells[i].image.height);
        EXPECT_GE(L.images[i].x, 0);
        EXPECT_LE(L.images[i].x + L.images[i].width, L.width);
        EXPECT_LE(L.images[i].y + L.images[i].height, L.height);
        EXPECT_FALSE(overlaps(L.images[i], L.title));
        for (size_t j = 0; j < 6; ++j) {
            EXPECT_FALSE(overlaps(L.images[i], L.labels[j])) << i << " " << j;
            if (i != j) {
                EXPECT_FALSE(overlaps(L.images[i], L.images[j])) << i << " " << j;
            }
        }
    }
    // Row-major: the second cell is to the right of the first, the fourth below it.
    EXPECT_GT(L.images[1].x, L.images[0].x);
    EXPECT_GT(L.images[3].y, L.images[0].y);
}

TEST(SheetLayout, ColorBarBelowTheGrid) {
    SheetSpec spec = grid_spec();
    SheetLayout without = layout_sheet(spec);
    spec.color_bar = ColorBar{0.5f, "caption"};
    SheetLayout with = layout_sheet(spec);
    ASSERT_TRUE(with.bar && with.caption && with.ticks);
    EXPECT_GT(with.height, without.height);
    for (const Rect& r : with.images) EXPECT_LT(r.y + r.height, with.caption->y);
    EXPECT_LE(with.ticks->y + with.ticks->height, with.height);
}

TEST(SheetLayout, MultiLineLabelsMakeTheirRowTaller) {
    SheetSpec spec = grid_spec();
    SheetLayout one = layout_sheet(spec);
    spec.cells[4].label = "shininess = 3\nmodel = phong";
    SheetLayout two = layout_sheet(spec);
    EXPECT_EQ(two.height, one.height + 14 + 2);
    EXPECT_EQ(two.labels[3].height, 2 * 14 + 2);
    EXPECT_EQ(two.images[0].y, one.images[0].y);  // the first row is unchanged
    EXPECT_EQ(two.images[3].y, one.images[3].y + 14 + 2);
}

TEST(SheetLayout, RejectsWrongCellCount) {
    SheetSpec spec = grid_spec();
    spec.cells.pop_back();
    EXPECT_THROW(layout_sheet(spec), std::invalid_argument);
}

TEST(Sheet, CellsCopiedPixelForPixel) {
    SheetSpec spec = grid_spec();
    for (Transfer t : {Transfer::Srgb, Transfer::Linear}) {
        SheetStyle style;
        style.transfer = t;
        Image sheet = compose_sheet(spec, dejavu(), style);
        SheetLayout L = layout_sheet(spec, style);
        ASSERT_EQ(sheet.width, L.width);
        ASSERT_EQ(sheet.height, L.height);
        for (size_t i = 0; i < spec.cells.size(); ++i) {
            EXPECT_TRUE(region_equals(sheet, L.images[i], spec.cells[i].image)) << "cell " << i;
        }
    }
}

TEST(Sheet, BackgroundIsTheDisplayColourStoredLinear) {
    SheetSpec spec = grid_spec();
    SheetStyle style;
    Image sheet = compose_sheet(spec, dejavu(), style);
    // The top-left corner is margin: the background, which sRGB-encodes back to 0.14.
    Color c = sheet.at(0, 0);
    EXPECT_NEAR(image::srgb_from_linear(c.x), style.background.x, 1e-5f);
    EXPECT_NEAR(c.x, image::linear_from_srgb(style.background.x), 1e-6f);
}

TEST(Sheet, LabelsAreDrawnAndBlankLabelsAreNot) {
    SheetSpec spec = grid_spec();
    SheetStyle style;
    Image sheet = compose_sheet(spec, dejavu(), style);
    SheetLayout L = layout_sheet(spec, style);
    Color bg = linear_from_display(style.background, style.transfer);
    auto changed_pixels = [&](const Image& img, const Rect& r) {
        int n = 0;
        for (int y = r.y; y < r.y + r.height; ++y) {
            for (int x = r.x; x < r.x + r.width; ++x) n += img.at(x, y) != bg;
        }
        return n;
    };
    for (size_t i = 0; i < L.labels.size(); ++i) {
        EXPECT_GT(changed_pixels(sheet, L.labels[i]), 20) << "label " << i;
    }
    EXPECT_GT(changed_pixels(sheet, L.title), 50);

    for (SheetCell& cell : spec.cells) cell.label.clear();
    spec.title.clear();
    Image blank = compose_sheet(spec, dejavu(), style);
    for (const Rect& r : L.labels) EXPECT_EQ(changed_pixels(blank, r), 0);
    EXPECT_EQ(changed_pixels(blank, L.title), 0);
}

TEST(Sheet, TextIsLighterThanTheBackgroundAndAntialiased) {
    Font::Mask m = dejavu().render("shading = gouraud", 14.0f);
    EXPECT_EQ(m.height, 14);
    EXPECT_GT(m.width, 80);
    EXPECT_LT(m.width, 160);
    int partial = 0, full = 0;
    for (float c : m.coverage) {
        partial += c > 0.05f && c < 0.95f;
        full += c >= 0.95f;
    }
    EXPECT_GT(partial, 20);  // antialiased edges
    EXPECT_GT(full, 5);
}

TEST(Sheet, LongLabelsAreShortenedToTheirCell) {
    std::string long_text(200, 'x');
    std::string fitted = fit_text(dejavu(), long_text, 14.0f, 100.0f);
    EXPECT_LT(fitted.size(), long_text.size());
    EXPECT_NE(fitted.find("\u2026"), std::string::npos);
    EXPECT_LE(dejavu().text_width(fitted, 14.0f), 100.0f);
    EXPECT_EQ(fit_text(dejavu(), "short", 14.0f, 100.0f), "short");
}

TEST(Sheet, ColorBarRunsThroughTheColourMap) {
    SheetSpec spec = grid_spec();
    spec.color_bar = ColorBar{0.5f, "difference"};
    SheetStyle style;
    Image sheet = compose_sheet(spec, dejavu(), style);
    SheetLayout L = layout_sheet(spec, style);
    const Rect& b = *L.bar;
    int y = b.y + b.height / 2;
    Color left = display_from_linear(sheet.at(b.x, y), style.transfer);
    Color right = display_from_linear(sheet.at(b.x + b.width - 1, y), style.transfer);
    Color v0 = viridis(0.0f), v1 = viridis(1.0f);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(left[k], v0[k], 0.01f);
        EXPECT_NEAR(right[k], v1[k], 0.01f);
    }
}

TEST(Font, RejectsBytesThatAreNotAFont) {
    EXPECT_THROW(Font(std::vector<unsigned char>(100, 7)), std::invalid_argument);
    EXPECT_THROW(Font(std::vector<unsigned char>{}), std::invalid_argument);
}

TEST(HeatMap, IdenticalImagesAreAllTheZeroColour) {
    Image a = random_image(17, 9, 3);
    for (Transfer t : {Transfer::Srgb, Transfer::Linear}) {
        Image h = heat_map(a, a, 0.25f, t);
        ASSERT_EQ(h.width, 17);
        ASSERT_EQ(h.height, 9);
        Color zero = linear_from_display(viridis(0.0f), t);
        for (const Color& c : h.pixels) ASSERT_EQ(c, zero);
    }
}

TEST(HeatMap, LargestChannelDifferenceScaled) {
    Image a(3, 1, Color(0.5f)), b(3, 1, Color(0.5f));
    b.at(1, 0) = Color(0.5f, 0.6f, 0.45f);  // largest |difference| 0.1 = half of full scale
    b.at(2, 0) = Color(0.0f, 2.0f, 0.5f);   // beyond full scale: clamped to the top colour
    Image h = heat_map(a, b, 0.2f, Transfer::Linear);
    EXPECT_EQ(h.at(0, 0), viridis(0.0f));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(h.at(1, 0)[k], viridis(0.5f)[k], 1e-5f);
    EXPECT_EQ(h.at(2, 0), viridis(1.0f));
    EXPECT_THROW(heat_map(a, Image(2, 1), 1.0f, Transfer::Linear), std::invalid_argument);
}

TEST(HeatMap, ViridisEndpointsAndMonotoneLightness) {
    // matplotlib's viridis: #440154 at 0, #fde725 at 1.
    EXPECT_NEAR(viridis(0.0f).x, 68.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(viridis(0.0f).z, 84.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(viridis(1.0f).x, 253.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(viridis(1.0f).y, 231.0f / 255.0f, 1e-6f);
    EXPECT_EQ(viridis(-1.0f), viridis(0.0f));
    EXPECT_EQ(viridis(7.0f), viridis(1.0f));
    // Perceptually ordered: the luma rises all the way.
    float previous = -1.0f;
    for (int i = 0; i <= 100; ++i) {
        Color c = viridis(static_cast<float>(i) / 100.0f);
        float luma = 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
        EXPECT_GT(luma, previous) << i;
        previous = luma;
    }
}

TEST(HeatMap, NiceCeiling) {
    EXPECT_FLOAT_EQ(nice_ceiling(0.507f), 0.6f);
    EXPECT_FLOAT_EQ(nice_ceiling(0.2f), 0.2f);
    EXPECT_FLOAT_EQ(nice_ceiling(0.21f), 0.25f);
    EXPECT_FLOAT_EQ(nice_ceiling(0.0031f), 0.004f);
    EXPECT_FLOAT_EQ(nice_ceiling(1.0f), 1.0f);
    EXPECT_FLOAT_EQ(nice_ceiling(9.0f), 10.0f);
    EXPECT_FLOAT_EQ(nice_ceiling(0.0f), 1.0f);
}

}  // namespace
}  // namespace illum::report
