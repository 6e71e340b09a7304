// What the subcommands of `illum` share: the scene-overriding flags, scene loading with
// warnings printed, the exit codes and the error that means "bad usage found after parsing".
#pragma once

#include "core/enum_names.h"
#include "core/error.h"
#include "core/text.h"
#include "io/scene_toml.h"
#include "raster/rasterizer.h"
#include "render/render.h"
#include "scene/memory.h"
#include "scene/scene.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

namespace illum::cli {

/// Exit codes: 0 success, 1 bad input (scene file, I/O), 2 bad usage.
inline constexpr int exit_ok = 0;
inline constexpr int exit_input = 1;
inline constexpr int exit_usage = 2;

/// Bad usage that only shows once the scene is known (a pixel outside the image, an image too
/// large to allocate): reported like CLI11's own errors, with exit code 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A subcommand: its CLI11 node and what to do when it was chosen.
struct Command {
    CLI::App* app = nullptr;
    std::function<void()> run;
};

/// Flags that override the scene file's [image] and [render] settings, and the raster options.
struct SceneOverrides {
    std::optional<int> width;
    std::optional<int> height;
    std::optional<scene::ShadingMode> shading;
    std::optional<scene::IlluminationModel> model;
    std::optional<Encoding> encoding;
    bool shadows = false;  ///< --shadows: render.shadows = true
    int aa = 1;
    int threads = 0;
    /// --memory-limit, in bytes (0: none); unset: the default budget (scene::memory_budget).
    std::optional<uint64_t> memory_limit;
    /// --confine DIR: files the scene names (and the files those name) must lie inside DIR.
    std::string confine;

    scene::MemoryBudget budget() const { return scene::memory_budget(memory_limit); }
    /// The scene flags as key overrides ("image.width", ...) named after their flags: the
    /// values then go through the scene-file reader's checks, as `--vary`'s and a file's do.
    std::vector<io::KeyOverride> key_overrides() const;
};

/// CLI11 checks of a number (before it is converted) whose messages quote the value: ">= 0"
/// refuses nan too; CLI::NonNegativeNumber took "nan" and printed its bound, DBL_MAX, in full.
CLI::Validator non_negative_number();
CLI::Validator finite_number();
/// Refuses an empty file name (-o "" would otherwise mean the default output).
CLI::Validator file_name();
/// Accepts any of `names`, in any case, and lists them otherwise.
CLI::Validator one_of(std::vector<std::string_view> names);

/// An option whose value is one of E's names (core/enum_names.h), in any case, stored in `out`;
/// the help shows the names and the default.
template <NamedEnum E>
CLI::Option* add_enum_option(CLI::App& cmd, const std::string& flag, E& out,
                             const std::string& description) {
    return cmd
        .add_option_function<std::string>(
            flag, [&out](const std::string& value) { out = *parse_enum<E>(ascii_lower(value)); },
            description)
        ->check(one_of(enum_names<E>()))
        ->default_str(std::string(enum_name(out)));
}
/// The same for an optional setting (unset: the scene file's value).
template <NamedEnum E>
CLI::Option* add_enum_option(CLI::App& cmd, const std::string& flag, std::optional<E>& out,
                             const std::string& description) {
    return cmd
        .add_option_function<std::string>(
            flag, [&out](const std::string& value) { out = *parse_enum<E>(ascii_lower(value)); },
            description)
        ->check(one_of(enum_names<E>()));
}

/// Adds --width --height --shading --model --aa --threads --encoding --confine --memory-limit
/// to `cmd`. The scene flags' values are checked by the scene reader (load_scene_with_overrides);
/// the others' by CLI11 (aa in [1, 16]; threads >= 0; --confine an existing folder; a memory
/// size).
void add_override_options(CLI::App& cmd, SceneOverrides& overrides);

/// Refuses (UsageError) a flag on `cmd`'s command line that `renderer` does not read, naming
/// the renderers that do: `illum render s.toml --tonemap aces` would otherwise write the same
/// image as without it. (Scene keys are not checked: one scene file serves every renderer.)
void check_flags_for_renderer(const CLI::App& cmd, render::Renderer renderer);

/// Loads the scene (warnings to stderr) with the scene flags set as key overrides. Throws
/// UsageError, before any file is read, when a flag's value is one no scene may have (the
/// reader's message), InputError or IoError from the loader, UsageError when the image would
/// be too large to render with --aa, and
/// scene::MemoryLimitError, before the scene's meshes and textures are built, when rendering it
/// with `kind` would exceed the memory budget.
/// `more`: further flags as key overrides (the path tracer's), set after the scene flags.
scene::Scene load_scene_with_overrides(const std::filesystem::path& path,
                                       const SceneOverrides& overrides,
                                       scene::RenderKind kind = scene::RenderKind::Raster,
                                       const std::vector<io::KeyOverride>& more = {});

/// Runs `f`, turning a std::bad_alloc into illum::OutOfMemory("out of memory while WHAT"), so that
/// the user learns which stage ran out (main() prints it, exit code 1).
template <class F>
auto while_building(const std::string& what, F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const std::bad_alloc&) {
        throw OutOfMemory("out of memory while " + what +
                          "; lower the resolution or the scene's detail, or set --memory-limit "
                          "so that such a render is refused before it starts");
    }
}

raster::RasterOptions raster_options(const SceneOverrides& overrides);

/// Makes `out`'s missing parent folders (as `mkdir -p`), before any render time is spent, so
/// that `-o renders/new/x.png` works. Throws IoError naming the folder and the reason.
void prepare_output_folder(const std::filesystem::path& out);

}  // namespace illum::cli
