// The `illum` Python module (pybind11): load a scene from a file or a TOML string, set keys
// through the scene file's own checks, render with any renderer into a NumPy array, explain a
// pixel into a dict, compose comparison sheets. Errors are Python exceptions with the same
// messages as the command line's. docs/python.md has the worked example.
#include "core/text.h"
#include "illum/illum.h"
#include "io/font.h"
#include "report/explain_report.h"
#include "report/sheet.h"
#include "report/whitted_report.h"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
namespace fs = std::filesystem;

namespace illum::python {

namespace {

/// A Python value as the TOML text of a KeyOverride value: numbers, booleans, strings (quoted)
/// and sequences of numbers.
std::string toml_value(const py::handle& value) {
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
    if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
    if (py::isinstance<py::float_>(value)) {
        double x = value.cast<double>();
        if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
        return py::repr(value).cast<std::string>();
    }
    if (py::isinstance<py::str>(value)) {
        std::string out = "\"";
        for (char c : value.cast<std::string>()) {
            if (c == '"' || c == '\\') out += '\\';
            out += c;
        }
        return out + "\"";
    }
    if (py::isinstance<py::sequence>(value)) {
        std::string out = "[";
        for (const py::handle& item : value.cast<py::sequence>()) {
            if (out.size() > 1) out += ", ";
            out += toml_value(item);
        }
        return out + "]";
    }
    throw py::type_error(
        "illum: a key's value must be a number, a boolean, a string or a list "
        "of numbers, not " +
        py::str(py::type::of(value).attr("__name__")).cast<std::string>());
}

py::array_t<float> to_numpy(const image::Image& img) {
    py::array_t<float> out({img.height, img.width, 3});
    auto a = out.mutable_unchecked<3>();
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            const Color& c = img.at(x, y);
            a(y, x, 0) = c.x;
            a(y, x, 1) = c.y;
            a(y, x, 2) = c.z;
        }
    }
    return out;
}

image::Image from_numpy(const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
    if (a.ndim() != 3 || a.shape(2) != 3) {
        throw py::value_error("illum: an image is an array of shape (height, width, 3)");
    }
    image::Image img(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
    auto v = a.unchecked<3>();
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x)
            img.at(x, y) = Color(v(y, x, 0), v(y, x, 1), v(y, x, 2));
    }
    return img;
}

template <NamedEnum E>
E enum_argument(const std::string& value, const char* what) {
    if (auto e = parse_enum<E>(ascii_lower(value))) return *e;
    throw py::value_error(
        fmt::format("illum: {} \"{}\" is not one of: {}", what, value, enum_choices<E>()));
}

/// A scene and where it came from, so that set() can read it again with its overrides.
class PyScene {
public:
    static PyScene load(const fs::path& path) {
        PyScene s;
        io::LoadedScene loaded = io::load_any_scene(path);
        s.m_scene = std::move(loaded.scene);
        for (const Diagnostic& w : loaded.warnings) s.m_warnings.push_back(w.to_string());
        s.m_name = path.string();
        if (loaded.from_scene_file) {
            s.m_text = io::read_scene_text(path);
            s.m_base_dir = path.parent_path();
        }
        return s;
    }
    static PyScene loads(const std::string& text, const std::string& name,
                         const fs::path& base_dir) {
        PyScene s;
        s.m_text = text;
        s.m_name = name;
        s.m_base_dir = base_dir;
        s.reload();
        return s;
    }

    /// Sets `key` as `illum compare --vary` and a line of the file would: the same checks and
    /// messages. The scene is read again with every key set so far. A model file's scene takes
    /// [image] and [render] keys (io::apply_setting_overrides).
    void set(const std::string& key, const py::handle& value) {
        io::KeyOverride o{key, toml_value(value), "set(\"" + key + "\")"};
        if (!m_text) {
            // A model file: its [image] and [render] settings are what can be set.
            io::apply_setting_overrides(m_scene.image, m_scene.render, {o}, m_name);
            return;
        }
        m_overrides.push_back(std::move(o));
        try {
            reload();
        } catch (...) {
            m_overrides.pop_back();  // the scene stays as it was
            throw;
        }
    }

    py::array_t<float> render(const std::string& renderer, int aa, std::optional<int> spp,
                              std::optional<uint32_t> seed, int threads,
                              const std::optional<std::string>& filter,
                              const std::optional<std::string>& sampler) {
        render::RenderOptions o;
        o.aa = aa;
        o.spp = spp;
        o.seed = seed;
        o.threads = threads;
        if (filter) o.filter = enum_argument<PixelFilter>(*filter, "filter");
        if (sampler) o.sampler = enum_argument<SampleSequence>(*sampler, "sampler");
        render::Renderer r = enum_argument<render::Renderer>(renderer, "renderer");
        image::Image img;
        {
            py::gil_scoped_release release;  // other Python threads run while illum renders
            img = render::render(m_scene, r, std::move(o)).image;
        }
        return to_numpy(img);
    }

    py::object explain(int x, int y, const std::string& renderer) {
        check_pixel(x, y);
        render::Renderer r = enum_argument<render::Renderer>(renderer, "renderer");
        std::string json;
        if (r == render::Renderer::Raster) {
            json = report::explain_json(raster::explain_pixel(m_scene, x, y), m_scene);
        } else if (r == render::Renderer::Whitted) {
            json = report::whitted_explain_json(trace::explain_whitted(m_scene, x, y), m_scene);
        } else {
            throw py::value_error(
                "illum: explain follows one pixel through the raster or "
                "whitted renderer; a path-traced pixel is a mean of random "
                "paths");
        }
        return py::module_::import("json").attr("loads")(json);
    }

    /// One render per value of `key`, side by side in a labelled sheet (as `illum compare`).
    py::array_t<float> compare(const std::string& key, const py::sequence& values,
                               const std::string& renderer, std::optional<int> spp) {
        report::SheetSpec spec;
        spec.title =
            (m_name.empty() ? std::string("scene") : fs::path(m_name).filename().string()) + "   " +
            key;
        std::vector<render::Renderer> renderers;
        for (const py::handle& value : values) {
            PyScene variant = *this;
            variant.set(key, value);
            render::RenderOptions o;
            o.spp = spp;
            render::Renderer r = enum_argument<render::Renderer>(renderer, "renderer");
            image::Image img;
            {
                py::gil_scoped_release release;
                img = render::render(variant.m_scene, r, std::move(o)).image;
            }
            spec.cells.push_back({std::move(img), py::str(value).cast<std::string>()});
        }
        spec.columns = static_cast<int>(std::max<size_t>(1, spec.cells.size()));
        if (spec.cells.empty()) throw py::value_error("illum: compare needs at least one value");
        report::SheetStyle style;
        style.transfer = m_scene.image.encoding == Encoding::Srgb ? report::Transfer::Srgb
                                                                  : report::Transfer::Linear;
        report::Font font(io::load_font());
        return to_numpy(report::compose_sheet(spec, font, style));
    }

    const scene::Scene& scene() const { return m_scene; }
    const std::vector<std::string>& warnings() const { return m_warnings; }
    std::string to_toml() const { return io::to_toml(m_scene); }

private:
    void reload() {
        std::vector<Diagnostic> warnings;
        m_scene = io::parse_scene_with(*m_text, m_name, m_base_dir, m_overrides, &warnings);
        m_warnings.clear();
        for (const Diagnostic& w : warnings) m_warnings.push_back(w.to_string());
    }
    void check_pixel(int x, int y) const {
        if (x < 0 || y < 0 || x >= m_scene.image.width || y >= m_scene.image.height) {
            throw py::index_error(fmt::format(
                "illum: pixel {},{} is outside the {}x{} image (x in [0, {}], y in [0, {}])", x, y,
                m_scene.image.width, m_scene.image.height, m_scene.image.width - 1,
                m_scene.image.height - 1));
        }
    }

    scene::Scene m_scene;
    std::optional<std::string> m_text;  ///< the scene file's text; none for a model file
    std::string m_name;
    fs::path m_base_dir;
    std::vector<io::KeyOverride> m_overrides;
    std::vector<std::string> m_warnings;
};

}  // namespace

PYBIND11_MODULE(illum, m) {
    m.doc() = "illum: the classic illumination and shading models and global illumination";
    m.attr("__version__") = ILLUM_VERSION_STRING;

    // Errors, with illum's own messages (file:line:column, the key, the allowed range).
    static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
    static py::exception<IoError> io_error(m, "IoError", PyExc_OSError);
    static py::exception<scene::MemoryLimitError> memory_error(m, "MemoryLimitError",
                                                               PyExc_MemoryError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            input_error(e.what());
        } catch (const IoError& e) {
            io_error(e.what());
        } catch (const scene::MemoryLimitError& e) {
            memory_error(e.what());
        } catch (const std::invalid_argument& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });

    py::class_<PyScene>(m, "Scene", "A scene: read from a scene file, TOML text or a model file")
        .def("set", &PyScene::set, py::arg("key"), py::arg("value"),
             "Set a key as a line of the scene file would (\"material.red.shininess\", 50; a bare "
             "key such as \"shading\" or \"shininess\" goes everywhere it means something); "
             "raises InputError with the scene file's message when the value is refused")
        .def("render", &PyScene::render, py::arg("renderer") = "raster", py::kw_only(),
             py::arg("aa") = 1, py::arg("spp") = py::none(), py::arg("seed") = py::none(),
             py::arg("threads") = 0, py::arg("filter") = py::none(),
             py::arg("sampler") = py::none(),
             "Render with 'raster', 'whitted' or 'path': a float32 array (height, width, 3) of "
             "linear values. The path tracer's spp, seed, filter and sampler default to the "
             "scene's [render] keys")
        .def("explain", &PyScene::explain, py::arg("x"), py::arg("y"),
             py::arg("renderer") = "raster",
             "How pixel (x, y) gets its colour: the report of `illum explain --json` as a dict")
        .def("compare", &PyScene::compare, py::arg("key"), py::arg("values"),
             py::arg("renderer") = "raster", py::kw_only(), py::arg("spp") = py::none(),
             "One render per value of key, in a labelled sheet (as `illum compare --vary`)")
        .def("to_toml", &PyScene::to_toml, "The scene as a scene file")
        .def_property_readonly("width", [](const PyScene& s) { return s.scene().image.width; })
        .def_property_readonly("height", [](const PyScene& s) { return s.scene().image.height; })
        .def_property_readonly(
            "encoding", [](const PyScene& s) { return scene::to_string(s.scene().image.encoding); })
        .def_property_readonly("materials",
                               [](const PyScene& s) {
                                   std::vector<std::string> names;
                                   for (const scene::Material& mat : s.scene().materials)
                                       names.push_back(mat.name);
                                   return names;
                               })
        .def_property_readonly("light_count",
                               [](const PyScene& s) { return s.scene().lights.size(); })
        .def_property_readonly("triangle_count",
                               [](const PyScene& s) {
                                   size_t n = 0;
                                   for (const scene::Object& o : s.scene().objects)
                                       n += o.mesh.triangle_count();
                                   return n;
                               })
        .def_property_readonly("warnings", &PyScene::warnings)
        .def("__repr__", [](const PyScene& s) {
            return fmt::format("<illum.Scene {}x{}, {} objects, {} lights>", s.scene().image.width,
                               s.scene().image.height, s.scene().objects.size(),
                               s.scene().lights.size());
        });

    m.def("load", &PyScene::load, py::arg("path"),
          "Read a scene file (.toml) or a model file (OBJ, glTF, PLY, ...) as a scene");
    m.def("loads", &PyScene::loads, py::arg("text"), py::arg("name") = "<string>",
          py::arg("base_dir") = fs::path("."),
          "Read a scene from TOML text; mesh and texture paths are relative to base_dir");
    m.def(
        "write_image",
        [](const py::array_t<float, py::array::c_style | py::array::forcecast>& a,
           const fs::path& path, const std::string& encoding) {
            io::write_image(from_numpy(a), path, enum_argument<Encoding>(encoding, "encoding"));
        },
        py::arg("image"), py::arg("path"), py::arg("encoding") = "srgb",
        "Write a (height, width, 3) array of linear values: .png (8-bit, encoded), .pfm, .exr");
    m.def(
        "read_image", [](const fs::path& path) { return to_numpy(io::read_image(path)); },
        py::arg("path"), "Read an image as a float32 array (height, width, 3) of linear values");
    m.def(
        "rmse",
        [](const py::array_t<float, py::array::c_style | py::array::forcecast>& a,
           const py::array_t<float, py::array::c_style | py::array::forcecast>& b) {
            return image::rmse(from_numpy(a), from_numpy(b));
        },
        py::arg("a"), py::arg("b"), "Root-mean-square difference of two images");
}

}  // namespace illum::python
