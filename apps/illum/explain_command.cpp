// `illum explain SCENE --pixel X,Y [--json] [overrides]`
//
// For one pixel: the object and triangle hit, the point, the interpolated normal, the view
// vector, the material, and per light l, r or h, n·l, the attenuation and spot factors, the
// ambient, diffuse and specular terms, and the total: the lecture's equation filled in with
// numbers, or the same as one JSON object.
#include "commands.h"
#include "raster/explain.h"
#include "render/render.h"
#include "report/explain_report.h"
#include "report/whitted_report.h"
#include "trace/whitted.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

namespace illum::cli {

namespace {

struct ExplainArgs {
    std::string scene_file;
    std::string pixel;  ///< "X,Y", checked by pixel_validator
    bool json = false;
    SceneOverrides overrides;
    render::Renderer renderer = render::Renderer::Raster;  ///< raster or whitted
};

struct PixelXY {
    int x = 0, y = 0;
};

bool parse_int(std::string_view s, int& out) {
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty();
}

std::optional<PixelXY> parse_pixel(const std::string& text) {
    size_t comma = text.find(',');
    if (comma == std::string::npos) return std::nullopt;
    PixelXY p;
    std::string_view s(text);
    if (!parse_int(s.substr(0, comma), p.x) || !parse_int(s.substr(comma + 1), p.y)) {
        return std::nullopt;
    }
    if (p.x < 0 || p.y < 0) return std::nullopt;
    return p;
}

const CLI::Validator pixel_validator(
    [](std::string& value) -> std::string {
        if (parse_pixel(value)) return "";
        return "expected X,Y: two non-negative integers separated by a comma, e.g. 320,240";
    },
    "X,Y", "PIXEL");

void run_explain(const ExplainArgs& args) {
    if (args.renderer == render::Renderer::Path) {
        // Checked here, not by the option's validator, so that the message can say why.
        throw UsageError(
            "--renderer path: explain follows one pixel through the raster or "
            "whitted renderer; a path-traced pixel is a mean of random paths");
    }
    scene::Scene scene = load_scene_with_overrides(args.scene_file, args.overrides,
                                                   render::render_kind(args.renderer));
    PixelXY p = *parse_pixel(args.pixel);
    if (p.x >= scene.image.width || p.y >= scene.image.height) {
        throw UsageError(fmt::format(
            "--pixel {},{} is outside the {}x{} image (x in [0, {}], y in [0, {}])", p.x, p.y,
            scene.image.width, scene.image.height, scene.image.width - 1, scene.image.height - 1));
    }
    if (args.renderer == render::Renderer::Whitted) {
        trace::WhittedExplanation w = trace::explain_whitted(scene, p.x, p.y);
        fmt::print("{}", args.json ? report::whitted_explain_json(w, scene)
                                   : report::whitted_explain_text(w, scene));
        return;
    }
    raster::ExplainResult r =
        raster::explain_pixel(scene, p.x, p.y, raster_options(args.overrides));
    std::string report = args.json
                             ? report::explain_json(r, scene)
                             : report::explain_text(r, scene, {args.scene_file, args.overrides.aa});
    fmt::print("{}", report);
}

}  // namespace

Command add_explain_command(CLI::App& parent) {
    auto args = std::make_shared<ExplainArgs>();
    CLI::App* cmd = parent.add_subcommand(
        "explain", "Show how one pixel's colour is computed: the equation filled in with numbers");
    cmd->add_option("scene", args->scene_file, "Scene file (TOML)")->required();
    cmd->add_option("--pixel", args->pixel, "The pixel to explain: X,Y (0,0 = top left)")
        ->required()
        ->check(pixel_validator);
    cmd->add_flag("--json", args->json, "Print one JSON object instead of the text report");
    add_override_options(*cmd, args->overrides);
    add_enum_option(*cmd, "--renderer", args->renderer,
                    "raster (default) or whitted: for whitted, the ray tree of the pixel "
                    "centre (per light the shadow test and the terms, the reflected and "
                    "refracted rays with their Fresnel weights)");
    cmd->footer(
        "The report follows the rasterizer exactly: for flat shading the single evaluation per "
        "triangle, for gouraud the three vertex evaluations and their blend, for phong the "
        "evaluation at the pixel. With --aa N it explains the sample at the pixel centre.\n"
        "A pixel showing the background says so (JSON: \"hit\": false) and exits 0.\n"
        "Exit codes: 0 success, 1 bad scene file or I/O error, 2 bad usage (also a pixel "
        "outside the image).");
    return {cmd, [args, cmd] {
                if (args->renderer != render::Renderer::Path) {
                    check_flags_for_renderer(*cmd, args->renderer);
                }
                run_explain(*args);
            }};
}

}  // namespace illum::cli
