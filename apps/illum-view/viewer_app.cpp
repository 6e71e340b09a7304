#include "viewer_app.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include "core/error.h"
#include "gl_context.h"
#include "gl_renderer.h"
#include "io/image_io.h"
#include "io/scene_toml.h"
#include "io/scene_write.h"
#include "scene/normals.h"
#include "scene/subdivision.h"
#include "scene_load.h"
#include "view_jobs.h"

#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <string>
#include <vector>

namespace illum::view {

namespace {

std::vector<std::string> g_dropped;  // paths dropped on the window since the last frame

void on_drop(GLFWwindow*, int count, const char** paths) {
    for (int i = 0; i < count; ++i) g_dropped.emplace_back(paths[i]);
}

/// A text field backed by a std::string (imgui_stdlib is not in every build of the library).
bool input_text(const char* label, std::string& s) {
    char buf[1024];
    std::snprintf(buf, sizeof buf, "%s", s.c_str());
    bool changed = ImGui::InputText(label, buf, sizeof buf);
    if (changed) s = buf;
    return changed;
}

bool color_edit(const char* label, Color& c) {
    return ImGui::ColorEdit3(label, &c.x, ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR);
}

/// A combo box of E's names (core/enum_names.h); true when the user picked another value.
template <NamedEnum E>
bool enum_combo(const char* label, E& value) {
    bool changed = false;
    // The names are string literals, so their data() is NUL-terminated.
    if (ImGui::BeginCombo(label, enum_name(value).data())) {
        for (const EnumName<E>& entry : enum_table<E>()) {
            bool selected = entry.value == value;
            if (ImGui::Selectable(entry.name.data(), selected) && !selected) {
                value = entry.value;
                changed = true;
            }
            if (selected) ImGui::SetItemDefaultFocus();
        }
        ImGui::EndCombo();
    }
    return changed;
}

/// The first line of the scene files the viewer writes.
constexpr std::string_view saved_by = "Written by illum-view.";

constexpr int panel_width = 376;  // pixels: the panel's strip at the left of the window

class Viewer {
public:
    Viewer(const AppOptions& options, GlContext& context)
        : m_options(options), m_context(context), m_window(context.glfw_window()) {
        m_renderer = std::make_unique<GlRenderer>(options.shader_dir.empty()
                                                      ? builtin_shader_sources()
                                                      : read_shader_sources(options.shader_dir));
        m_open_path = options.scene_path;
        if (!options.scene_path.empty()) open(options.scene_path);
        if (m_scene.materials.empty()) m_scene.materials.emplace_back();
        glfwSetDropCallback(m_window, on_drop);
        glGenTextures(1, &m_side_texture);
        glGenQueries(1, &m_timer);
    }
    ~Viewer() {
        m_jobs.cancel();
        glDeleteTextures(1, &m_side_texture);
        glDeleteQueries(1, &m_timer);
    }

    int run() {
        int frame = 0;
        auto last = std::chrono::steady_clock::now();
        constexpr int warm_up_frames = 5;
        double timed_ms = 0.0;  // scripted runs (--frames) print the mean frame time at the end
        int timed_frames = 0;
        while (!glfwWindowShouldClose(m_window)) {
            glfwPollEvents();
            for (const std::string& p : g_dropped) {
                m_open_path = p;
                open(p);
            }
            g_dropped.clear();
            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            handle_mouse();
            panels();
            draw_frame();
            ImGui::Render();
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            ++frame;
            if (frame == 1 && m_options.offline) {
                m_offline = *m_options.offline;
                m_jobs.start(m_scene, m_offline, m_path_spp, m_options.memory);
                m_side_open = true;
            }
            // Scripted runs wait for the offline render (up to a minute) before the last frame.
            bool waiting = m_jobs.running() && frame < m_options.frames + 6000;
            if (m_options.frames > 0 && frame >= m_options.frames && !waiting) {
                if (!m_options.ui_screenshot.empty()) save_window(m_options.ui_screenshot);
                if (timed_frames > 0) {
                    double mean = timed_ms / timed_frames;
                    fmt::print(
                        "illum-view: {}x{} view: {:.2f} ms per frame ({:.1f} fps) over {} "
                        "frames, panels and swap included; scene pass {:.2f} ms\n",
                        m_view_w, m_view_h, mean, 1000.0 / mean, timed_frames, m_draw_ms);
                }
                break;
            }
            glfwSwapBuffers(m_window);
            auto now = std::chrono::steady_clock::now();
            double ms = std::chrono::duration<double, std::milli>(now - last).count();
            last = now;
            m_frame_ms = m_frame_ms == 0.0 ? ms : 0.9 * m_frame_ms + 0.1 * ms;
            if (frame > warm_up_frames) {  // the first frames compile shaders and fill caches
                timed_ms += ms;
                ++timed_frames;
            }
        }
        return 0;
    }

private:
    // ---- files -----------------------------------------------------------------------------
    void open(const std::string& path) {
        try {
            LoadedScene loaded = load_any(path, m_options.memory);
            m_renderer->upload(loaded.scene);  // checks first: a refusal keeps the old scene
            m_scene = std::move(loaded.scene);
            m_from_scene_file = loaded.from_scene_file;
            m_base_meshes.clear();
            for (const scene::Object& o : m_scene.objects) m_base_meshes.push_back(o.mesh);
            m_error.clear();
            m_message = fmt::format("opened {}", path);
            for (const std::string& w : loaded.warnings) fmt::print(stderr, "{}\n", w);
            if (!loaded.warnings.empty())
                m_message += fmt::format(" ({} warnings on stderr)", loaded.warnings.size());
            m_save_path = (std::filesystem::path(path).parent_path() /
                           (std::filesystem::path(path).stem().string() + "-view.toml"))
                              .string();
            m_shot_path = (std::filesystem::path(path).stem().string() + "-view.png");
            m_changed = true;
        } catch (const std::exception& e) {
            fail(fmt::format("cannot open {}; keeping the last scene:\n{}", path, e.what()));
        }
    }

    void fail(const std::string& message) {
        m_error = message;
        fmt::print(stderr, "illum-view: {}\n", message);
    }

    /// Rebuilds the objects' meshes after a change of normals or subdivision: a scene file
    /// through the loader itself (to_toml, then parse_scene: exactly what `illum render` of the
    /// saved file does); a model file from the meshes it was imported with.
    void rebuild_geometry() {
        try {
            scene::Scene next;
            if (m_from_scene_file) {
                std::filesystem::path source(m_scene.source_file);
                io::SceneLoadOptions options;
                options.memory = m_options.memory;
                options.render = scene::RenderKind::Viewer;
                next = io::parse_scene(io::to_toml(m_scene, saved_by), m_scene.source_file,
                                       source.parent_path(), nullptr, options);
                next.source_file = m_scene.source_file;
            } else {
                next = m_scene;
                for (size_t i = 0; i < next.objects.size() && i < m_base_meshes.size(); ++i) {
                    scene::Object& o = next.objects[i];
                    o.mesh = m_base_meshes[i];
                    if (o.normals) {
                        auto copied = scene::compute_normals(o.mesh, *o.normals, o.crease_angle);
                        if (o.mesh.has_uvs()) {
                            for (uint32_t from : copied)
                                o.mesh.uvs.push_back(Vec2(o.mesh.uvs[from]));
                        }
                    }
                    if (o.subdivide > 0) o.mesh = scene::subdivide(o.mesh, o.scheme, o.subdivide);
                }
            }
            m_renderer->upload(next);
            m_scene = std::move(next);
            m_error.clear();
            m_changed = true;
        } catch (const std::exception& e) {
            fail(fmt::format("cannot rebuild the geometry; keeping the last:\n{}", e.what()));
            m_renderer->upload(m_scene);
        }
    }

    void screenshot(const std::string& path) {
        try {
            m_renderer->draw(m_scene, m_scene.image.width, m_scene.image.height, m_draw);
            io::write_image(m_renderer->read_back(), path, m_scene.image.encoding);
            m_message =
                fmt::format("wrote {} ({}x{})", path, m_scene.image.width, m_scene.image.height);
        } catch (const std::exception& e) {
            fail(e.what());
        }
    }

    void save_window(const std::string& path) {
        int w = 0, h = 0;
        glfwGetFramebufferSize(m_window, &w, &h);
        std::vector<unsigned char> rgba(4 * static_cast<size_t>(w) * static_cast<size_t>(h));
        glReadBuffer(GL_BACK);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        image::Image img(w, h);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const unsigned char* p = &rgba[4 * (static_cast<size_t>(h - 1 - y) * w + x)];
                img.at(x, y) = Color(p[0], p[1], p[2]) / 255.0f;
            }
        }
        io::write_image(img, path, Encoding::Raw);  // already encoded for the screen
    }

    // ---- camera ----------------------------------------------------------------------------
    void handle_mouse() {
        ImGuiIO& io = ImGui::GetIO();
        if (io.WantCaptureMouse) return;
        scene::Camera& c = m_scene.camera;
        Vec3 offset = c.eye - c.target;
        float r = glm::length(offset);
        Vec3 up = glm::normalize(c.up);
        Vec3 forward = -offset / r;
        Vec3 right = glm::normalize(glm::cross(forward, up));
        Vec2 d(io.MouseDelta.x, io.MouseDelta.y);
        bool ctrl = io.KeyCtrl;
        if (ImGui::IsMouseDragging(ImGuiMouseButton_Left) && (d.x != 0.0f || d.y != 0.0f)) {
            if (ctrl && !m_scene.lights.empty()) {
                // Ctrl + drag: the first light orbits the target (or turns, if directional),
                // following the mouse: dragged right it moves right, dragged up it moves up
                // (the camera's orbit turns the other way, as if the world were dragged).
                scene::Light& l = m_scene.lights[0];
                Vec3 p = l.position.w != 0.0f ? Vec3(l.position) / l.position.w - c.target
                                              : Vec3(l.position);
                p = Vec3(glm::rotate(Mat4(1.0f), 0.01f * d.x, up) * Vec4(p, 0.0f));
                p = Vec3(glm::rotate(Mat4(1.0f), 0.01f * d.y, right) * Vec4(p, 0.0f));
                l.position = l.position.w != 0.0f ? Vec4(p + c.target, 1.0f) : Vec4(p, 0.0f);
            } else {
                Vec3 o = Vec3(glm::rotate(Mat4(1.0f), -0.01f * d.x, up) * Vec4(offset, 0.0f));
                Vec3 tilted = Vec3(glm::rotate(Mat4(1.0f), -0.01f * d.y, right) * Vec4(o, 0.0f));
                // Stop short of the poles, where the view would flip over.
                if (std::abs(glm::dot(glm::normalize(tilted), up)) < 0.995f) o = tilted;
                c.eye = c.target + o;
            }
            m_changed = true;
        }
        if ((ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
             ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) &&
            (d.x != 0.0f || d.y != 0.0f)) {
            Vec3 true_up = glm::cross(right, forward);
            Vec3 pan = (-d.x * right + d.y * true_up) * (0.0015f * r);
            c.eye += pan;
            c.target += pan;
            m_changed = true;
        }
        if (io.MouseWheel != 0.0f) {
            c.eye = c.target + offset * std::pow(0.9f, io.MouseWheel);
            m_changed = true;
        }
    }

    // ---- panels ----------------------------------------------------------------------------
    void panels() {
        ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(panel_width - 16, ImGui::GetIO().DisplaySize.y - 16),
                                 ImGuiCond_FirstUseEver);
        ImGui::Begin("illum-view");
        ImGui::Text("%.2f ms per frame (%.1f fps), scene pass %.2f ms", m_frame_ms,
                    m_frame_ms > 0.0 ? 1000.0 / m_frame_ms : 0.0, m_draw_ms);
        ImGui::TextDisabled("%s", m_gl_info.c_str());
        if (!m_error.empty()) {
            ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.4f, 0.35f, 1.0f));
            ImGui::TextWrapped("%s", m_error.c_str());
            ImGui::PopStyleColor();
            if (ImGui::SmallButton("dismiss")) m_error.clear();
        } else if (!m_message.empty()) {
            ImGui::TextWrapped("%s", m_message.c_str());
        }
        file_panel();
        render_panel();
        terms_panel();
        lights_panel();
        materials_panel();
        objects_panel();
        offline_panel();
        ImGui::End();
        side_window();
    }

    void file_panel() {
        if (!ImGui::CollapsingHeader("File", ImGuiTreeNodeFlags_DefaultOpen)) return;
        input_text("##open", m_open_path);
        ImGui::SameLine();
        if (ImGui::Button("Open")) open(m_open_path);
        ImGui::TextDisabled("(or drop a .toml / model file on the window)");
        input_text("##save", m_save_path);
        ImGui::SameLine();
        if (ImGui::Button("Save scene")) {
            try {
                io::save_scene(m_scene, m_save_path, saved_by);
                m_message = fmt::format("saved {}: `illum render {}` draws this view", m_save_path,
                                        m_save_path);
            } catch (const std::exception& e) {
                fail(e.what());
            }
        }
        input_text("##shot", m_shot_path);
        ImGui::SameLine();
        if (ImGui::Button("Screenshot")) screenshot(m_shot_path);
        if (!m_options.shader_dir.empty() && ImGui::Button("Reload shaders")) {
            try {
                m_renderer->set_shader_sources(read_shader_sources(m_options.shader_dir));
                m_message = "shaders reloaded";
                m_error.clear();
            } catch (const std::exception& e) {
                fail(
                    fmt::format("shaders not reloaded; keeping the last good ones:\n{}", e.what()));
            }
        }
    }

    void render_panel() {
        if (!ImGui::CollapsingHeader("Render settings", ImGuiTreeNodeFlags_DefaultOpen)) return;
        scene::RenderSettings& r = m_scene.render;
        m_changed |= enum_combo("shading", r.shading);
        m_changed |= enum_combo("model", r.model);
        m_changed |= enum_combo("flat rule", r.flat_rule);
        m_changed |= color_edit("global ambient", r.global_ambient);
        m_changed |= ImGui::Checkbox("two-sided", &r.two_sided);
        ImGui::SameLine();
        m_changed |= ImGui::Checkbox("local viewer", &r.local_viewer);
        m_changed |= ImGui::Checkbox("shadows", &r.shadows);
        if (r.shadows) {
            ImGui::SameLine();
            ImGui::SetNextItemWidth(90.0f);
            m_changed |= ImGui::SliderInt("filter", &r.shadow_filter, 0, 4);
            static const int sizes[] = {256, 512, 1024, 2048, 4096};
            int at = 0;
            while (at < 4 && sizes[at] < r.shadow_map_size) ++at;
            if (ImGui::SliderInt("shadow map", &at, 0, 4, std::to_string(sizes[at]).c_str())) {
                r.shadow_map_size = sizes[at];
                m_changed = true;
            }
        }
        m_changed |= enum_combo("encoding", m_scene.image.encoding);
        m_changed |= color_edit("background", m_scene.image.background);
        m_changed |= ImGui::SliderFloat("fov", &m_scene.camera.fov, 5.0f, 120.0f);
        m_changed |= ImGui::Checkbox("wireframe", &m_draw.wireframe);
        ImGui::SameLine();
        m_changed |= ImGui::Checkbox("normals", &m_draw.normals);
        if (m_draw.normals) {
            m_changed |= ImGui::SliderFloat("normal length", &m_draw.normal_length, 0.01f, 1.0f);
        }
    }

    void terms_panel() {
        if (!ImGui::CollapsingHeader("Terms", ImGuiTreeNodeFlags_DefaultOpen)) return;
        m_changed |= ImGui::Checkbox("emission", &m_draw.emission);
        ImGui::SameLine();
        m_changed |= ImGui::Checkbox("ambient", &m_draw.ambient);
        ImGui::SameLine();
        m_changed |= ImGui::Checkbox("diffuse", &m_draw.diffuse);
        ImGui::SameLine();
        m_changed |= ImGui::Checkbox("specular", &m_draw.specular);
        auto only = [&](const char* label, bool e, bool a, bool d, bool s) {
            if (ImGui::Button(label)) {
                m_draw.emission = e;
                m_draw.ambient = a;
                m_draw.diffuse = d;
                m_draw.specular = s;
                m_changed = true;
            }
        };
        only("all", true, true, true, true);
        ImGui::SameLine();
        only("ambient only", false, true, false, false);
        ImGui::SameLine();
        only("diffuse only", false, false, true, false);
        ImGui::SameLine();
        only("specular only", false, false, false, true);
    }

    void lights_panel() {
        if (m_options.open_panels) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
        if (!ImGui::CollapsingHeader("Lights")) return;
        ImGui::TextDisabled("Ctrl + drag in the view moves light 0");
        for (size_t i = 0; i < m_scene.lights.size(); ++i) {
            scene::Light& l = m_scene.lights[i];
            ImGui::PushID(static_cast<int>(i));
            std::string title = fmt::format("light {} {}", i, l.name);
            if (m_options.open_panels && i == 0) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
            if (ImGui::TreeNode(title.c_str())) {
                scene::LightKind kind = l.kind();
                if (enum_combo("type", kind)) {
                    l.position.w = kind == scene::LightKind::Directional ? 0.0f : 1.0f;
                    if (kind == scene::LightKind::Spot && l.spot_cutoff == 180.0f)
                        l.spot_cutoff = 30.0f;
                    if (kind != scene::LightKind::Spot) l.spot_cutoff = 180.0f;
                    m_changed = true;
                }
                m_changed |= ImGui::DragFloat3(l.position.w == 0.0f ? "direction" : "position",
                                               &l.position.x, 0.05f);
                m_changed |= color_edit("La", l.ambient);
                m_changed |= color_edit("Ld", l.diffuse);
                m_changed |= color_edit("Ls", l.specular);
                if (l.position.w != 0.0f) {
                    m_changed |=
                        ImGui::DragFloat3("attenuation", &l.attenuation.x, 0.01f, 0.0f, 10.0f);
                }
                if (l.is_spot()) {
                    m_changed |= ImGui::DragFloat3("spot direction", &l.spot_direction.x, 0.02f);
                    m_changed |=
                        ImGui::SliderFloat("spot exponent", &l.spot_exponent, 0.0f, 128.0f);
                    m_changed |= ImGui::SliderFloat("spot cutoff", &l.spot_cutoff, 0.0f, 90.0f);
                }
                if (ImGui::SmallButton("remove")) {
                    m_scene.lights.erase(m_scene.lights.begin() + static_cast<long>(i));
                    m_changed = true;
                    ImGui::TreePop();
                    ImGui::PopID();
                    break;
                }
                ImGui::TreePop();
            }
            ImGui::PopID();
        }
        if (m_scene.lights.size() < static_cast<size_t>(GlRenderer::max_lights) &&
            ImGui::Button("add light")) {
            scene::Light l;
            l.position = Vec4(m_scene.camera.eye, 1.0f);
            m_scene.lights.push_back(l);
            m_changed = true;
        }
    }

    void materials_panel() {
        if (!ImGui::CollapsingHeader("Materials")) return;
        for (size_t i = 0; i < m_scene.materials.size(); ++i) {
            scene::Material& m = m_scene.materials[i];
            ImGui::PushID(static_cast<int>(i));
            if (ImGui::TreeNode(m.name.c_str())) {
                m_changed |= color_edit("ka", m.ambient);
                m_changed |= color_edit("kd", m.diffuse);
                m_changed |= color_edit("ks", m.specular);
                m_changed |= color_edit("emission", m.emission);
                m_changed |= ImGui::SliderFloat("s", &m.shininess, 0.0f, 128.0f, "%.1f",
                                                ImGuiSliderFlags_Logarithmic);
                if (m.pbr) {  // glTF's metallic-roughness: these, not kd, ks and s, are lit
                    m_changed |= color_edit("base", m.pbr->base_color);
                    m_changed |= ImGui::SliderFloat("metallic", &m.pbr->metallic, 0.0f, 1.0f);
                    m_changed |= ImGui::SliderFloat("roughness", &m.pbr->roughness, 0.0f, 1.0f);
                }
                // GL_BACK: drawn on back faces with two-sided lighting on ([render] panel).
                bool has_back = m.back.has_value();
                if (ImGui::Checkbox("back material", &has_back)) {
                    if (has_back) {
                        m.back = m.front();
                    } else {
                        m.back.reset();
                    }
                    m_changed = true;
                }
                if (m.back && ImGui::TreeNode("back")) {
                    m_changed |= color_edit("ka", m.back->ambient);
                    m_changed |= color_edit("kd", m.back->diffuse);
                    m_changed |= color_edit("ks", m.back->specular);
                    m_changed |= color_edit("emission", m.back->emission);
                    m_changed |= ImGui::SliderFloat("s", &m.back->shininess, 0.0f, 128.0f, "%.1f",
                                                    ImGuiSliderFlags_Logarithmic);
                    ImGui::TreePop();
                }
                if (m.texture.loaded()) ImGui::TextDisabled("texture: %s", m.texture.file.c_str());
                ImGui::TreePop();
            }
            ImGui::PopID();
        }
    }

    void objects_panel() {
        if (!ImGui::CollapsingHeader("Objects")) return;
        // "file": the shape's or file's own normals, as the scene file's `normals` key says.
        static const std::vector<const char*> normals = [] {
            std::vector<const char*> out = {"file"};
            for (std::string_view name : enum_names<scene::NormalWeighting>()) {
                out.push_back(name.data());
            }
            return out;
        }();
        bool rebuild = false;
        for (size_t i = 0; i < m_scene.objects.size(); ++i) {
            scene::Object& o = m_scene.objects[i];
            ImGui::PushID(static_cast<int>(i));
            std::string title = fmt::format("{} ({} triangles)",
                                            o.name.empty() ? fmt::format("object {}", i) : o.name,
                                            o.mesh.triangle_count());
            if (ImGui::TreeNode(title.c_str())) {
                m_changed |= ImGui::DragFloat3("translate", &o.translate.x, 0.02f);
                m_changed |= ImGui::DragFloat3("rotate", &o.rotate.x, 0.5f);
                m_changed |= ImGui::DragFloat3("scale", &o.scale.x, 0.01f);
                int n = o.normals ? static_cast<int>(*o.normals) + 1 : 0;
                if (ImGui::Combo("normals", &n, normals.data(), static_cast<int>(normals.size()))) {
                    if (n == 0) {
                        o.normals.reset();
                    } else {
                        o.normals = static_cast<scene::NormalWeighting>(n - 1);
                    }
                    rebuild = true;
                }
                if (o.normals &&
                    ImGui::SliderFloat("crease angle", &o.crease_angle, 0.0f, 180.0f)) {
                    rebuild = ImGui::IsItemDeactivatedAfterEdit() || true;
                }
                if (ImGui::SliderInt("subdivide", &o.subdivide, 0, 5)) rebuild = true;
                rebuild |= enum_combo("scheme", o.scheme);
                ImGui::TreePop();
            }
            ImGui::PopID();
        }
        if (rebuild) rebuild_geometry();
    }

    void offline_panel() {
        if (!ImGui::CollapsingHeader("Render this view", ImGuiTreeNodeFlags_DefaultOpen)) return;
        enum_combo("renderer", m_offline);
        ImGui::SliderInt("path spp", &m_path_spp, 1, 1024, "%d", ImGuiSliderFlags_Logarithmic);
        // Scene keys ([render] denoise, target_error): saved with the scene, read by the job.
        if (m_offline == render::Renderer::Path) {
            enum_combo("denoiser", m_scene.render.denoise);
            ImGui::SliderFloat("target error", &m_scene.render.target_error, 0.0f, 0.2f,
                               m_scene.render.target_error > 0.0f ? "%.3f" : "off");
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip(
                    "Adaptive sampling: each pixel stops once its estimated relative error is "
                    "below this (path spp is then each pixel's most); 0 = off");
        }
        if (ImGui::Button("Render")) {
            m_jobs.start(m_scene, m_offline, m_path_spp, m_options.memory);
            m_side_open = true;
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) m_jobs.cancel();
        ImGui::SameLine();
        ImGui::Checkbox("follow the view", &m_follow);
        ImGui::TextWrapped("%s", m_jobs.status().c_str());
    }

    void side_window() {
        if (auto snap = m_jobs.poll(m_side_version)) {
            m_side_version = snap->version;
            // Encoded here for the screen, as the scene's encoding says.
            const image::Image& img = snap->image;
            std::vector<float> rgb(3 * static_cast<size_t>(img.width) * img.height);
            for (int y = 0; y < img.height; ++y) {
                for (int x = 0; x < img.width; ++x) {
                    Color c = glm::clamp(img.at(x, y), Color(0.0f), Color(1.0f));
                    if (m_scene.image.encoding == Encoding::Srgb) {
                        for (int k = 0; k < 3; ++k) {
                            float v = c[k];
                            c[k] = v <= 0.0031308f ? 12.92f * v
                                                   : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
                        }
                    }
                    float* q = &rgb[3 * (static_cast<size_t>(y) * img.width + x)];
                    q[0] = c.x;
                    q[1] = c.y;
                    q[2] = c.z;
                }
            }
            glBindTexture(GL_TEXTURE_2D, m_side_texture);
            glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, img.width, img.height, 0, GL_RGB, GL_FLOAT,
                         rgb.data());
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glBindTexture(GL_TEXTURE_2D, 0);
            m_side_w = img.width;
            m_side_h = img.height;
        }
        if (!m_side_open || m_side_w == 0) return;
        ImGui::SetNextWindowSize(ImVec2(420, 360), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x - 430, 8),
                                ImGuiCond_FirstUseEver);
        if (ImGui::Begin("Rendered view", &m_side_open)) {
            ImVec2 avail = ImGui::GetContentRegionAvail();
            float s = std::min(avail.x / static_cast<float>(m_side_w),
                               avail.y / static_cast<float>(m_side_h));
            ImGui::Image(
                reinterpret_cast<ImTextureID>(static_cast<intptr_t>(m_side_texture)),
                ImVec2(s * static_cast<float>(m_side_w), s * static_cast<float>(m_side_h)));
        }
        ImGui::End();
    }

    // ---- the frame -------------------------------------------------------------------------
    void draw_frame() {
        if (m_changed) {
            // The view or the scene changed: an offline render of the old one is stale.
            if (m_jobs.running()) m_jobs.cancel();
            if (m_follow && m_side_open && m_side_w > 0) {
                m_jobs.start(m_scene, m_offline, m_path_spp, m_options.memory);
            }
            m_changed = false;
        }
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(m_window, &fw, &fh);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, fw, fh);
        glClearColor(0.12f, 0.12f, 0.13f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        if (fw <= 0 || fh <= 0) return;
        // The scene's aspect ratio, fitted into the window, so that the view is what
        // `illum render` of the saved scene draws.
        // The panel keeps the left strip; the view takes the rest.
        int left = fw > 2 * panel_width ? panel_width : 0;
        int aw = fw - left;
        float aspect = m_scene.aspect();
        int w = aw, h = static_cast<int>(std::lround(static_cast<float>(aw) / aspect));
        if (h > fh) {
            h = fh;
            w = std::max(1, static_cast<int>(std::lround(static_cast<float>(fh) * aspect)));
        }
        h = std::max(1, h);
        m_view_w = w;
        m_view_h = h;
        try {
            GLuint64 ns = 0;
            if (m_timer_pending) {
                glGetQueryObjectui64v(m_timer, GL_QUERY_RESULT, &ns);
                m_draw_ms = 0.9 * m_draw_ms + 0.1 * static_cast<double>(ns) * 1e-6;
            }
            glBeginQuery(GL_TIME_ELAPSED, m_timer);
            m_renderer->draw(m_scene, w, h, m_draw);
            glEndQuery(GL_TIME_ELAPSED);
            m_timer_pending = true;
            m_renderer->present(m_scene.image.encoding, left + (aw - w) / 2, (fh - h) / 2, w, h);
        } catch (const std::exception& e) {
            glEndQuery(GL_TIME_ELAPSED);
            if (m_error.empty()) fail(e.what());
        }
        if (m_gl_info.empty()) m_gl_info = m_context.describe();
    }

    AppOptions m_options;
    GlContext& m_context;
    GLFWwindow* m_window;
    std::unique_ptr<GlRenderer> m_renderer;
    scene::Scene m_scene;
    bool m_from_scene_file = false;
    std::vector<scene::Mesh> m_base_meshes;
    DrawOptions m_draw;
    bool m_changed = true;
    std::string m_open_path, m_save_path = "scene-view.toml", m_shot_path = "view.png";
    std::string m_error, m_message, m_gl_info;
    double m_frame_ms = 0.0, m_draw_ms = 0.0;
    int m_view_w = 0, m_view_h = 0;  ///< the scene view's size in the last frame
    GLuint m_timer = 0;
    bool m_timer_pending = false;
    RenderJobs m_jobs;
    render::Renderer m_offline = render::Renderer::Raster;
    int m_path_spp = 64;
    bool m_follow = false, m_side_open = false;
    GLuint m_side_texture = 0;
    int m_side_w = 0, m_side_h = 0;
    uint64_t m_side_version = 0;
};

}  // namespace

int run_viewer(const AppOptions& options) {
    ContextOptions co;
    co.width = options.width;
    co.height = options.height;
    co.title = options.scene_path.empty() ? "illum-view" : "illum-view: " + options.scene_path;
    auto context = GlContext::window(co);
    glfwSwapInterval(1);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the user's folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(context->glfw_window(), true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    int code = 0;
    {
        Viewer viewer(options, *context);
        code = viewer.run();
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    return code;
}

}  // namespace illum::view
