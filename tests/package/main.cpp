// Loads a scene, edits it (directly and through a key override), renders it with each
// renderer and writes the image: what a program embedding illum does, built against the
// installed package only. Usage: consumer SCENE.toml OUT_DIR
#include <illum/illum.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

namespace {

/// Pixels that differ from the background: a render that drew nothing has none.
int drawn_pixels(const illum::image::Image& img, const illum::Color& background) {
    int n = 0;
    for (const illum::Color& c : img.pixels) n += c != background ? 1 : 0;
    return n;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: consumer SCENE.toml OUT_DIR\n");
        return 2;
    }
    namespace fs = std::filesystem;
    using namespace illum;
    try {
        std::printf("illum %s\n", ILLUM_VERSION_STRING);
        scene::Scene s = io::load_any_scene(argv[1]).scene;
        s.image.width = 64;
        s.image.height = 48;
        // An edit through the scene file's own checks, and one that they refuse.
        std::string text = io::read_scene_text(argv[1]);
        scene::Scene varied = io::parse_scene_with(text, argv[1], fs::path(argv[1]).parent_path(),
                                                   {{"shininess", "50", "consumer"}});
        bool refused = false;
        try {
            io::parse_scene_with(text, argv[1], fs::path(argv[1]).parent_path(),
                                 {{"shininess", "-1", "consumer"}});
        } catch (const InputError& e) {
            refused = std::string(e.what()).find("out of range") != std::string::npos;
        }
        if (!refused || varied.materials.empty() || varied.materials.back().shininess != 50.0f) {
            std::fprintf(stderr, "consumer: key overrides did not behave\n");
            return 1;
        }
        for (render::Renderer r :
             {render::Renderer::Raster, render::Renderer::Whitted, render::Renderer::Path}) {
            render::RenderOptions options;
            options.spp = 4;
            render::RenderResult result = render::render(s, r, options);
            int drawn = drawn_pixels(result.image, s.image.background);
            fs::path out = fs::path(argv[2]) / (render::to_string(r) + ".png");
            io::write_image(result.image, out, s.image.encoding);
            std::printf("%s: %dx%d, %d pixels drawn, %.3f s -> %s\n", render::to_string(r).c_str(),
                        result.image.width, result.image.height, drawn, result.seconds,
                        out.string().c_str());
            if (drawn < 100 || io::read_image(out).width != 64) return 1;
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "consumer: %s\n", e.what());
        return 1;
    }
}
