// The viewer's background cast: one std::thread that casts the current view
// in passes while the frame loop stays responsive. The passes of a view run in
// order, each at its own image size (a quarter-resolution preview, then the
// full image, then the full hit buffer: the caller's cast function is told
// which pass it runs); each pass's result replaces the one before it. Each
// submit() starts a new generation; a newer view supersedes an older one: the
// cast in flight is told to stop through its CastControl (render/cast_image.h,
// polled per tile), whatever an outdated cast returns is discarded, and an
// outdated pass never starts.
//
// Previews only where someone sees them (setPreviewBudget): a view skips its
// previews when the view before it reached its full-size image (nothing
// superseded it first: the person waited for full frames, as a turn by
// steps does) and that image took no more than the budget, scaled to this
// view's pixels. Its full image then comes a preview sooner. A view that
// follows one superseded early (a drag faster than the full cast) keeps its
// preview, so a drag still shows an image at every move.
//
// Result is whatever the cast function returns (a CastImage, a HitBuffer):
// the worker only orders and hands over. The frame loop calls take() each
// frame; a script calls waitIdle() (or waitPass()) at its "wait-cast" points,
// which makes a replayed session independent of timing.
#pragma once

#include "camera/camera.h"
#include "render/cast_image.h"
#include "util/failure.h"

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
#include <vector>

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
    // The cast casts pass `pass` (an index into the passes) at camera's size,
    // polls control.cancel and reports control.progress (0..1).
    using Cast = std::function<Result(const Camera&, int pass, const CastControl& control)>;

    struct Frame {
        std::uint64_t generation = 0;
        int pass = 0;
        bool preview = false;  // cast smaller than the view
        bool last = false;     // the view's last pass: nothing more comes for it
        Camera camera;         // the camera the result was cast with
        std::optional<Result> result;
        std::string error;   // the cast's exception message; result is then empty
        double seconds = 0;  // cast time
    };

    struct Status {
        std::uint64_t generation = 0;  // of the newest submit
        bool busy = false;             // a pass of the newest generation is pending or running
        int pass = -1;                 // the running pass
        bool preview = false;          // the running pass is a preview
        double elapsed = 0;            // seconds since the running pass started
        double progress = 0;           // of the running pass, 0..1
    };

    // Passes by their image divisor, in order (1 = full size). A pass with a
    // divisor above 1 is skipped for views under 4 x divisor pixels each way.
    explicit CastWorker(std::vector<int> passDivisors) : divisors_(std::move(passDivisors))
    {
        if (divisors_.empty()) divisors_.push_back(1);
        for (int& d : divisors_) d = std::max(1, d);
        firstFull_ = int(std::find(divisors_.begin(), divisors_.end(), 1) - divisors_.begin());
        thread_ = std::thread([this] { run(); });
    }
    // A preview (previewDivisor > 1), then the full size.
    explicit CastWorker(int previewDivisor = 4)
        : CastWorker(previewDivisor > 1 ? std::vector<int>{previewDivisor, 1} : std::vector<int>{1})
    {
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

    int passCount() const { return int(divisors_.size()); }

    // The full-size image time under which a view's previews may be skipped
    // (see above); 0, the default, always casts them.
    void setPreviewBudget(double seconds)
    {
        std::lock_guard lock(mutex_);
        previewBudget_ = seconds;
    }
    // Views whose previews were skipped, since the worker started.
    std::uint64_t previewsSkipped() const
    {
        std::lock_guard lock(mutex_);
        return previewsSkipped_;
    }

    // A new view: supersedes everything submitted before. Returns its generation.
    std::uint64_t submit(const Camera& camera, Cast cast)
    {
        std::lock_guard lock(mutex_);
        // Before finishedPass_ is reset: whether the view this one replaces
        // reached its full image.
        const bool skip = skipPreviews(camera);
        ++generation_;
        cancel_ = true;  // whatever runs now is outdated
        job_ = Job{generation_, camera, std::move(cast), nextPass(camera, skip ? firstFull_ : 0)};
        if (skip && nextPass(camera, 0) < firstFull_) ++previewsSkipped_;
        ready_.reset();
        finishedPass_ = -1;
        wake_.notify_all();
        return generation_;
    }

    // The newest result of the newest generation not taken yet (a later pass
    // replaces an earlier one not yet taken).
    std::optional<Frame> take()
    {
        std::lock_guard lock(mutex_);
        std::optional<Frame> f = std::move(ready_);
        ready_.reset();
        return f;
    }

    // Blocks until the newest generation's last pass is done (its frame then
    // waits in take()).
    void waitIdle()
    {
        std::unique_lock lock(mutex_);
        done_.wait(lock, [this] { return !job_ && !running_; });
    }

    // Blocks until the newest generation has finished pass `pass` or a later
    // one (or has nothing more to cast); its frame then waits in take().
    void waitPass(int pass)
    {
        std::unique_lock lock(mutex_);
        done_.wait(lock, [&] { return finishedPass_ >= pass || (!job_ && !running_); });
    }

    Status status() const
    {
        std::lock_guard lock(mutex_);
        Status s;
        s.generation = generation_;
        s.busy = job_.has_value() || (running_ && runningGeneration_ == generation_);
        if (running_) {
            s.pass = runningPass_;
            s.preview = divisors_[std::size_t(runningPass_)] > 1;
            s.elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
        }
        s.progress = progress_.load();
        return s;
    }

  private:
    using Clock = std::chrono::steady_clock;
    struct Job {
        std::uint64_t generation;
        Camera camera;
        Cast cast;
        int pass;  // the next pass to cast
    };

    // Under the lock, before submit() replaces the newest view.
    bool skipPreviews(const Camera& camera) const
    {
        if (!(previewBudget_ > 0.0) || fullPixels_ == 0) return false;  // no full image yet
        if (finishedPass_ < firstFull_) return false;                   // superseded before its full image
        const double pixels = double(camera.width) * double(camera.height);
        return fullSeconds_ * pixels / double(fullPixels_) <= previewBudget_;
    }

    // The first pass from `from` on that this view casts (passCount() = none).
    int nextPass(const Camera& camera, int from) const
    {
        for (int p = from; p < passCount(); ++p) {
            const int d = divisors_[std::size_t(p)];
            if (d == 1 || (camera.width >= 4 * d && camera.height >= 4 * d)) return p;
        }
        return passCount();
    }

    void run()
    {
        std::unique_lock lock(mutex_);
        for (;;) {
            wake_.wait(lock, [this] { return stop_ || job_.has_value(); });
            if (stop_) return;
            Job& job = *job_;
            const int pass = job.pass;
            const int divisor = divisors_[std::size_t(pass)];
            const Camera camera = divisor > 1 ? previewCamera(job.camera, divisor) : job.camera;
            const std::uint64_t generation = job.generation;
            Cast cast = job.cast;
            job.pass = nextPass(job.camera, pass + 1);
            const bool last = job.pass >= passCount();
            if (last) job_.reset();
            running_ = true;
            runningGeneration_ = generation;
            runningPass_ = pass;
            started_ = Clock::now();
            cancel_ = false;
            progress_ = 0.0;
            lock.unlock();

            Frame f;
            f.generation = generation;
            f.pass = pass;
            f.preview = divisor > 1;
            f.last = last;
            f.camera = camera;
            const auto t0 = Clock::now();
            try {
                CastControl control;
                control.cancel = &cancel_;
                control.progress = [this](double p) { progress_ = p; };
                f.result.emplace(cast(camera, pass, control));
            } catch (const std::exception& e) {
                f.error = failureMessage(e);
            }
            f.seconds = std::chrono::duration<double>(Clock::now() - t0).count();

            lock.lock();
            running_ = false;
            if (generation == generation_) {
                const bool failed = !f.error.empty();
                if (failed) {
                    f.last = true;
                    job_.reset();  // a failed pass would fail in the later ones too
                }
                if (!failed && pass == firstFull_) {
                    fullSeconds_ = f.seconds;
                    fullPixels_ = std::uint64_t(camera.width) * std::uint64_t(camera.height);
                }
                // An earlier pass never replaces a later one of the same view.
                if (!(ready_ && ready_->generation == generation && ready_->pass > pass))
                    ready_ = std::move(f);
                finishedPass_ = pass;
            }
            done_.notify_all();
        }
    }

    std::vector<int> divisors_;
    int firstFull_ = 0;  // the first pass at full size
    double previewBudget_ = 0.0;
    // The newest first full-size pass that finished uncancelled: its time and pixels.
    double fullSeconds_ = 0.0;
    std::uint64_t fullPixels_ = 0;
    std::uint64_t previewsSkipped_ = 0;
    mutable std::mutex mutex_;
    std::condition_variable wake_, done_;
    std::optional<Job> job_;
    std::optional<Frame> ready_;
    std::uint64_t generation_ = 0;
    int finishedPass_ = -1;  // of the newest generation
    bool running_ = false;
    int runningPass_ = 0;
    std::uint64_t runningGeneration_ = 0;
    Clock::time_point started_;
    bool stop_ = false;
    std::atomic<bool> cancel_{false};
    std::atomic<double> progress_{0.0};
    std::thread thread_;
};

}  // namespace isocut
