// An OpenGL 3.3 core profile context for the viewer: a GLFW window (on a desktop, or hidden
// for headless screenshots under Xvfb), or, where no display exists, an EGL surfaceless
// context (EGL_MESA_platform_surfaceless) that renders only into framebuffer objects.
// Functions are loaded with libepoxy, which dispatches to whichever (GLX or EGL) context is
// current.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

struct GLFWwindow;

namespace illum::view {

/// No OpenGL 3.3 core context could be made; what() says why (every attempt's reason).
class NoContextError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class ContextKind { GlfwWindow, EglSurfaceless };

struct ContextOptions {
    int width = 1280;
    int height = 720;
    bool visible = true;  ///< false: a hidden window (headless screenshots under Xvfb)
    std::string title = "illum-view";
};

class GlContext {
public:
    /// A GLFW window with a 3.3 core context. Throws NoContextError (no display, no 3.3).
    static std::unique_ptr<GlContext> window(const ContextOptions& options);
    /// An EGL surfaceless 3.3 core context (no window, no default framebuffer). Throws
    /// NoContextError.
    static std::unique_ptr<GlContext> surfaceless();
    /// For one offscreen frame: a hidden GLFW window when a display answers, else EGL
    /// surfaceless. Throws NoContextError with both reasons when neither works.
    static std::unique_ptr<GlContext> headless();

    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    void make_current();
    ContextKind kind() const { return m_kind; }
    /// The window, or nullptr for EGL.
    GLFWwindow* glfw_window() const { return m_window; }
    /// "llvmpipe (LLVM 15.0.6, 256 bits); 4.5 (Core Profile) Mesa 22.3.6; EGL surfaceless"
    std::string describe() const;

private:
    GlContext() = default;
    ContextKind m_kind = ContextKind::GlfwWindow;
    GLFWwindow* m_window = nullptr;
    void* m_egl_display = nullptr;
    void* m_egl_context = nullptr;
};

}  // namespace illum::view
