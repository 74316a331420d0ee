#include "util/progress.h"

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace isocut {

bool Progress::enabled()
{
    static const bool on = isatty(fileno(stderr)) && std::getenv("ISOCUT_NO_PROGRESS") == nullptr;
    return on;
}

Progress::Progress(std::string label, std::uint64_t total)
    : label_(std::move(label)), total_(total ? total : 1), start_(std::chrono::steady_clock::now()),
      lastDraw_(start_), enabled_(enabled())
{
}

Progress::~Progress()
{
    finish();
}

void Progress::advance(std::uint64_t units)
{
    const std::uint64_t done = done_.fetch_add(units, std::memory_order_relaxed) + units;
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    // Only redraw a few times a second; the lock is taken rarely.
    if (now - lastDraw_ < std::chrono::milliseconds(100)) return;
    std::unique_lock lock(drawMutex_, std::try_to_lock);
    if (!lock.owns_lock() || finished_) return;
    lastDraw_ = now;
    draw(done);
}

void Progress::finish()
{
    if (finished_.exchange(true)) return;
    if (!enabled_) return;
    // Only leave a finished bar behind when it was drawn at all (stage took a while).
    if (lastDraw_ != start_) {
        std::lock_guard lock(drawMutex_);
        draw(total_);
        std::fputc('\n', stderr);
    }
}

void Progress::draw(std::uint64_t done)
{
    const double f = done >= total_ ? 1.0 : double(done) / double(total_);
    const int width = 30;
    const int filled = int(f * width);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r%-24.24s [", label_.c_str());
    for (int i = 0; i < width; ++i) std::fputc(i < filled ? '#' : '.', stderr);
    std::fprintf(stderr, "] %3d%%  %.1fs", int(f * 100), secs);
    std::fflush(stderr);
}

}  // namespace isocut
