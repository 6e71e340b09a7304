#include "common.h"

#include "core/error.h"
#include "core/text.h"
#include "io/load_any.h"
#include "io/scene_toml.h"
#include "io/scene_write.h"
#include "scene/limits.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <vector>

namespace illum::cli {

namespace {

/// The value as a finite number, if the whole of it is one.
std::optional<double> finite_value(const std::string& value) {
    const char* begin = value.c_str();
    char* end = nullptr;
    errno = 0;
    double x = std::strtod(begin, &end);
    if (value.empty() || end != begin + value.size() || errno == ERANGE || !std::isfinite(x)) {
        return std::nullopt;
    }
    return x;
}

}  // namespace

// Done here rather than with CLI::IsMember(..., CLI::ignore_case) as a transform, which gave
// the option no value in the sanitizer build.
CLI::Validator one_of(std::vector<std::string_view> names) {
    std::string list;
    for (std::string_view n : names) list += (list.empty() ? "" : ", ") + std::string(n);
    return CLI::Validator(
        [names, list](std::string& value) -> std::string {
            std::string lowered = ascii_lower(value);
            for (std::string_view n : names) {
                if (lowered == n) return {};
            }
            return fmt::format("\"{}\" is not one of: {}", value, list);
        },
        "{" + list + "}");
}

CLI::Validator non_negative_number() {
    return CLI::Validator(
        [](std::string& value) -> std::string {
            auto x = finite_value(value);
            if (x && *x >= 0.0) return {};
            return fmt::format("\"{}\" is not a number >= 0", value);
        },
        "NONNEGATIVE");
}

CLI::Validator finite_number() {
    return CLI::Validator(
        [](std::string& value) -> std::string {
            if (finite_value(value)) return {};
            return fmt::format("\"{}\" is not a finite number", value);
        },
        "FINITE");
}

CLI::Validator file_name() {
    return CLI::Validator(
        [](std::string& value) -> std::string { return value.empty() ? "empty file name" : ""; },
        "");
}

void add_override_options(CLI::App& cmd, SceneOverrides& o) {
    // CLI11 checks each value and names the flag in its message.
    // The scene flags' ranges are the scene file's: the reader checks them.
    cmd.add_option("--width", o.width, "Image width in pixels (overrides [image] width)")
        ->group("Scene overrides");
    cmd.add_option("--height", o.height, "Image height in pixels (overrides [image] height)")
        ->group("Scene overrides");
    add_enum_option(
        cmd, "--shading", o.shading,
        fmt::format("Shading: {} (overrides [render])", enum_choices<scene::ShadingMode>()))
        ->group("Scene overrides");
    add_enum_option(cmd, "--model", o.model,
                    fmt::format("Illumination model: {} (overrides [render])",
                                enum_choices<scene::IlluminationModel>()))
        ->group("Scene overrides");
    add_enum_option(
        cmd, "--encoding", o.encoding,
        fmt::format("PNG encoding: {} (overrides [image] encoding)", enum_choices<Encoding>()))
        ->group("Scene overrides");
    cmd.add_flag("--shadows", o.shadows,
                 "Shadow maps for every light (sets [render] shadows = true; the ray tracers "
                 "always have shadows)")
        ->group("Scene overrides");
    cmd.add_option("--aa", o.aa, "Anti-aliasing: N x N samples per pixel, box-filtered")
        ->check(CLI::Range(1, scene::max_aa))
        ->capture_default_str()
        ->group("Rendering");
    cmd.add_option("--threads", o.threads, "Worker threads; 0 = all cores")
        ->check(non_negative_number())
        ->capture_default_str()
        ->group("Rendering");
    cmd.add_option("--confine", o.confine,
                   "Refuse any file the scene or model names (meshes, textures, mtllib, glTF "
                   "buffers) that resolves, symlinks followed, outside DIR")
        ->type_name("DIR")
        ->check(CLI::ExistingDirectory)
        ->group("Input");
    cmd.add_option_function<std::string>(
           "--memory-limit",
           [&o](const std::string& value) { o.memory_limit = scene::parse_memory_size(value); },
           "Refuse, before it starts, a render estimated to need more memory than this: 4G, "
           "512M, 100k, bytes; 0 or none = no limit (default: 75% of physical memory)")
        ->check(CLI::Validator(
            [](std::string& value) -> std::string {
                if (scene::parse_memory_size(value)) return {};
                return fmt::format("\"{}\" is not a memory size such as 4G, 512M, 100k or none",
                                   value);
            },
            "SIZE"))
        ->group("Rendering");
}

void check_flags_for_renderer(const CLI::App& cmd, render::Renderer renderer) {
    using render::Renderer;
    struct FlagUse {
        const char* flag;
        std::vector<Renderer> renderers;
    };
    // The renderer-specific flags; the others (size, model, encoding, threads, ...) every
    // renderer reads.
    static const FlagUse uses[] = {
        {"--aa", {Renderer::Raster, Renderer::Whitted}},
        {"--shading", {Renderer::Raster}},
        {"--shadows", {Renderer::Raster}},
        {"--spp", {Renderer::Path}},
        {"--seed", {Renderer::Path}},
        {"--time-limit", {Renderer::Path}},
        {"--checkpoint", {Renderer::Path}},
        {"--filter", {Renderer::Path}},
        {"--exposure", {Renderer::Path}},
        {"--tonemap", {Renderer::Path}},
        {"--sampler", {Renderer::Path}},
    };
    for (const FlagUse& use : uses) {
        const CLI::Option* option = cmd.get_option_no_throw(use.flag);
        if (option == nullptr || option->count() == 0) continue;
        if (std::find(use.renderers.begin(), use.renderers.end(), renderer) !=
            use.renderers.end()) {
            continue;
        }
        std::string names;
        for (Renderer r : use.renderers) {
            names +=
                fmt::format("{}--renderer {}", names.empty() ? "" : " or ", render::to_string(r));
        }
        throw UsageError(fmt::format("{} is not used by --renderer {}: only with {}", use.flag,
                                     render::to_string(renderer), names));
    }
}

std::vector<io::KeyOverride> SceneOverrides::key_overrides() const {
    std::vector<io::KeyOverride> out;
    auto flag = [&](const char* key, std::string value, const char* name) {
        out.push_back({key, std::move(value), name});
    };
    if (width) flag("image.width", std::to_string(*width), "--width");
    if (height) flag("image.height", std::to_string(*height), "--height");
    if (shading) flag("render.shading", std::string(enum_name(*shading)), "--shading");
    if (model) flag("render.model", std::string(enum_name(*model)), "--model");
    if (encoding) flag("image.encoding", std::string(enum_name(*encoding)), "--encoding");
    if (shadows) flag("render.shadows", "true", "--shadows");
    return out;
}

scene::Scene load_scene_with_overrides(const std::filesystem::path& path, const SceneOverrides& o,
                                       scene::RenderKind kind,
                                       const std::vector<io::KeyOverride>& more) {
    const scene::MemoryBudget budget = o.budget();
    std::vector<io::KeyOverride> flags = o.key_overrides();
    flags.insert(flags.end(), more.begin(), more.end());
    // The flags' values first (exit code 2), before any memory goes into the scene.
    if (std::string problem = io::check_setting_overrides(flags); !problem.empty())
        throw UsageError(problem);
    if (o.width || o.height) {
        std::string problem =
            scene::check_image_size(o.width.value_or(1), o.height.value_or(1), o.aa);
        if (!problem.empty()) throw UsageError(fmt::format("--width/--height: {}", problem));
    }
    io::SceneLoadOptions options;
    options.confine = o.confine;
    options.memory = budget;
    options.render = kind;
    options.aa = o.aa;
    io::LoadedScene loaded = while_building(
        "loading " + path.string(), [&] { return io::load_any_scene(path, options, flags); });
    // At most max_listed_diagnostics of them, then "… and N more warnings".
    if (!loaded.warnings.empty()) fmt::print(stderr, "{}\n", format_diagnostics(loaded.warnings));
    scene::Scene scene = std::move(loaded.scene);
    if (!loaded.from_scene_file) {
        // A model file as a whole scene: say what was made up for it, in TOML that can be
        // pasted into a scene file.
        std::string toml;
        if (loaded.image_from_file) toml += io::to_toml(scene.image);
        toml += io::to_toml(scene.camera);
        for (const scene::Light& light : scene.lights) toml += io::to_toml(light);
        fmt::print(stderr, "# {} camera and {} used for {}:\n{}",
                   loaded.default_camera ? "default" : "the file's",
                   loaded.default_light ? "default light" : "the file's lights", path.string(),
                   toml);
    }
    std::string problem = scene::check_image_size(scene.image.width, scene.image.height, o.aa);
    if (!problem.empty()) throw UsageError(fmt::format("--aa {}: {}", o.aa, problem));
    // Now with the meshes and textures as loaded: mesh files may hold more than estimated.
    scene::check_memory(scene::estimate_render(scene, kind, o.aa), budget,
                        "rendering " + path.string());
    return scene;
}

void prepare_output_folder(const std::filesystem::path& out) {
    std::filesystem::path parent = out.parent_path();
    if (parent.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) {
        throw IoError(fmt::format("cannot create the folder '{}' for '{}': {}", parent.string(),
                                  out.string(), ec.message()));
    }
}

raster::RasterOptions raster_options(const SceneOverrides& o) {
    raster::RasterOptions options;
    options.aa = o.aa;
    options.threads = o.threads;
    return options;
}

}  // namespace illum::cli
