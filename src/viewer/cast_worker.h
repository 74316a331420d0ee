// The viewer's background cast: one std::thread that casts the current view,
// a quarter-resolution preview first and then the full image, while the frame
// loop stays responsive. Each submit() starts a new generation; a newer view
// supersedes an older one: the cast in flight is told to stop through its
// CastControl (render/cast_buffer.h, polled per tile), whatever an outdated
// cast returns is discarded, and an outdated full cast never starts.
//
// Result is whatever the cast function returns (a CastImage, a HitBuffer):
// the worker only orders and hands over. The frame loop calls take() each
// frame; a script calls waitIdle() at its "wait-cast" points, which makes a
// replayed session independent of timing.
#pragma once

#include "camera/camera.h"
#include "render/cast_buffer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

namespace isocut {

// The preview camera: the same view with the image divided by divisor (at
// least one pixel each way).
inline Camera previewCamera(Camera camera, int divisor)
{
    camera.width = std::max(1, camera.width / divisor);
    camera.height = std::max(1, camera.height / divisor);
    return camera;
}

template <class Result> class CastWorker {
  public:
    // The cast polls control.cancel and reports control.progress (0..1).
    using Cast = std::function<Result(const Camera&, const CastControl& control)>;

    struct Frame {
        std::uint64_t generation = 0;
        bool preview = false;
        Camera camera;  // the camera the result was cast with
        std::optional<Result> result;
        std::string error;   // the cast's exception message; result is then empty
        double seconds = 0;  // cast time
    };

    struct Status {
        std::uint64_t generation = 0;  // of the newest submit
        bool busy = false;             // a cast of the newest generation is pending or running
        bool preview = false;          // the running cast is the preview
        double elapsed = 0;            // seconds since the running cast started
        double progress = 0;           // of the running cast, 0..1
    };

    // previewDivisor 1 = no preview.
    explicit CastWorker(int previewDivisor = 4) : divisor_(std::max(1, previewDivisor))
    {
        thread_ = std::thread([this] { run(); });
    }
    ~CastWorker()
    {
        {
            std::lock_guard lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        thread_.join();
    }
    CastWorker(const CastWorker&) = delete;
    CastWorker& operator=(const CastWorker&) = delete;

    // A new view: supersedes everything submitted before. Returns its generation.
    std::uint64_t submit(const Camera& camera, Cast cast)
    {
        std::lock_guard lock(mutex_);
        ++generation_;
        cancel_ = true;  // whatever runs now is outdated
        job_ = Job{generation_, camera, std::move(cast),
                   divisor_ > 1 && camera.width >= 4 * divisor_ && camera.height >= 4 * divisor_};
        ready_.reset();
        wake_.notify_all();
        return generation_;
    }

    // The newest result of the newest generation not taken yet (a full image
    // replaces a preview not yet taken).
    std::optional<Frame> take()
    {
        std::lock_guard lock(mutex_);
        std::optional<Frame> f = std::move(ready_);
        ready_.reset();
        return f;
    }

    // Blocks until the newest generation's full cast is done (its frame then
    // waits in take()).
    void waitIdle()
    {
        std::unique_lock lock(mutex_);
        done_.wait(lock, [this] { return !job_ && !running_; });
    }

    Status status() const
    {
        std::lock_guard lock(mutex_);
        Status s;
        s.generation = generation_;
        s.busy = job_.has_value() || (running_ && runningGeneration_ == generation_);
        s.preview = running_ && runningPreview_;
        if (running_) s.elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
        s.progress = progress_.load();
        return s;
    }

  private:
    using Clock = std::chrono::steady_clock;
    struct Job {
        std::uint64_t generation;
        Camera camera;
        Cast cast;
        bool preview;  // the preview is still to be cast
    };

    void run()
    {
        std::unique_lock lock(mutex_);
        for (;;) {
            wake_.wait(lock, [this] { return stop_ || job_.has_value(); });
            if (stop_) return;
            Job& job = *job_;
            const bool preview = job.preview;
            const Camera camera = preview ? previewCamera(job.camera, divisor_) : job.camera;
            const std::uint64_t generation = job.generation;
            Cast cast = job.cast;
            if (preview)
                job.preview = false;
            else
                job_.reset();
            running_ = true;
            runningGeneration_ = generation;
            runningPreview_ = preview;
            started_ = Clock::now();
            cancel_ = false;
            progress_ = 0.0;
            lock.unlock();

            Frame f;
            f.generation = generation;
            f.preview = preview;
            f.camera = camera;
            const auto t0 = Clock::now();
            try {
                CastControl control;
                control.cancel = &cancel_;
                control.progress = [this](double p) { progress_ = p; };
                f.result.emplace(cast(camera, control));
            } catch (const std::exception& e) {
                f.error = e.what();
            }
            f.seconds = std::chrono::duration<double>(Clock::now() - t0).count();

            lock.lock();
            running_ = false;
            if (generation == generation_) {
                const bool failed = !f.error.empty();
                // A preview never replaces a full image of the same view.
                if (!(f.preview && ready_ && !ready_->preview)) ready_ = std::move(f);
                if (failed) job_.reset();  // a failed preview would fail at full size too
            }
            if (!job_) done_.notify_all();
        }
    }

    const int divisor_;
    mutable std::mutex mutex_;
    std::condition_variable wake_, done_;
    std::optional<Job> job_;
    std::optional<Frame> ready_;
    std::uint64_t generation_ = 0;
    bool running_ = false;
    bool runningPreview_ = false;
    std::uint64_t runningGeneration_ = 0;
    Clock::time_point started_;
    bool stop_ = false;
    std::atomic<bool> cancel_{false};
    std::atomic<double> progress_{0.0};
    std::thread thread_;
};

}  // namespace isocut
