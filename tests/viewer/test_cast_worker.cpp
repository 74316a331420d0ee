#include "viewer/cast_worker.h"

#include "util/error.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

using namespace isocut;

namespace {

Camera cameraOf(int w, int h)
{
    Camera c;
    c.width = w;
    c.height = h;
    return c;
}

// A cast that reports the size it was asked for.
int sizeCast(const Camera& c)
{
    return c.width * 10000 + c.height;
}

}  // namespace

TEST(CastWorker, PreviewThenFullResolution)
{
    CastWorker<int> worker(4);
    const auto g = worker.submit(cameraOf(256, 128),
                                 [](const Camera& c, int, const CastControl&) { return sizeCast(c); });
    worker.waitIdle();
    auto f = worker.take();
    ASSERT_TRUE(f);
    // The full image replaced the untaken preview.
    EXPECT_FALSE(f->preview);
    EXPECT_EQ(f->generation, g);
    EXPECT_EQ(*f->result, 256 * 10000 + 128);
    EXPECT_FALSE(worker.take());
    EXPECT_FALSE(worker.status().busy);
}

TEST(CastWorker, PreviewComesFirstAtAQuarterOfTheSize)
{
    CastWorker<int> worker(4);
    std::promise<void> release;
    std::shared_future<void> gate = release.get_future().share();
    std::atomic<int> calls{0};
    worker.submit(cameraOf(256, 128), [&](const Camera& c, int, const CastControl&) {
        if (calls++ == 1) gate.wait();  // hold the full cast
        return sizeCast(c);
    });
    std::optional<CastWorker<int>::Frame> f;
    for (int i = 0; i < 2000 && !f; ++i) {
        f = worker.take();
        if (!f) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_TRUE(f);
    EXPECT_TRUE(f->preview);
    EXPECT_EQ(*f->result, 64 * 10000 + 32);
    EXPECT_EQ(f->camera.width, 64);
    EXPECT_TRUE(worker.status().busy);
    release.set_value();
    worker.waitIdle();
    f = worker.take();
    ASSERT_TRUE(f);
    EXPECT_FALSE(f->preview);
    EXPECT_EQ(*f->result, 256 * 10000 + 128);
    EXPECT_EQ(calls.load(), 2);
}

// The viewer's passes: a preview image, the full image, the full buffer. Each
// pass is told its index and comes out in order; waitPass returns once the
// asked pass is done, while later ones still run; a newer view cancels the
// pass in flight and the rest of the old view never runs.
TEST(CastWorker, PassesRunInOrderAndWaitPassStopsAtOne)
{
    CastWorker<int> worker(std::vector<int>{4, 1, 1});
    EXPECT_EQ(worker.passCount(), 3);
    std::promise<void> release;
    std::shared_future<void> gate = release.get_future().share();
    std::mutex m;
    std::vector<std::pair<int, int>> seen;  // (pass, width)
    worker.submit(cameraOf(256, 128), [&](const Camera& c, int pass, const CastControl& control) {
        {
            const std::lock_guard lock(m);
            seen.emplace_back(pass, c.width);
        }
        if (pass == 2) {
            // The buffer pass: held until the test lets it go or a newer view cancels it.
            while (!control.cancel->load() &&
                   gate.wait_for(std::chrono::milliseconds(1)) != std::future_status::ready) {
            }
        }
        return pass * 1000000 + sizeCast(c);
    });
    worker.waitPass(1);
    auto f = worker.take();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->pass, 1);
    EXPECT_FALSE(f->preview);
    EXPECT_FALSE(f->last);
    EXPECT_EQ(*f->result, 1000000 + 256 * 10000 + 128);
    EXPECT_TRUE(worker.status().busy);  // the buffer pass still runs
    release.set_value();
    worker.waitIdle();
    f = worker.take();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->pass, 2);
    EXPECT_TRUE(f->last);
    const std::lock_guard lock(m);
    ASSERT_EQ(seen.size(), 3u);
    EXPECT_EQ(seen[0], std::make_pair(0, 64));
    EXPECT_EQ(seen[1], std::make_pair(1, 256));
    EXPECT_EQ(seen[2], std::make_pair(2, 256));
}

TEST(CastWorker, ANewerViewCancelsTheLaterPassesOfTheOldOne)
{
    CastWorker<int> worker(std::vector<int>{1, 1});
    std::atomic<int> buffersDone{0};
    std::atomic<bool> inBuffer{false};
    worker.submit(cameraOf(100, 100), [&](const Camera& c, int pass, const CastControl& control) {
        if (pass == 1) {
            inBuffer = true;
            while (!control.cancel->load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
            return -1;  // cancelled
        }
        return sizeCast(c);
    });
    while (!inBuffer.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const auto g = worker.submit(cameraOf(20, 10), [&](const Camera& c, int pass, const CastControl&) {
        if (pass == 1) ++buffersDone;
        return pass * 1000000 + sizeCast(c);
    });
    worker.waitIdle();
    auto f = worker.take();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->generation, g);
    EXPECT_EQ(*f->result, 1000000 + 20 * 10000 + 10);  // the old view's -1 never shows
    EXPECT_EQ(buffersDone.load(), 1);
}

TEST(CastWorker, ANewerViewDiscardsTheOutdatedCast)
{
    CastWorker<int> worker(1);  // no preview
    std::promise<void> release;
    std::shared_future<void> gate = release.get_future().share();
    std::atomic<int> started{0};
    worker.submit(cameraOf(100, 100), [&](const Camera& c, int, const CastControl&) {
        ++started;
        gate.wait();
        return sizeCast(c);
    });
    while (started.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const auto g2 =
        worker.submit(cameraOf(50, 40), [](const Camera& c, int, const CastControl&) { return sizeCast(c); });
    const auto g3 = worker.submit(cameraOf(30, 20), [](const Camera& c, int, const CastControl&) {
        return sizeCast(c);
    });  // g2 never starts
    release.set_value();
    worker.waitIdle();
    auto f = worker.take();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->generation, g3);
    EXPECT_GT(g3, g2);
    EXPECT_EQ(*f->result, 30 * 10000 + 20);
    EXPECT_FALSE(worker.take());
}

TEST(CastWorker, ANewerViewCancelsTheCastInFlight)
{
    CastWorker<int> worker(1);
    std::atomic<int> started{0};
    std::atomic<bool> sawCancel{false};
    worker.submit(cameraOf(100, 100), [&](const Camera& c, int, const CastControl& control) {
        ++started;
        control.progress(0.5);
        // A cast that ends only when told to, as a cast polling per tile.
        while (!control.cancel->load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        sawCancel = true;
        return sizeCast(c);
    });
    while (worker.status().progress != 0.5) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const auto g =
        worker.submit(cameraOf(20, 10), [](const Camera& c, int, const CastControl&) { return sizeCast(c); });
    worker.waitIdle();
    EXPECT_TRUE(sawCancel.load());
    auto f = worker.take();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->generation, g);
    EXPECT_EQ(*f->result, 20 * 10000 + 10);
}

TEST(CastWorker, ACastErrorIsReportedAndTheWorkerGoesOn)
{
    CastWorker<int> worker(4);
    worker.submit(cameraOf(256, 256), [](const Camera&, int, const CastControl&) -> int {
        throw Error("threshold 1e9 is above the data");
    });
    worker.waitIdle();
    auto f = worker.take();
    ASSERT_TRUE(f);
    EXPECT_FALSE(f->result);
    EXPECT_EQ(f->error, "threshold 1e9 is above the data");
    worker.submit(cameraOf(8, 8), [](const Camera& c, int, const CastControl&) {
        return sizeCast(c);
    });  // too small for a preview
    worker.waitIdle();
    f = worker.take();
    ASSERT_TRUE(f);
    EXPECT_FALSE(f->preview);
    EXPECT_EQ(*f->result, 8 * 10000 + 8);
}

TEST(CastWorker, PreviewCameraKeepsTheView)
{
    Camera c = cameraOf(1024, 768);
    c.fovYDegrees = 42;
    const Camera p = previewCamera(c, 4);
    EXPECT_EQ(p.width, 256);
    EXPECT_EQ(p.height, 192);
    EXPECT_EQ(p.fovYDegrees, 42);
    EXPECT_EQ(p.eye, c.eye);
    EXPECT_EQ(previewCamera(cameraOf(3, 2), 4).width, 1);
}

namespace {

// The passes a worker ran, in order, each as (generation's index, pass).
struct PassLog {
    std::mutex m;
    std::vector<std::pair<int, int>> seen;
    void add(int view, int pass)
    {
        const std::lock_guard lock(m);
        seen.emplace_back(view, pass);
    }
    std::vector<int> passesOf(int view)
    {
        const std::lock_guard lock(m);
        std::vector<int> out;
        for (const auto& [v, p] : seen)
            if (v == view) out.push_back(p);
        return out;
    }
};

}  // namespace

// With a budget, a view after one that reached its full image in time casts
// no preview; after one superseded before its full image, or one whose full
// image took longer than the budget (scaled to the pixels), it does; with no
// budget it always does.
TEST(CastWorker, PreviewsOnlyWhereTheFullImageIsSlowOrOvertaken)
{
    using std::chrono::milliseconds;
    PassLog log;
    std::atomic<int> fullMs{1};
    CastWorker<int> worker(std::vector<int>{4, 1});
    const auto cast = [&](int view) {
        return [&, view](const Camera& c, int pass, const CastControl& control) {
            log.add(view, pass);
            if (pass == 1) {
                const auto end = std::chrono::steady_clock::now() + milliseconds(fullMs.load());
                while (std::chrono::steady_clock::now() < end && !control.cancel->load())
                    std::this_thread::sleep_for(milliseconds(1));
            }
            return sizeCast(c);
        };
    };
    const Camera view = cameraOf(256, 128);

    // No budget: previews every time.
    worker.submit(view, cast(0));
    worker.waitIdle();
    worker.submit(view, cast(1));
    worker.waitIdle();
    EXPECT_EQ(log.passesOf(1), (std::vector<int>{0, 1}));

    // A budget far above the full image's time: the next view skips its preview.
    worker.setPreviewBudget(10.0);
    worker.submit(view, cast(2));
    worker.waitIdle();
    EXPECT_EQ(log.passesOf(2), (std::vector<int>{1}));
    EXPECT_EQ(worker.previewsSkipped(), 1u);
    auto f = worker.take();
    ASSERT_TRUE(f);
    EXPECT_FALSE(f->preview);

    // Overtaken: a view replaced while its full image is cast; the one after
    // it previews again.
    fullMs = 2000;
    worker.submit(view, cast(3));  // skips (view 2 reached its full image)
    for (int i = 0; i < 2000 && log.passesOf(3).empty(); ++i) std::this_thread::sleep_for(milliseconds(1));
    worker.submit(view, cast(4));  // view 3 never finished: preview
    fullMs = 1;
    worker.waitIdle();
    EXPECT_EQ(log.passesOf(3), (std::vector<int>{1}));
    EXPECT_EQ(log.passesOf(4), (std::vector<int>{0, 1}));

    // A full image slower than the budget: previews stay.
    worker.setPreviewBudget(0.05);
    fullMs = 120;
    worker.submit(view, cast(5));  // view 4's full image was fast: skips
    worker.waitIdle();
    worker.submit(view, cast(6));  // view 5's took 120 ms > 50: preview
    worker.waitIdle();
    EXPECT_EQ(log.passesOf(5), (std::vector<int>{1}));
    EXPECT_EQ(log.passesOf(6), (std::vector<int>{0, 1}));

    // Scaled by the pixels: 30 ms at this size is within 50 ms, at twice the
    // pixels each way (120 ms) it is not.
    fullMs = 30;
    worker.submit(view, cast(7));
    worker.waitIdle();
    worker.submit(cameraOf(512, 256), cast(8));
    worker.waitIdle();
    EXPECT_EQ(log.passesOf(8), (std::vector<int>{0, 1}));
    worker.submit(view, cast(9));  // view 8's 30 ms at 4x the pixels: ~8 ms here
    worker.waitIdle();
    EXPECT_EQ(log.passesOf(9), (std::vector<int>{1}));
}
