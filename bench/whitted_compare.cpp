// Compares illum's Whitted render with POV-Ray's (../shared/peers/povray/run.sh): PSNR over all
// pixels and over the pixels where the two renderers' conventions match, and a difference
// image.
//
//   whitted_compare SCENE.toml ILLUM.png POVRAY.png [DIFF.png] [MASK.png]
//
// Both PNGs are compared as stored (8-bit sRGB values / 255), peak 1. Two kinds of pixels are
// reported separately and excluded from the "conventions match" PSNR:
//   1. horizon: the camera ray points below the horizon but meets y = 0 outside the finite
//      floor of SCENE (the object named "ground", when it is not `infinite`: the json's plane
//      is infinite), so illum shows the background where POV-Ray shows (aliased) floor;
//   2. edges: pixels that differ by more than 8/255 in some channel and lie within 1 pixel of
//      an abrupt change (> 0.1) in illum's own image: silhouettes, checker, shadow, reflected
//      and refracted edges, where both renderers point-sample one ray per pixel and float
//      rounding decides which side a sample falls on.
// Everything else is compared.
#include "image/image.h"
#include "image/metrics.h"
#include "io/image_io.h"
#include "io/scene_toml.h"
#include "trace/trace_scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using illum::Color;
using illum::image::Image;

namespace {

float max_channel(const Color& c) { return std::max({c.x, c.y, c.z}); }

double psnr_masked(const Image& a, const Image& b, const std::vector<uint8_t>& keep) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        if (!keep[i]) continue;
        Color d = a.pixels[i] - b.pixels[i];
        sum += double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z;
        n += 3;
    }
    double mse = n ? sum / double(n) : 0.0;
    return mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : INFINITY;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr,
                     "usage: whitted_compare SCENE.toml ILLUM.png POVRAY.png [DIFF.png] "
                     "[MASK.png]\n");
        return 2;
    }
    illum::scene::Scene scene = illum::io::load_scene(argv[1]);
    Image a = illum::io::read_image(argv[2]);
    Image b = illum::io::read_image(argv[3]);
    argv += 1;
    argc -= 1;
    if (a.width != b.width || a.height != b.height) {
        std::fprintf(stderr, "sizes differ: %dx%d vs %dx%d\n", a.width, a.height, b.width,
                     b.height);
        return 1;
    }
    const int w = a.width, h = a.height;
    // An "edge" pixel of illum's render: some 4-neighbour differs by more than 0.1.
    std::vector<uint8_t> edge(a.pixels.size(), 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Color& c = a.at(x, y);
            bool e = false;
            if (x > 0) e |= max_channel(glm::abs(c - a.at(x - 1, y))) > 0.1f;
            if (x + 1 < w) e |= max_channel(glm::abs(c - a.at(x + 1, y))) > 0.1f;
            if (y > 0) e |= max_channel(glm::abs(c - a.at(x, y - 1))) > 0.1f;
            if (y + 1 < h) e |= max_channel(glm::abs(c - a.at(x, y + 1))) > 0.1f;
            edge[static_cast<size_t>(y) * w + x] = e;
        }
    }
    // The finite floor's half-extent in x and z.
    float floor_x = INFINITY, floor_z = INFINITY;
    for (const auto& o : scene.objects) {
        if (o.name == "ground" && !o.infinite) floor_x = o.scale.x, floor_z = o.scale.z;
    }
    std::vector<uint8_t> keep(a.pixels.size(), 1), keep_horizon(a.pixels.size(), 1);
    size_t excluded = 0, differing = 0, horizon = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            size_t i = static_cast<size_t>(y) * w + x;
            illum::Ray r =
                illum::trace::primary_ray(scene.camera, w, h, {float(x) + 0.5f, float(y) + 0.5f});
            if (r.direction.y < 0.0f) {
                float t = -r.origin.y / r.direction.y;
                illum::Vec3 p = r.at(t);
                if (std::fabs(p.x) > floor_x || std::fabs(p.z) > floor_z) {
                    keep[i] = keep_horizon[i] = 0;
                    ++horizon;
                    continue;
                }
            }
            float d = max_channel(glm::abs(a.pixels[i] - b.pixels[i]));
            if (d > 8.0f / 255.0f) ++differing;
            if (d <= 8.0f / 255.0f) continue;
            bool near_edge = false;
            for (int dy = -1; dy <= 1 && !near_edge; ++dy) {
                for (int dx = -1; dx <= 1 && !near_edge; ++dx) {
                    int xx = x + dx, yy = y + dy;
                    if (xx >= 0 && yy >= 0 && xx < w && yy < h) {
                        near_edge = edge[static_cast<size_t>(yy) * w + xx] != 0;
                    }
                }
            }
            if (near_edge) {
                keep[i] = 0;
                ++excluded;
            }
        }
    }
    double total = double(a.pixels.size());
    fmt::print("pixels: {}x{}\n", w, h);
    fmt::print("PSNR all pixels:              {:.2f} dB\n", illum::image::psnr(a, b));
    fmt::print("PSNR without the horizon:     {:.2f} dB\n", psnr_masked(a, b, keep_horizon));
    fmt::print("other pixels differing > 8/255: {} ({:.3f} %)\n", differing,
               100.0 * double(differing) / total);
    fmt::print("excluded, horizon (finite floor): {} ({:.3f} %)\n", horizon,
               100.0 * double(horizon) / total);
    fmt::print("excluded, edges that differ:  {} ({:.3f} %)\n", excluded,
               100.0 * double(excluded) / total);
    fmt::print("PSNR where conventions match: {:.2f} dB\n", psnr_masked(a, b, keep));
    fmt::print("max error (all):              {:.4f}\n", illum::image::max_error(a, b));
    if (argc > 3) {
        Image diff = illum::image::difference_image(a, b, 0.25f);
        illum::io::write_image(diff, argv[3], illum::Encoding::Raw);
        fmt::print("wrote {} (|illum - povray|, 0.25 = white)\n", argv[3]);
    }
    if (argc > 4) {
        Image mask(w, h);
        for (size_t i = 0; i < keep.size(); ++i) mask.pixels[i] = Color(keep[i] ? 0.0f : 1.0f);
        illum::io::write_image(mask, argv[4], illum::Encoding::Raw);
        fmt::print("wrote {} (white = excluded)\n", argv[4]);
    }
    return 0;
}
