// `illum render SCENE [-o OUT] [--width W] [--height H] [--shading S] [--model M] [--aa N]
//               [--threads N] [--encoding raw|srgb]`
//
// Renders the scene with the rasterizer and writes the image (PNG or PFM by extension)
// atomically; prints one summary line to stderr.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "io/image_io.h"
#include "path_render.h"
#include "raster/rasterizer.h"
#include "trace/whitted.h"

namespace illum::cli {

namespace {

struct RenderArgs {
    std::string scene_file;
    std::string output;  ///< empty: <scene stem>.png in the current directory
    SceneOverrides overrides;
    std::string renderer = "raster";  ///< raster | whitted | path
    PathCliOptions path;              ///< --renderer path only
};

size_t triangle_count(const scene::Scene& scene) {
    size_t n = 0;
    for (const scene::Object& o : scene.objects) n += o.mesh.triangle_count();
    return n;
}

void run_render(const RenderArgs& args) {
    using clock = std::chrono::steady_clock;
    auto start = clock::now();
    const scene::RenderKind kind = args.renderer == "path"      ? scene::RenderKind::Path
                                   : args.renderer == "whitted" ? scene::RenderKind::Whitted
                                                                : scene::RenderKind::Raster;
    scene::Scene scene = load_scene_with_overrides(args.scene_file, args.overrides, kind);
    std::filesystem::path out =
        args.output.empty()
            ? std::filesystem::path(args.scene_file).stem().concat(".png")
            : std::filesystem::path(args.output);
    prepare_output_folder(out);

    if (args.renderer == "path") {
        // Progressive: writes checkpoints and the final image itself (path_render.cpp).
        while_building("path tracing (the Embree scene, the film)", [&] {
            run_path_render(scene, out, args.path, args.overrides.threads);
        });
        return;
    }
    auto render_start = clock::now();
    image::Image img;
    if (args.renderer == "whitted") {
        img = while_building("Whitted ray tracing (the Embree scene, the image)", [&] {
            return trace::render_whitted(scene, {args.overrides.threads, args.overrides.aa});
        });
    } else {
        img = while_building("rasterizing (vertex arrays, frame buffers)",
                             [&] { return raster::render(scene, raster_options(args.overrides)); });
    }
    auto render_end = clock::now();
    // Atomic: a failure here leaves any existing file at `out` untouched.
    io::write_image(img, out, scene.image.encoding);
    auto end = clock::now();

    auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
    fmt::print(stderr,
               "illum: wrote {} ({}x{}, {} triangles, {}, {} model, aa {}, {}) in "
               "{:.3f} s (render {:.3f} s)\n",
               out.string(), img.width, img.height, triangle_count(scene),
               args.renderer == "raster"
                   ? scene::to_string(scene.render.shading) + " shading"
                   : fmt::format("{} renderer, max_depth {}", args.renderer,
                                 scene.render.max_depth),
               scene::to_string(scene.render.model),
               args.overrides.aa, scene::to_string(scene.image.encoding), seconds(end - start),
               seconds(render_end - render_start));
}

}  // namespace

Command add_render_command(CLI::App& parent) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* cmd = parent.add_subcommand("render", "Render a scene file to an image");
    cmd->add_option("scene", args->scene_file, "Scene file (TOML)")->required();
    cmd->add_option("-o,--output", args->output,
                    "Output image: .png (8-bit, encoded as --encoding says) or .pfm (float); "
                    "default <scene name>.png in the current directory");
    add_override_options(*cmd, args->overrides);
    cmd->add_option("--renderer", args->renderer,
                    "raster (the rasterizer, default) or whitted (the Whitted ray tracer: "
                    "shadows, mirrors, refraction; --shading is not used) or path (the path tracer: "
                    "global illumination; .exr/.pfm linear, .png tone-mapped)")
        ->check(CLI::IsMember({"raster", "whitted", "path"}));
    add_path_options(*cmd, args->path);
    cmd->footer(
        "Flags override the scene file. The image is written to a temporary file and renamed, "
        "so a failed render never leaves a broken or clobbered output. Missing parent folders "
        "of -o are created.\n"
        "Exit codes: 0 success, 1 bad scene file or I/O error, 2 bad usage, 3 interrupted "
        "(SIGINT or SIGTERM; the whole samples done so far were written).");
    return {cmd, [args] { run_render(*args); }};
}

}  // namespace illum::cli
