#include "report/sheet.h"

#include "image/encode.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stb_truetype.h>
#include <stdexcept>

namespace illum::report {

namespace {

/// Decodes one UTF-8 code point at `i` (advancing it); malformed bytes give U+FFFD.
char32_t next_code_point(std::string_view s, size_t& i) {
    auto byte = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
    unsigned char b = byte(i);
    if (b < 0x80) {
        ++i;
        return b;
    }
    int extra = (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xe ? 2 : (b >> 3) == 0x1e ? 3 : -1;
    if (extra < 0 || i + static_cast<size_t>(extra) >= s.size()) {
        ++i;
        return U'\uFFFD';
    }
    char32_t cp = b & (0x3f >> extra);
    for (int k = 1; k <= extra; ++k) {
        unsigned char c = byte(i + static_cast<size_t>(k));
        if ((c >> 6) != 0x2) {
            ++i;
            return U'\uFFFD';
        }
        cp = (cp << 6) | (c & 0x3f);
    }
    i += static_cast<size_t>(extra) + 1;
    return cp;
}

std::vector<int> code_points(std::string_view text) {
    std::vector<int> out;
    for (size_t i = 0; i < text.size();) out.push_back(static_cast<int>(next_code_point(text, i)));
    return out;
}

int ceil_px(float x) { return static_cast<int>(std::ceil(x)); }

constexpr int line_spacing = 2;  ///< pixels between the lines of a label

std::vector<std::string_view> split_lines(std::string_view text) {
    std::vector<std::string_view> lines;
    size_t start = 0;
    while (true) {
        size_t nl = text.find('\n', start);
        lines.push_back(text.substr(start, nl == text.npos ? text.npos : nl - start));
        if (nl == text.npos) return lines;
        start = nl + 1;
    }
}

/// matplotlib's viridis at t = 0, 1/9, ..., 1 (its 10-colour sampling: #440154 ... #fde725).
constexpr std::array<std::array<unsigned char, 3>, 10> viridis_table = {{{68, 1, 84},
                                                                         {72, 40, 120},
                                                                         {62, 73, 137},
                                                                         {49, 104, 142},
                                                                         {38, 130, 142},
                                                                         {31, 158, 137},
                                                                         {53, 183, 121},
                                                                         {110, 206, 88},
                                                                         {181, 222, 43},
                                                                         {253, 231, 37}}};

void fill_rect(Image& img, const Rect& r, Color linear) {
    int x0 = std::max(r.x, 0), y0 = std::max(r.y, 0);
    int x1 = std::min(r.x + r.width, img.width), y1 = std::min(r.y + r.height, img.height);
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) img.at(x, y) = linear;
    }
}

/// `text` at `px`, centred horizontally in `box` (or left-aligned), shortened to fit it.
void draw_text_in(Image& img, const Font& font, std::string_view text, float px, const Rect& box,
                  Color display, Transfer transfer, bool centred) {
    if (text.empty() || box.width <= 0) return;
    int y = box.y;
    for (std::string_view line : split_lines(text)) {
        std::string fitted = fit_text(font, line, px, static_cast<float>(box.width));
        Font::Mask mask = font.render(fitted, px);
        int x = centred ? box.x + (box.width - mask.width) / 2 : box.x;
        draw_mask(img, mask, x, y, display, transfer);
        y += ceil_px(px) + line_spacing;
    }
}

}  // namespace

Color linear_from_display(Color display, Transfer transfer) {
    if (transfer == Transfer::Linear) return display;
    return {image::linear_from_srgb(display.x), image::linear_from_srgb(display.y),
            image::linear_from_srgb(display.z)};
}

Color display_from_linear(Color linear, Transfer transfer) {
    Color c = clamp01(linear);
    if (transfer == Transfer::Linear) return c;
    return {image::srgb_from_linear(c.x), image::srgb_from_linear(c.y),
            image::srgb_from_linear(c.z)};
}

// ---- Font ---------------------------------------------------------------------------------

struct Font::Impl {
    std::vector<unsigned char> bytes;
    stbtt_fontinfo info{};
    int ascent = 0;
    int descent = 0;
};

Font::Font(std::vector<unsigned char> bytes) : m_impl(std::make_unique<Impl>()) {
    m_impl->bytes = std::move(bytes);
    const unsigned char* data = m_impl->bytes.data();
    if (m_impl->bytes.size() < 12 || stbtt_GetNumberOfFonts(data) < 1 ||
        stbtt_InitFont(&m_impl->info, data, stbtt_GetFontOffsetForIndex(data, 0)) == 0) {
        throw std::invalid_argument("not a TrueType font");
    }
    int line_gap = 0;
    stbtt_GetFontVMetrics(&m_impl->info, &m_impl->ascent, &m_impl->descent, &line_gap);
}

Font::~Font() = default;
Font::Font(Font&&) noexcept = default;
Font& Font::operator=(Font&&) noexcept = default;

float Font::text_width(std::string_view text, float pixel_height) const {
    const stbtt_fontinfo* info = &m_impl->info;
    float scale = stbtt_ScaleForPixelHeight(info, pixel_height);
    std::vector<int> cps = code_points(text);
    float x = 0.0f;
    for (size_t i = 0; i < cps.size(); ++i) {
        int advance = 0, lsb = 0;
        stbtt_GetCodepointHMetrics(info, cps[i], &advance, &lsb);
        x += static_cast<float>(advance) * scale;
        if (i + 1 < cps.size()) {
            x +=
                static_cast<float>(stbtt_GetCodepointKernAdvance(info, cps[i], cps[i + 1])) * scale;
        }
    }
    return x;
}

Font::Mask Font::render(std::string_view text, float pixel_height) const {
    const stbtt_fontinfo* info = &m_impl->info;
    float scale = stbtt_ScaleForPixelHeight(info, pixel_height);
    Mask mask;
    mask.height = ceil_px(pixel_height);
    mask.baseline = static_cast<int>(std::lround(static_cast<float>(m_impl->ascent) * scale));
    mask.width = ceil_px(text_width(text, pixel_height)) + 1;
    mask.coverage.assign(static_cast<size_t>(mask.width) * static_cast<size_t>(mask.height), 0.0f);

    std::vector<int> cps = code_points(text);
    std::vector<unsigned char> glyph;
    float pen = 0.0f;
    for (size_t i = 0; i < cps.size(); ++i) {
        float origin = std::floor(pen);
        float shift = pen - origin;  // subpixel position, so spacing stays even
        int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
        stbtt_GetCodepointBitmapBoxSubpixel(info, cps[i], scale, scale, shift, 0.0f, &x0, &y0, &x1,
                                            &y1);
        int w = x1 - x0, h = y1 - y0;
        if (w > 0 && h > 0) {
            glyph.assign(static_cast<size_t>(w) * static_cast<size_t>(h), 0);
            stbtt_MakeCodepointBitmapSubpixel(info, glyph.data(), w, h, w, scale, scale, shift,
                                              0.0f, cps[i]);
            for (int gy = 0; gy < h; ++gy) {
                int my = mask.baseline + y0 + gy;
                if (my < 0 || my >= mask.height) continue;
                for (int gx = 0; gx < w; ++gx) {
                    int mx = static_cast<int>(origin) + x0 + gx;
                    if (mx < 0 || mx >= mask.width) continue;
                    float& c = mask.coverage[static_cast<size_t>(my) * mask.width + mx];
                    // Neighbouring glyphs may overlap a pixel; coverage adds up, at most 1.
                    c = std::min(1.0f, c + glyph[static_cast<size_t>(gy) * w + gx] / 255.0f);
                }
            }
        }
        int advance = 0, lsb = 0;
        stbtt_GetCodepointHMetrics(info, cps[i], &advance, &lsb);
        pen += static_cast<float>(advance) * scale;
        if (i + 1 < cps.size()) {
            pen +=
                static_cast<float>(stbtt_GetCodepointKernAdvance(info, cps[i], cps[i + 1])) * scale;
        }
    }
    return mask;
}

std::string fit_text(const Font& font, std::string_view text, float pixel_height, float max_width) {
    if (font.text_width(text, pixel_height) <= max_width) return std::string(text);
    // Code point boundaries, so that "…" never splits a UTF-8 sequence.
    std::vector<size_t> ends;
    for (size_t i = 0; i < text.size();) {
        next_code_point(text, i);
        ends.push_back(i);
    }
    for (size_t n = ends.size(); n-- > 0;) {
        std::string s = std::string(text.substr(0, ends[n])) + "\u2026";
        if (font.text_width(s, pixel_height) <= max_width) return s;
    }
    return {};
}

void draw_mask(Image& img, const Font::Mask& mask, int x, int y, Color color, Transfer transfer) {
    for (int my = 0; my < mask.height; ++my) {
        int iy = y + my;
        if (iy < 0 || iy >= img.height) continue;
        for (int mx = 0; mx < mask.width; ++mx) {
            int ix = x + mx;
            float a = mask.coverage[static_cast<size_t>(my) * mask.width + mx];
            if (a <= 0.0f || ix < 0 || ix >= img.width) continue;
            Color under = display_from_linear(img.at(ix, iy), transfer);
            img.at(ix, iy) = linear_from_display(glm::mix(under, color, a), transfer);
        }
    }
}

// ---- heat maps ----------------------------------------------------------------------------

Color viridis(float t) {
    float u = std::clamp(std::isnan(t) ? 0.0f : t, 0.0f, 1.0f) * float(viridis_table.size() - 1);
    size_t i = std::min(static_cast<size_t>(u), viridis_table.size() - 2);
    float f = u - static_cast<float>(i);
    auto entry = [](size_t k) {
        const auto& e = viridis_table[k];
        return Color(e[0], e[1], e[2]) / 255.0f;
    };
    return glm::mix(entry(i), entry(i + 1), f);
}

Image heat_map(const Image& a, const Image& b, float full_scale, Transfer transfer) {
    if (a.width != b.width || a.height != b.height) {
        throw std::invalid_argument(fmt::format("heat_map: {}x{} and {}x{} differ in size", a.width,
                                                a.height, b.width, b.height));
    }
    if (!(full_scale > 0.0f)) throw std::invalid_argument("heat_map: full_scale must be > 0");
    Image out(a.width, a.height);
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        Color d = glm::abs(a.pixels[i] - b.pixels[i]);
        float m = std::max({d.x, d.y, d.z});
        out.pixels[i] = linear_from_display(viridis(m / full_scale), transfer);
    }
    return out;
}

float nice_ceiling(float x) {
    if (!(x > 0.0f) || !std::isfinite(x)) return 1.0f;
    double p = std::pow(10.0, std::floor(std::log10(static_cast<double>(x))));
    for (double m : {1.0, 2.0, 2.5, 4.0, 5.0, 6.0, 8.0, 10.0}) {
        // A little slack, so that 0.2 (as a float) is its own ceiling.
        if (m * p >= static_cast<double>(x) * (1.0 - 1e-6)) return static_cast<float>(m * p);
    }
    return static_cast<float>(10.0 * p);
}

// ---- sheets -------------------------------------------------------------------------------

SheetLayout layout_sheet(const SheetSpec& spec, const SheetStyle& style) {
    if (spec.rows < 1 || spec.columns < 1 ||
        spec.cells.size() != static_cast<size_t>(spec.rows) * static_cast<size_t>(spec.columns)) {
        throw std::invalid_argument(fmt::format("layout_sheet: {} cells for {} x {}",
                                                spec.cells.size(), spec.rows, spec.columns));
    }
    auto cell = [&](int r, int c) -> const SheetCell& {
        return spec.cells[static_cast<size_t>(r) * static_cast<size_t>(spec.columns) +
                          static_cast<size_t>(c)];
    };
    std::vector<int> col_width(static_cast<size_t>(spec.columns), 0);
    std::vector<int> row_height(static_cast<size_t>(spec.rows), 0);
    std::vector<int> row_lines(static_cast<size_t>(spec.rows), 1);
    for (int r = 0; r < spec.rows; ++r) {
        for (int c = 0; c < spec.columns; ++c) {
            auto& w = col_width[static_cast<size_t>(c)];
            auto& h = row_height[static_cast<size_t>(r)];
            w = std::max(w, cell(r, c).image.width);
            h = std::max(h, cell(r, c).image.height);
            int lines = static_cast<int>(split_lines(cell(r, c).label).size());
            row_lines[static_cast<size_t>(r)] = std::max(row_lines[static_cast<size_t>(r)], lines);
        }
    }
    const int label_h = ceil_px(style.label_px);
    const int title_h = ceil_px(style.title_px);
    int grid_width = style.gap * (spec.columns - 1);
    for (int w : col_width) grid_width += w;
    int content_width = std::max(grid_width, style.min_width - 2 * style.margin);

    SheetLayout L;
    L.width = content_width + 2 * style.margin;
    int y = style.margin;
    L.title = {style.margin, y, content_width, title_h};
    y += title_h + style.gap;

    int grid_x = style.margin + (content_width - grid_width) / 2;
    for (int r = 0; r < spec.rows; ++r) {
        int x = grid_x;
        int lines = row_lines[static_cast<size_t>(r)];
        int row_label_h = lines * label_h + (lines - 1) * line_spacing;
        for (int c = 0; c < spec.columns; ++c) {
            int slot_w = col_width[static_cast<size_t>(c)];
            const Image& img = cell(r, c).image;
            L.labels.push_back({x, y, slot_w, row_label_h});
            L.images.push_back({x + (slot_w - img.width) / 2, y + row_label_h + style.label_gap,
                                img.width, img.height});
            x += slot_w + style.gap;
        }
        y += row_label_h + style.label_gap + row_height[static_cast<size_t>(r)] + style.gap;
    }
    if (spec.color_bar) {
        int bar_w = std::min(style.bar_max_width, content_width);
        int bar_x = style.margin + (content_width - bar_w) / 2;
        L.caption = Rect{style.margin, y, content_width, label_h};
        y += label_h + style.label_gap;
        L.bar = Rect{bar_x, y, bar_w, style.bar_height};
        y += style.bar_height + 6;  // the ticks hang 4 px below the bar
        L.ticks = Rect{bar_x, y, bar_w, label_h};
        y += label_h + style.gap;
    }
    L.height = y - style.gap + style.margin;
    return L;
}

Image compose_sheet(const SheetSpec& spec, const Font& font, const SheetStyle& style) {
    SheetLayout L = layout_sheet(spec, style);
    const Transfer tf = style.transfer;
    Image sheet(L.width, L.height, linear_from_display(style.background, tf));

    draw_text_in(sheet, font, spec.title, style.title_px, L.title, style.title, tf, false);
    for (size_t i = 0; i < spec.cells.size(); ++i) {
        const SheetCell& cell = spec.cells[i];
        const Rect& r = L.images[i];
        for (int y = 0; y < r.height; ++y) {
            for (int x = 0; x < r.width; ++x) sheet.at(r.x + x, r.y + y) = cell.image.at(x, y);
        }
        Rect label = L.labels[i];
        if (cell.image.width > 0) {  // over the image itself when the column is wider
            label.x = r.x;
            label.width = r.width;
        }
        draw_text_in(sheet, font, cell.label, style.label_px, label, style.text, tf, true);
    }

    if (spec.color_bar && L.bar) {
        const ColorBar& bar = *spec.color_bar;
        const Rect& b = *L.bar;
        draw_text_in(sheet, font, bar.caption, style.label_px, *L.caption, style.text, tf, true);
        for (int x = 0; x < b.width; ++x) {
            float t = (static_cast<float>(x) + 0.5f) / static_cast<float>(b.width);
            fill_rect(sheet, {b.x + x, b.y, 1, b.height}, linear_from_display(viridis(t), tf));
        }
        // Ticks at round steps for nice_ceiling's 1, 2, 2.5, 4, 5, 6, 8 x 10^k.
        double scale = static_cast<double>(bar.scale);
        double mantissa = scale / std::pow(10.0, std::floor(std::log10(scale)));
        auto near = [&](double m) { return std::abs(mantissa - m) < 1e-3; };
        int steps = near(2.0) || near(4.0) || near(8.0) ? 4 : near(6.0) ? 6 : 5;
        Color tick_color = linear_from_display(style.text, tf);
        for (int i = 0; i <= steps; ++i) {
            int tx =
                b.x + static_cast<int>(std::lround(static_cast<double>(b.width - 1) * i / steps));
            fill_rect(sheet, {tx, b.y + b.height, 1, 4}, tick_color);
            std::string text = fmt::format("{:g}", scale * i / steps);
            Font::Mask m = font.render(text, style.label_px);
            int lx = std::clamp(tx - m.width / 2, 0, std::max(0, sheet.width - m.width));
            draw_mask(sheet, m, lx, L.ticks->y, style.text, tf);
        }
    }
    return sheet;
}

}  // namespace illum::report
