#include "gl_context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
// After epoxy: GLFW must not include its own GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <string>

namespace illum::view {

namespace {

std::string g_glfw_error;  // the last GLFW error message, for NoContextError

void glfw_error(int code, const char* message) {
    g_glfw_error = "GLFW error " + std::to_string(code) + ": " + (message ? message : "");
}

// glfwInit once per process. glfwTerminate is never called: it unloads libGL and Mesa's driver,
// after which LeakSanitizer can no longer name (and suppress) Mesa's own allocations; the
// process ending closes the display connection anyway.
bool g_glfw_initialised = false;

std::string egl_error_name(EGLint e) {
    switch (e) {
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        default: return "EGL error " + std::to_string(e);
    }
}

/// OpenGL 3.3 or later, read from the context itself (a driver may hand out less).
void check_version(const char* how) {
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor < 33) {
        throw NoContextError(std::string(how) + ": the context is OpenGL " + std::to_string(major) +
                             "." + std::to_string(minor) + "; illum-view needs 3.3 core");
    }
}

}  // namespace

std::unique_ptr<GlContext> GlContext::window(const ContextOptions& o) {
    glfwSetErrorCallback(glfw_error);
    if (!g_glfw_initialised) {
        if (!glfwInit()) throw NoContextError("cannot start GLFW (no display?): " + g_glfw_error);
        g_glfw_initialised = true;
    }
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_VISIBLE, o.visible ? GLFW_TRUE : GLFW_FALSE);
    GLFWwindow* w = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
    if (w == nullptr) {
        std::string why = g_glfw_error;
        throw NoContextError("cannot create an OpenGL 3.3 core window: " + why);
    }
    std::unique_ptr<GlContext> c(new GlContext);
    c->m_kind = ContextKind::GlfwWindow;
    c->m_window = w;
    c->make_current();
    check_version("GLFW");
    return c;
}

std::unique_ptr<GlContext> GlContext::surfaceless() {
    if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
        throw NoContextError(
            "EGL has no EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 "
            "installed?)");
    }
    EGLDisplay dpy =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) {
        throw NoContextError("cannot initialise the EGL surfaceless display: " +
                             egl_error_name(eglGetError()));
    }
    auto fail = [&](const std::string& what) -> NoContextError {
        std::string why = what + ": " + egl_error_name(eglGetError());
        eglTerminate(dpy);
        return NoContextError("EGL surfaceless: " + why);
    };
    if (!eglBindAPI(EGL_OPENGL_API)) throw fail("eglBindAPI(EGL_OPENGL_API)");
    EGLConfig config = nullptr;
    if (!epoxy_has_egl_extension(dpy, "EGL_KHR_no_config_context")) {
        const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLint n = 0;
        if (!eglChooseConfig(dpy, attribs, &config, 1, &n) || n == 0) {
            throw fail("no EGL config for desktop OpenGL");
        }
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                      3,
                                      EGL_CONTEXT_MINOR_VERSION,
                                      3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, context_attribs);
    if (ctx == EGL_NO_CONTEXT) throw fail("cannot create an OpenGL 3.3 core context");
    std::unique_ptr<GlContext> c(new GlContext);
    c->m_kind = ContextKind::EglSurfaceless;
    c->m_egl_display = dpy;
    c->m_egl_context = ctx;
    if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
        throw fail("eglMakeCurrent without a surface");  // c's destructor frees the context
    }
    check_version("EGL surfaceless");
    return c;
}

std::unique_ptr<GlContext> GlContext::headless() {
    std::string glfw_reason;
    if (const char* d = std::getenv("DISPLAY"); d != nullptr && *d != '\0') {
        try {
            ContextOptions o;
            o.width = 64;
            o.height = 64;
            o.visible = false;
            return window(o);
        } catch (const NoContextError& e) {
            glfw_reason = e.what();
        }
    } else {
        glfw_reason = "no DISPLAY";
    }
    try {
        return surfaceless();
    } catch (const NoContextError& e) {
        throw NoContextError("no OpenGL 3.3 context: " + glfw_reason + "; " + e.what());
    }
}

GlContext::~GlContext() {
    if (m_window != nullptr) {
        glfwDestroyWindow(m_window);
    }
    if (m_egl_display != nullptr) {
        eglMakeCurrent(m_egl_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (m_egl_context != nullptr) eglDestroyContext(m_egl_display, m_egl_context);
        // No eglTerminate: the surfaceless display is one per process and is initialised again
        // by the next context anyway, and terminating it unloads Mesa's driver, after which
        // LeakSanitizer can no longer name (and so no longer suppress) Mesa's own allocations.
    }
}

void GlContext::make_current() {
    if (m_window != nullptr) {
        glfwMakeContextCurrent(m_window);
    } else {
        eglMakeCurrent(m_egl_display, EGL_NO_SURFACE, EGL_NO_SURFACE, m_egl_context);
    }
}

std::string GlContext::describe() const {
    auto str = [](GLenum name) {
        const auto* s = reinterpret_cast<const char*>(glGetString(name));
        return std::string(s != nullptr ? s : "?");
    };
    return str(GL_RENDERER) + "; " + str(GL_VERSION) + "; " +
           (m_kind == ContextKind::GlfwWindow ? "GLFW window" : "EGL surfaceless");
}

}  // namespace illum::view
