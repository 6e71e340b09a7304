// Averages two independent renders of the same image (EXR) into one reference and prints the
// noise of that average: with R1, R2 independent with equal variance, the mean squared error
// of (R1 + R2) / 2 is E[(R1 - R2)^2] / 4 per pixel and channel. Used to make
// tests/data/cornell/cycles_cornell_256.exr (tests/data/cornell/README.md).
//
//   build/bench/path_reference A.exr B.exr OUT.exr
#include "image/image.h"
#include "image/metrics.h"
#include "io/exr.h"

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
    using namespace illum;
    if (argc != 4) {
        std::fprintf(stderr, "usage: path_reference A.exr B.exr OUT.exr\n");
        return 2;
    }
    image::Image a = io::read_exr(argv[1]);
    image::Image b = io::read_exr(argv[2]);
    if (a.width != b.width || a.height != b.height) {
        std::fprintf(stderr, "path_reference: the images differ in size\n");
        return 1;
    }
    image::Image mean(a.width, a.height);
    for (size_t i = 0; i < a.pixels.size(); ++i)
        mean.pixels[i] = 0.5f * (a.pixels[i] + b.pixels[i]);
    io::write_exr(mean, argv[3]);
    double d = image::rmse(a, b);
    std::printf(
        "RMSE(A, B) %.7f; per-render MSE %.4e (RMSE %.6f); MSE of the mean %.4e (RMSE "
        "%.6f)\n",
        d, d * d / 2.0, d / std::sqrt(2.0), d * d / 4.0, d / 2.0);
    return 0;
}
