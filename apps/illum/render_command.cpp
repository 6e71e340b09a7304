// `illum render SCENE [-o OUT] [--width W] [--height H] [--shading S] [--model M] [--aa N]
//               [--threads N] [--encoding raw|srgb]`
//
// Renders the scene with the rasterizer and writes the image (PNG or PFM by extension)
// atomically; prints one summary line to stderr. SIGINT or SIGTERM stops a raster or Whitted
// render within a tile and writes nothing (exit 3; the path tracer keeps its whole samples).
#include "commands.h"
#include "interrupt.h"
#include "io/image_io.h"
#include "path_render.h"
#include "render/render.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace illum::cli {

namespace {

struct RenderArgs {
    std::string scene_file;
    std::string output;  ///< empty: <scene stem>.png in the current directory
    SceneOverrides overrides;
    render::Renderer renderer = render::Renderer::Raster;
    PathCliOptions path;  ///< --renderer path only
};

size_t triangle_count(const scene::Scene& scene) {
    size_t n = 0;
    for (const scene::Object& o : scene.objects) n += o.mesh.triangle_count();
    return n;
}

void run_render(const RenderArgs& args) {
    using clock = std::chrono::steady_clock;
    auto start = clock::now();
    if (!args.path.resume.empty() && args.renderer != render::Renderer::Path)
        throw UsageError("--resume continues a path tracer's render state: add --renderer path");
    const bool path = args.renderer == render::Renderer::Path;
    scene::Scene scene = load_scene_with_overrides(
        args.scene_file, args.overrides, render::render_kind(args.renderer),
        path ? args.path.key_overrides() : std::vector<io::KeyOverride>{});
    std::filesystem::path out = args.output.empty()
                                    ? std::filesystem::path(args.scene_file).stem().concat(".png")
                                    : std::filesystem::path(args.output);
    prepare_output_folder(out);

    if (args.renderer == render::Renderer::Path) {
        // Progressive: writes checkpoints and the final image itself (path_render.cpp).
        while_building("path tracing (the Embree scene, the film)",
                       [&] { run_path_render(scene, out, args.path, args.overrides.threads); });
        return;
    }
    // Not progressive: an interrupted render has no whole image, so it writes nothing and any
    // existing file at `out` stays as it was. A signal during the write lets it finish.
    InterruptGuard interrupt;
    render::RenderOptions options;
    options.threads = args.overrides.threads;
    options.aa = args.overrides.aa;
    options.stop = InterruptGuard::flag();
    render::RenderResult result =
        while_building(args.renderer == render::Renderer::Whitted
                           ? "Whitted ray tracing (the Embree scene, the image)"
                           : "rasterizing (vertex arrays, frame buffers)",
                       [&] { return render::render(scene, args.renderer, std::move(options)); });
    const image::Image& img = result.image;
    const trace::WhittedStats& whitted = result.whitted;
    if (InterruptGuard::signal_number() != 0) {
        throw Interrupted(
            fmt::format("interrupted by {} before the image was complete; nothing "
                        "written",
                        signal_name(InterruptGuard::signal_number())));
    }
    // Atomic: a failure here leaves any existing file at `out` untouched.
    io::write_image(img, out, scene.image.encoding);
    auto end = clock::now();

    auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
    fmt::print(stderr,
               "illum: wrote {} ({}x{}, {} triangles, {}, {} model, aa {}, {}) in "
               "{:.3f} s (render {:.3f} s){}\n",
               out.string(), img.width, img.height, triangle_count(scene),
               args.renderer == render::Renderer::Raster
                   ? scene::to_string(scene.render.shading) + " shading"
                   : fmt::format("{} renderer, max_depth {}", render::to_string(args.renderer),
                                 scene.render.max_depth),
               scene::to_string(scene.render.model), args.overrides.aa,
               scene::to_string(scene.image.encoding), seconds(end - start), result.seconds,
               // The pixels where the budget cut branches of non-negligible weight may show it.
               whitted.pruned_by_budget == 0
                   ? ""
                   : fmt::format("; {} branches pruned by the ray budget ({} reflected and "
                                 "refracted rays per camera sample)",
                                 whitted.pruned_by_budget, trace::WhittedLimits{}.ray_budget));
}

}  // namespace

Command add_render_command(CLI::App& parent) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* cmd = parent.add_subcommand("render", "Render a scene file to an image");
    cmd->add_option("scene", args->scene_file, "Scene file (TOML)")->required();
    cmd->add_option("-o,--output", args->output,
                    "Output image: .png (8-bit, encoded as --encoding says) or .pfm (float); "
                    "default <scene name>.png in the current directory")
        ->check(file_name());
    add_override_options(*cmd, args->overrides);
    add_enum_option(*cmd, "--renderer", args->renderer,
                    "raster (the rasterizer, default) or whitted (the Whitted ray tracer: "
                    "shadows, mirrors, refraction; --shading is not used) or path (the path "
                    "tracer: global illumination; .exr/.pfm linear, .png tone-mapped)");
    add_path_options(*cmd, args->path);
    cmd->footer(
        "Flags override the scene file. The image is written to a temporary file, fsynced and "
        "renamed, so a failed render never leaves a broken or clobbered output. Missing parent "
        "folders of -o are created; a symbolic link is written through (its target is "
        "replaced); a FIFO or device (/dev/stdout, /dev/null) is written into.\n"
        "Exit codes: 0 success, 1 bad scene file or I/O error, 2 bad usage, 3 interrupted "
        "(SIGINT or SIGTERM; the path tracer writes the whole samples done so far, with its "
        "render state OUT.illum-state for --resume; the rasterizer and the Whitted tracer "
        "write nothing).");
    return {cmd, [args, cmd] {
                check_flags_for_renderer(*cmd, args->renderer);
                run_render(*args);
            }};
}

}  // namespace illum::cli
