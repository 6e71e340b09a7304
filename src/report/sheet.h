// Comparison sheets (`illum compare`): images laid out in a labelled grid, heat maps of their
// differences and a colour bar. Pure image operations in linear float; the font comes in as
// bytes (io::load_font) and text is drawn with stb_truetype.
//
// Colours in SheetStyle and the colour map are display values (what the viewer should see);
// they are converted to linear with the transfer function the sheet will be encoded with, so
// that after encoding they come out as chosen, and the cells are copied unchanged.
#pragma once

#include "core/color.h"
#include "image/image.h"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace illum::report {

using image::Image;

/// How the composed image will be encoded when written: Linear for raw, Srgb for sRGB.
enum class Transfer { Linear, Srgb };

/// A display colour (what the encoded file should hold) as the linear value to store.
Color linear_from_display(Color display, Transfer transfer);
/// The inverse: a linear value as its display (encoded) colour, clamped to [0, 1].
Color display_from_linear(Color linear, Transfer transfer);

/// A TrueType font from the bytes of its file (stb_truetype). Sizes are pixel heights from
/// the highest ascender to the lowest descender (stbtt_ScaleForPixelHeight).
class Font {
public:
    /// Throws std::invalid_argument when the bytes are not a TrueType font.
    explicit Font(std::vector<unsigned char> bytes);
    ~Font();
    Font(Font&&) noexcept;
    Font& operator=(Font&&) noexcept;

    /// Advance width of `text` (UTF-8) in pixels at `pixel_height`, kerning included.
    float text_width(std::string_view text, float pixel_height) const;

    /// Antialiased coverage of `text` in [0, 1]: a mask `width` x ceil(pixel_height) pixels,
    /// baseline at row `baseline`, drawn with subpixel horizontal positioning.
    struct Mask {
        int width = 0;
        int height = 0;
        int baseline = 0;
        std::vector<float> coverage;  ///< row-major
    };
    Mask render(std::string_view text, float pixel_height) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// `text`, shortened with "…" until it fits `max_width` pixels at `pixel_height`.
std::string fit_text(const Font& font, std::string_view text, float pixel_height, float max_width);

/// Blends `color` (a display colour) into `img` through `mask`, its top-left corner at (x, y),
/// clipped to the image. The blend is done on display values, as the font's hinting and
/// antialiasing assume, and the result stored linear.
void draw_mask(Image& img, const Font::Mask& mask, int x, int y, Color color, Transfer transfer);

/// Viridis (matplotlib's perceptually uniform colour map) at t in [0, 1] (clamped), as a
/// display (sRGB) colour, from a 10-entry table interpolated linearly.
Color viridis(float t);

/// The heat map of |a - b|: each pixel's largest channel difference d, coloured viridis(d /
/// full_scale), stored linear for `transfer`. a and b must have the same size; full_scale > 0.
Image heat_map(const Image& a, const Image& b, float full_scale, Transfer transfer);

/// The smallest of 1, 2, 2.5, 4, 5, 6, 8 times a power of ten that is >= x: a colour bar's
/// top. 1 for x <= 0 (identical images) or not finite.
float nice_ceiling(float x);

struct Rect {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;
};

struct SheetCell {
    Image image;  ///< 0 x 0 leaves the slot blank
    std::string
        label;  ///< drawn centred above the image, shortened to its width; '\n' splits lines
};

/// A horizontal colour bar under the grid: viridis from 0 to `scale`, with ticks.
struct ColorBar {
    float scale = 1.0f;
    std::string caption;
};

struct SheetSpec {
    std::string title;
    int rows = 1;
    int columns = 1;
    std::vector<SheetCell> cells;  ///< row-major, rows * columns
    std::optional<ColorBar> color_bar;
};

struct SheetStyle {
    float title_px = 18.0f;
    float label_px = 14.0f;
    int margin = 16;    ///< around everything
    int gap = 12;       ///< between cells, and between the title, the grid and the bar
    int label_gap = 4;  ///< between a label and its image
    int bar_height = 14;
    int bar_max_width = 360;
    int min_width = 360;  ///< of the sheet, so that the title and bar have room
    Color background{0.14f};
    Color text{0.88f};
    Color title{1.0f};
    Transfer transfer = Transfer::Srgb;
};

/// Where compose_sheet puts everything; depends on the cell sizes and the style only (not on
/// the font or the text), so a test can compute it for an image it did not compose.
struct SheetLayout {
    int width = 0;
    int height = 0;
    Rect title;
    std::vector<Rect> labels;  ///< per cell, row-major
    std::vector<Rect> images;  ///< per cell, row-major: exactly the cell image's size
    std::optional<Rect> caption;
    std::optional<Rect> bar;
    std::optional<Rect> ticks;  ///< the band of tick labels under the bar
};

/// Column width = the widest image in the column, row height = labels (as many lines as the
/// row's longest label, 2 px apart) + the tallest image in the row; each image centred in its
/// slot. Throws std::invalid_argument when cells.size() !=
/// rows * columns.
SheetLayout layout_sheet(const SheetSpec& spec, const SheetStyle& style = {});

/// The sheet: background, title, labels, the cell images copied pixel for pixel into
/// layout_sheet's rectangles, and the colour bar.
Image compose_sheet(const SheetSpec& spec, const Font& font, const SheetStyle& style = {});

}  // namespace illum::report
