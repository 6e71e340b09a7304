// The interactive viewer: a GLFW window with the scene drawn by GlRenderer, Dear ImGui panels
// (file, render settings, per-term switches, lights, materials, objects, "render this view"),
// an orbit / pan / zoom camera, drag and drop of files, and errors shown in the window.
#pragma once

#include "render/render.h"
#include "scene/memory.h"

#include <optional>
#include <string>

namespace illum::view {

struct AppOptions {
    std::string scene_path;  ///< may be empty: an empty scene until a file is opened
    std::string shader_dir;  ///< empty: the built-in shaders
    int width = 1280;
    int height = 720;
    /// For documentation and tests: after this many frames, write the whole window (panels
    /// included) to `ui_screenshot` and exit.
    int frames = 0;
    std::string ui_screenshot;
    /// Start "render this view" with this renderer on the first frame (unset: none).
    std::optional<render::Renderer> offline;
    bool open_panels = false;  ///< open the Lights panel and light 0 (for screenshots)
    /// Scenes opened and views rendered are refused beyond this (as `illum --memory-limit`).
    scene::MemoryBudget memory = scene::memory_budget(std::nullopt);
};

/// Runs until the window is closed; returns the process exit code. Throws NoContextError when
/// no window with OpenGL 3.3 can be made.
int run_viewer(const AppOptions& options);

}  // namespace illum::view
