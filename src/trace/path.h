// The path tracer: unidirectional path tracing with next-event estimation and multiple
// importance sampling (Veach 1997), Russian roulette and a maximum depth, progressive over
// passes of samples (docs/path-tracing.md).
//
// Per camera sample: a ray through the film point the pixel filter chooses; at each hit,
//   - emission Le of a front face (area light), weighted by the power heuristic against light
//     sampling when the hit was reached by a non-delta BSDF sample and the light can be
//     sampled; the background radiance (image.background) when the ray escapes;
//   - one light sample (next-event estimation) with a shadow ray, weighted by the power
//     heuristic against BSDF sampling (delta lights: weight 1);
//   - one BSDF sample for the next ray;
//   - Russian roulette from `rr_depth` bounces on: continue with probability
//     min(1, sqrt(max channel of the throughput)), the throughput divided by it.
// Paths have at most `max_depth` segments (scene [render] max_depth; the camera ray counts).
//
// Samples: SampleSequence (core/sampler.h), a pure function of (seed, pixel, sample index,
// dimension); pixels are accumulated in sample order, so the image is bit-identical for any
// thread count and any split of the samples into passes, and a render continued from a film
// (render state) equals an uninterrupted one. A pass is added to the film only when whole: a
// stop drops the pass in progress (tiles check the flag), so a stop takes at most one tile's
// work, however large the image. Samples with a NaN or infinite value
// are counted (PathStats::nonfinite_samples) and added as 0.
#pragma once

#include "core/sampler.h"
#include "trace/film.h"
#include "trace/trace_scene.h"

#include <csignal>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace illum::trace {

/// Which estimators of direct light are combined (for tests: all three agree in expectation
/// on scenes with area lights only).
enum class PathStrategy {
    Mis,        ///< light sampling and BSDF sampling, power heuristic (the default)
    BsdfOnly,   ///< emission found by BSDF sampling only (delta lights are then never seen)
    LightOnly,  ///< direct light by light sampling only (emission hit by a BSDF ray after a
                ///< non-delta bounce is ignored)
};

struct PathProgress {
    int spp_done = 0;                 ///< samples per pixel done (adaptive: the mean, rounded down)
    int spp_target = 0;               ///< 0 = none (time limit only)
    double elapsed = 0.0;             ///< seconds since rendering started
    double remaining = -1.0;          ///< estimated seconds left; negative = unknown
    double samples_per_second = 0.0;  ///< camera samples (paths) per second so far
    uint64_t nonfinite_samples = 0;   ///< NaN or infinite samples in the film (this call's)
    int adaptive_round = 0;           ///< adaptive: the round in progress (1 = the first)
    size_t active_pixels = 0;         ///< adaptive: pixels still sampling in this round
};

/// Adaptive sampling (Cycles' "noise threshold", driven by the same kind of estimate): samples
/// go where the estimated error is; a pixel stops once its error (dilated over its 3 x 3
/// neighbourhood) is below the target, or at spp. Rounds: every pixel takes min_spp samples;
/// then, round after round, each pixel above the target takes what an error falling as
/// 1 / sqrt(n) says it needs, at least doubling and at most quadrupling its count. Decisions
/// are taken between rounds from the film alone, so the image is the same at any thread count.
/// The relative error: the square root of the pixel's estimated relMSE, the mean over channels
/// of err^2 over image::error_scale(value) (relMSE's value^2 + 0.01, as Rousselle et al. 2011
/// and Moon et al. define it, with values above display white counted as white).
struct AdaptiveSampling {
    /// > 0 turns adaptive sampling on: the relative error (relative_error) at which a pixel
    /// stops. 0 = off (every pixel takes spp samples).
    float target_error = 0.0f;
    int min_spp = 0;  ///< samples of round 0; 0 = automatic: clamp(spp / 16, 4, 16)
    /// Each pixel's estimated relative error of the image that will be shown (a denoiser's
    /// feedback: its reconstruction's error); empty = the film's own, relative_error(film).
    /// `active` marks the pixels still sampling (one entry per pixel): the estimate is needed
    /// there only.
    std::function<std::vector<float>(const Film&, const std::vector<uint8_t>& active)>
        estimate_error;
};

struct PathOptions {
    int spp = 16;  ///< samples per pixel; 0 = until time_limit (which must then be > 0)
    uint32_t seed = 0;
    int max_depth = 10;  ///< segments per path, >= 1 (1 = emission seen directly only)
    int rr_depth = 3;    ///< Russian roulette after this many bounces
    PixelFilter filter = PixelFilter::Box;
    SampleSequence sequence = SampleSequence::Sobol;
    PathStrategy strategy = PathStrategy::Mis;
    int threads = 0;          ///< 0 = all cores
    double time_limit = 0.0;  ///< seconds; 0 = none. Checked between passes.
    /// Samples per pixel in each pass: 0 = automatic (1, then passes of about 1/4 s, of at
    /// most max(1 spp, 4 M samples)). A pass holds its samples (12 bytes each) until it is
    /// whole and added to the film.
    int pass_spp = 0;
    /// Checked before each tile of a pass: when it becomes non-zero, rendering stops and the
    /// pass in progress is dropped, so that the film holds whole passes only (set by the SIGINT
    /// and SIGTERM handlers of the command-line tool). May be null.
    const volatile std::sig_atomic_t* stop = nullptr;
    /// Called after every pass (from the calling thread), with the film so far.
    std::function<void(const PathProgress&, const Film&)> on_pass;
    AdaptiveSampling adaptive;
    bool keep_halves = false;    ///< the film keeps its two half-buffers (Film::sum_even)
    bool keep_features = false;  ///< the film keeps the feature buffers (AOVs)
    /// With the feature buffers: emission-only camera rays per pixel where the directly seen
    /// emission varies (a light's or the background's edge, in the pixel or beside it), in
    /// FeatureFilm::seen_emission. A light edge's coverage is the one part of a pixel a
    /// denoiser cannot smooth, and a camera ray is far cheaper than a path. All of them
    /// together are at most as many as the paths traced. 0 = none.
    int emission_spp = 0;
};

struct PathStats {
    int spp = 0;                    ///< samples per pixel in the film (adaptive: the most)
    int min_spp = 0;                ///< the fewest samples of any pixel
    double mean_spp = 0.0;          ///< the mean samples per pixel
    int adaptive_rounds = 0;        ///< adaptive: rounds taken
    double estimate_seconds = 0.0;  ///< adaptive: time in the error estimates (in `seconds`)
    bool converged = false;         ///< adaptive: every pixel reached the target error (or spp)
    uint64_t paths = 0;             ///< camera samples traced by this call
    uint64_t rays = 0;              ///< intersect + occluded calls
    uint64_t shadow_rays = 0;       ///< occluded calls
    uint64_t emission_rays = 0;     ///< emission-only camera rays (emission_spp; in `rays`)
    size_t emission_pixels = 0;     ///< the pixels that took them
    uint64_t nonfinite_samples = 0;
    double seconds = 0.0;
    bool stopped = false;    ///< by `stop`
    bool timed_out = false;  ///< by `time_limit`
};

struct PathResult {
    Film film;
    PathStats stats;
};

/// Renders the TraceScene's scene (its camera and image size). Throws std::invalid_argument
/// for bad options (spp < 0, spp = 0 without a time limit, max_depth < 1).
PathResult render_path(const TraceScene& scene, const PathOptions& options);

/// Continues `film` (the scene's image size, every pixel with the same count n, as a finished
/// or stopped render_path leaves it, or as read back from a render state) with samples n, n+1,
/// ... up to options.spp: the result is bit-identical to an uninterrupted render of that many
/// samples with the same options. Throws std::invalid_argument for a film of another size,
/// unequal counts or more samples than options.spp.
PathResult render_path(const TraceScene& scene, const PathOptions& options, Film film);

/// Each pixel's estimated relative error from its own samples: the sample variance of the mean
/// against image::error_scale(mean); infinite for a pixel with fewer than 2 samples.
std::vector<float> relative_error(const Film& film);

}  // namespace illum::trace
