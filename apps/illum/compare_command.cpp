// `illum compare SCENE --vary KEY=V1,V2,... [--vary KEY2=...] [--diff] [-o OUT] [overrides]`
//
// Renders the scene once per value (the cartesian product of two --vary: rows = the first key,
// columns = the second), lays the renders out in a labelled grid (report/sheet.h) and writes one
// image, atomically, with the scene's encoding. --diff adds under each render a heat map of its
// difference from the first, with a colour bar.
#include "commands.h"
#include "core/error.h"
#include "core/text.h"
#include "image/metrics.h"
#include "interrupt.h"
#include "io/font.h"
#include "io/image_io.h"
#include "io/load_any.h"
#include "io/scene_toml.h"
#include "raster/rasterizer.h"
#include "report/sheet.h"
#include "scene/limits.h"
#include "scene/memory.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace illum::cli {

namespace {

struct CompareArgs {
    std::string scene_file;
    std::vector<std::string> vary;
    bool diff = false;
    std::string output;  ///< empty: <scene stem>-compare.png in the current directory
    std::string font = io::default_font_path;
    std::string title;
    SceneOverrides overrides;
};

/// One --vary: the key and its values, as typed.
struct Variation {
    std::string key;
    std::vector<std::string> values;
};

/// Splits "a,[1,2],\"x,y\"" at the commas outside brackets, braces and quotes.
std::vector<std::string> split_values(const std::string& text) {
    std::vector<std::string> out;
    std::string current;
    int depth = 0;
    char quote = 0;
    for (char c : text) {
        if (quote) {
            if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
            quote = c;
        } else if (c == '[' || c == '{') {
            ++depth;
        } else if (c == ']' || c == '}') {
            --depth;
        } else if (c == ',' && depth == 0) {
            out.push_back(current);
            current.clear();
            continue;
        }
        current += c;
    }
    out.push_back(current);
    for (std::string& v : out) {
        size_t b = v.find_first_not_of(" \t"), e = v.find_last_not_of(" \t");
        v = b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
    }
    return out;
}

Variation parse_vary(const std::string& arg) {
    size_t eq = arg.find('=');
    if (eq == std::string::npos) {
        throw UsageError(
            fmt::format("--vary \"{}\": expected KEY=V1,V2,... (for example "
                        "shading=flat,gouraud,phong)",
                        arg));
    }
    Variation v;
    v.key = arg.substr(0, eq);
    v.key.erase(0, v.key.find_first_not_of(" \t"));
    v.key.erase(v.key.find_last_not_of(" \t") + 1);
    if (std::string problem = io::check_override_key(v.key); !problem.empty()) {
        throw UsageError(fmt::format("--vary {}: {}", arg, problem));
    }
    v.values = split_values(arg.substr(eq + 1));
    for (const std::string& value : v.values) {
        if (value.empty()) {
            throw UsageError(fmt::format("--vary {}: empty value in the list", arg));
        }
    }
    return v;
}

report::Transfer transfer_of(Encoding e) {
    return e == Encoding::Srgb ? report::Transfer::Srgb : report::Transfer::Linear;
}

/// The same file as `from` would show it, as a linear value for a sheet encoded with `to`.
image::Image reencode(const image::Image& img, report::Transfer from, report::Transfer to) {
    if (from == to) return img;
    image::Image out = img;
    for (Color& c : out.pixels) {
        c = report::linear_from_display(report::display_from_linear(c, from), to);
    }
    return out;
}

struct Cell {
    std::string label;     ///< one line per key
    std::string one_line;  ///< the same, comma-separated
    scene::Scene scene;
    image::Image image;
};

/// The sheet's shape: `rows` x `cols` renders, one value of each --vary key per cell.
struct Grid {
    size_t rows = 1;
    size_t cols = 1;
    size_t size() const { return rows * cols; }
};

/// Reads every variant (the flags' overrides, then its --vary values) before any is rendered,
/// so that all bad values are reported at once, each with the whole memory estimate checked:
/// the cells so far, and the rest as the largest of them.
std::vector<Cell> load_cells(const CompareArgs& args, const std::string& text,
                             const std::vector<Variation>& vary, const Grid& grid,
                             const std::vector<io::KeyOverride>& base) {
    const SceneOverrides& o = args.overrides;
    const std::filesystem::path scene_path = args.scene_file;
    const scene::MemoryBudget budget = o.budget();
    scene::MemoryEstimate held;
    io::SceneLoadOptions load;
    load.confine = o.confine;
    load.memory = budget;
    load.render = scene::RenderKind::Raster;
    load.aa = o.aa;
    std::vector<Cell> cells;
    std::set<std::string> warned;
    std::vector<Diagnostic> errors;
    for (size_t r = 0; r < grid.rows; ++r) {
        for (size_t c = 0; c < grid.cols; ++c) {
            std::vector<io::KeyOverride> overrides = base;
            std::string label, one_line;
            for (size_t k = 0; k < vary.size(); ++k) {
                const std::string& value = vary[k].values[k + 1 == vary.size() ? c : r];
                overrides.push_back({vary[k].key, value, "--vary"});
                label += fmt::format("{}{} = {}", label.empty() ? "" : "\n", vary[k].key, value);
                one_line +=
                    fmt::format("{}{} = {}", one_line.empty() ? "" : ", ", vary[k].key, value);
            }
            std::vector<Diagnostic> warnings;
            try {
                Cell cell;
                cell.label = label;
                cell.one_line = one_line;
                cell.scene =
                    io::parse_scene_with(text, scene_path.string(), scene_path.parent_path(),
                                         overrides, &warnings, load);
                // What this cell keeps (its meshes, textures and image, the image's copy in the
                // sheet, with --diff its heat map) until the sheet is written.
                uint64_t image = scene::frame_bytes(
                    scene::RenderKind::Whitted, cell.scene.image.width, cell.scene.image.height, 1);
                held.add(fmt::format("render {} ({}; {} x {})", cells.size() + 1, cut(one_line),
                                     cell.scene.image.width, cell.scene.image.height),
                         scene::estimate_render(cell.scene, scene::RenderKind::None).total +
                             image * (args.diff ? 3 : 2));
                const uint64_t later = grid.size() - cells.size() - 1;
                const scene::Scene& first = cells.empty() ? cell.scene : cells.front().scene;
                scene::MemoryEstimate all = held;
                if (later > 0) {
                    all.add(fmt::format("the {} renders not loaded yet", later),
                            held.largest.front().bytes * later);
                }
                scene::add_render_items(all, scene::RenderKind::Raster, {}, {}, 0,
                                        first.image.width, first.image.height, o.aa);
                scene::check_memory(all, budget, "the comparison sheet");
                cells.push_back(std::move(cell));
            } catch (const InputError& e) {
                for (const Diagnostic& d : e.diagnostics()) {
                    // The same file error comes back for every variant; report it once.
                    if (warned.insert(d.to_string()).second) errors.push_back(d);
                }
            }
            for (const Diagnostic& w : warnings) {
                if (warned.insert(w.to_string()).second) fmt::print(stderr, "{}\n", w.to_string());
            }
        }
    }
    if (!errors.empty()) throw InputError(std::move(errors));
    return cells;
}

/// Refuses (UsageError), before anything is rendered, a cell too large for --aa or a sheet
/// too large to be an image: its size comes from the layout of cells of these sizes.
void check_sizes(const std::vector<Cell>& cells, const Grid& grid, bool diff, int aa) {
    for (const Cell& cell : cells) {
        std::string problem =
            scene::check_image_size(cell.scene.image.width, cell.scene.image.height, aa);
        if (!problem.empty()) throw UsageError(fmt::format("{}: {}", cell.one_line, problem));
    }
    report::SheetSpec shape;
    shape.columns = static_cast<int>(grid.cols);
    shape.rows = static_cast<int>(grid.rows * (diff ? 2 : 1));
    for (size_t r = 0; r < grid.rows; ++r) {
        for (int pass = 0; pass < (diff ? 2 : 1); ++pass) {
            for (size_t c = 0; c < grid.cols; ++c) {
                report::SheetCell cell;
                cell.image.width = cells[r * grid.cols + c].scene.image.width;
                cell.image.height = cells[r * grid.cols + c].scene.image.height;
                cell.label = pass == 0 ? cells[r * grid.cols + c].label : "x";
                shape.cells.push_back(std::move(cell));
            }
        }
    }
    report::SheetLayout layout = report::layout_sheet(shape);
    std::string problem = scene::check_image_size(layout.width, layout.height);
    if (!problem.empty()) {
        throw UsageError(
            fmt::format("--vary: the sheet of {} renders would be {}", cells.size(), problem));
    }
}

/// Renders every cell with the rasterizer, converted to `transfer`. Ctrl-C or SIGTERM stops
/// the renders; the sheet is not written.
void render_cells(std::vector<Cell>& cells, const SceneOverrides& o, report::Transfer transfer) {
    raster::Rasterizer rasterizer;
    InterruptGuard interrupt;
    raster::RasterOptions options = raster_options(o);
    options.stop = InterruptGuard::flag();
    for (Cell& cell : cells) {
        cell.image = reencode(rasterizer.render(cell.scene, options),
                              transfer_of(cell.scene.image.encoding), transfer);
        if (InterruptGuard::signal_number() != 0) {
            throw Interrupted(
                fmt::format("interrupted by {} before the sheet was complete; "
                            "nothing written",
                            signal_name(InterruptGuard::signal_number())));
        }
    }
}

/// The sheet: the title, the renders (moved out of `cells`) with their labels, and with --diff
/// a row of heat maps under each row against the first cell. `worst`: the largest difference.
report::SheetSpec sheet_spec(std::vector<Cell>& cells, const std::vector<Variation>& vary,
                             const CompareArgs& args, const Grid& grid, report::Transfer transfer,
                             double& worst) {
    report::SheetSpec spec;
    spec.columns = static_cast<int>(grid.cols);
    if (!args.title.empty()) {
        spec.title = args.title;
    } else {
        spec.title = std::filesystem::path(args.scene_file).filename().string();
        for (const Variation& v : vary) {
            std::string list;
            for (const std::string& value : v.values) list += (list.empty() ? "" : ", ") + value;
            spec.title += fmt::format("{} {}: {}", &v == &vary[0] ? "   " : ";  ", v.key, list);
        }
    }
    std::vector<double> errors_max(cells.size(), 0.0);
    worst = 0.0;
    bool any_heat_map = false;
    if (args.diff) {
        for (size_t i = 1; i < cells.size(); ++i) {
            const image::Image& a = cells[i].image;
            const image::Image& b = cells[0].image;
            if (a.width != b.width || a.height != b.height) continue;
            errors_max[i] = image::max_error(a, b);
            any_heat_map = true;
            worst = std::max(worst, errors_max[i]);
        }
    }
    const float scale = report::nice_ceiling(static_cast<float>(worst));
    for (size_t r = 0; r < grid.rows; ++r) {
        for (size_t c = 0; c < grid.cols; ++c) {
            Cell& cell = cells[r * grid.cols + c];
            spec.cells.push_back({std::move(cell.image), cell.label});
        }
        if (!args.diff) continue;
        for (size_t c = 0; c < grid.cols; ++c) {
            size_t i = r * grid.cols + c;
            report::SheetCell heat;
            if (i > 0) {
                const image::Image& img = spec.cells[(2 * r) * grid.cols + c].image;
                const image::Image& first = spec.cells[0].image;
                if (img.width == first.width && img.height == first.height) {
                    heat.image = report::heat_map(img, first, scale, transfer);
                    heat.label = fmt::format("difference: max {:.3g}", errors_max[i]);
                } else {
                    heat.label = "(size differs from the first)";
                }
            }
            spec.cells.push_back(std::move(heat));
        }
    }
    spec.rows = static_cast<int>(spec.cells.size() / grid.cols);
    if (any_heat_map) {
        spec.color_bar = report::ColorBar{
            scale, "|cell \u2212 first cell|: largest channel difference (linear)"};
    }
    return spec;
}

void run_compare(const CompareArgs& args) {
    using clock = std::chrono::steady_clock;
    auto start = clock::now();
    std::vector<Variation> vary;
    for (const std::string& a : args.vary) vary.push_back(parse_vary(a));
    if (vary.size() > 2) {
        throw UsageError(
            fmt::format("--vary given {} times; a sheet has rows and columns, so at "
                        "most 2",
                        vary.size()));
    }
    if (vary.size() == 2 && vary[0].key == vary[1].key) {
        throw UsageError(fmt::format("--vary {} given twice", vary[0].key));
    }
    std::filesystem::path scene_path = args.scene_file;
    std::filesystem::path out =
        args.output.empty() ? std::filesystem::path(scene_path.stem().string() + "-compare.png")
                            : std::filesystem::path(args.output);
    prepare_output_folder(out);
    // Before rendering, so that a missing or broken font fails fast.
    report::Font font(io::load_font(args.font));

    // The render flags become overrides too, applied before --vary so that --vary wins.
    const SceneOverrides& o = args.overrides;
    const std::vector<io::KeyOverride> base = o.key_overrides();
    if (std::string problem = io::check_setting_overrides(base); !problem.empty())
        throw UsageError(problem);

    const std::string text = io::read_scene_text(scene_path);
    // One key: one row. Two keys: rows = the first, columns = the second.
    Grid grid;
    grid.rows = vary.size() == 2 ? vary[0].values.size() : 1;
    grid.cols = vary.back().values.size();
    if (grid.size() > static_cast<size_t>(scene::max_compare_renders)) {
        throw UsageError(fmt::format("--vary: {} x {} = {} renders; a sheet holds at most {}",
                                     grid.rows, grid.cols, grid.size(),
                                     scene::max_compare_renders));
    }
    std::vector<Cell> cells = load_cells(args, text, vary, grid, base);
    check_sizes(cells, grid, args.diff, o.aa);

    // The sheet is encoded as the first render would be; a cell encoded otherwise (--vary
    // encoding=...) is converted so that it shows as its own file would.
    const Encoding encoding = cells[0].scene.image.encoding;
    const report::Transfer transfer = transfer_of(encoding);
    auto render_start = clock::now();
    render_cells(cells, o, transfer);
    auto render_end = clock::now();

    double worst = 0.0;
    report::SheetSpec spec = sheet_spec(cells, vary, args, grid, transfer, worst);
    report::SheetStyle style;
    style.transfer = transfer;
    image::Image sheet = report::compose_sheet(spec, font, style);
    io::write_image(sheet, out, encoding);
    auto end = clock::now();

    auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
    fmt::print(stderr, "illum: wrote {} ({}x{}, {} render{}{}, {}) in {:.3f} s (render {:.3f} s)\n",
               out.string(), sheet.width, sheet.height, cells.size(), cells.size() == 1 ? "" : "s",
               args.diff ? fmt::format(", largest difference {:.3g}", worst) : "",
               scene::to_string(encoding), seconds(end - start),
               seconds(render_end - render_start));
}

}  // namespace

Command add_compare_command(CLI::App& parent) {
    auto args = std::make_shared<CompareArgs>();
    CLI::App* cmd = parent.add_subcommand(
        "compare", "Render a scene under several settings into one labelled comparison sheet");
    cmd->add_option("scene", args->scene_file, "Scene file (TOML)")->required();
    cmd->add_option("--vary", args->vary,
                    "KEY=V1,V2,...: render once per value. KEY is a dotted path into the scene "
                    "file (render.shading, material.gold.shininess, light[0].position) or a bare "
                    "key set everywhere it applies (shading, model, shininess, width, ...). "
                    "Values are TOML (3, [1,0,0], \"flat\"; a bare word is a string). Give it "
                    "twice for rows x columns")
        ->required()
        ->expected(1)
        ->take_all();
    cmd->add_flag("--diff", args->diff,
                  "Add a heat map of each render's difference from the first, with a colour bar");
    cmd->add_option("-o,--output", args->output,
                    "Output image: .png (encoded as the scene says) or .pfm (linear float); "
                    "default <scene name>-compare.png in the current directory")
        ->check(file_name());
    cmd->add_option("--font", args->font, "TrueType font for the labels")->capture_default_str();
    cmd->add_option("--title", args->title, "Title of the sheet (default: the file and keys)");
    add_override_options(*cmd, args->overrides);
    cmd->footer(
        "Example: illum compare examples/lecture/phong.toml --vary shading=flat,gouraud,phong "
        "-o sheet.png\n"
        "Flags override the scene file; --vary overrides them. Exit codes: 0 success, 1 bad "
        "scene file, bad value or I/O error, 2 bad usage, 3 interrupted (SIGINT or SIGTERM; "
        "nothing written).");
    return {cmd, [args] { run_compare(*args); }};
}

}  // namespace illum::cli
