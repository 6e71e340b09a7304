// Comparing images: error metrics, and what the conformance tests count.
#pragma once

#include "image/image.h"

namespace illum::image {

/// Root mean square error over all pixels and channels. Images must be the same size.
double rmse(const Image& a, const Image& b);
/// Peak signal-to-noise ratio in dB for a peak of 1.
double psnr(const Image& a, const Image& b);
/// The largest absolute channel difference.
double max_error(const Image& a, const Image& b);
/// The fraction of pixels where every channel differs by at most `tolerance`.
double fraction_within(const Image& a, const Image& b, float tolerance);
/// A visualisation of |a - b|, scaled so that `full_scale` maps to white.
Image difference_image(const Image& a, const Image& b, float full_scale);

}  // namespace illum::image
