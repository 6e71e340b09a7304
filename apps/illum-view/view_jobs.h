// "Render this view": the software rasterizer, the Whitted ray tracer or the path tracer on a
// copy of the viewer's scene, in a worker thread, so that the UI keeps running. A newer request
// (the view changed, or the user asked again) cancels the older one: its result is dropped, and
// the path tracer stops after its current pass.
#pragma once

#include "image/image.h"
#include "render/render.h"
#include "scene/memory.h"
#include "scene/scene.h"

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace illum::view {

class RenderJobs {
public:
    RenderJobs() = default;
    ~RenderJobs();
    RenderJobs(const RenderJobs&) = delete;
    RenderJobs& operator=(const RenderJobs&) = delete;

    /// Starts rendering `scene` (copied) with `renderer`, cancelling the job before. A render
    /// whose estimate (scene/memory.h: the copy, the renderer's structures, the image) exceeds
    /// `budget` is not started; the status says why.
    void start(const scene::Scene& scene, render::Renderer renderer, int path_spp = 64,
               const scene::MemoryBudget& budget = scene::memory_budget(std::nullopt));
    /// Cancels the running job, if any (the image shown so far stays).
    void cancel();

    struct Snapshot {
        image::Image image;    ///< linear
        std::string status;    ///< "rasterizer: 12 ms", "path: 16/64 spp", an error
        uint64_t version = 0;  ///< increases with every new image
    };
    /// The newest image (partial for the path tracer), if it is newer than `version`.
    std::optional<Snapshot> poll(uint64_t version);
    std::string status();
    bool running() const { return m_running.load(); }

private:
    void publish(uint64_t job, image::Image img, const std::string& status);
    void set_status(uint64_t job, const std::string& status);

    std::thread m_thread;
    std::atomic<uint64_t> m_job{0};  ///< the current job's number; older jobs are cancelled
    std::atomic<bool> m_running{false};
    std::mutex m_mutex;
    Snapshot m_latest{};
    std::string m_status;
};

}  // namespace illum::view
