// A progress bar for long stages, drawn on stderr only when it is a terminal
// (logs and CI see nothing). Thread-safe: parallel workers call advance().
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace isocut {

class Progress {
  public:
    // total: units of work; label: what is being done ("classify T=600").
    Progress(std::string label, std::uint64_t total);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void advance(std::uint64_t units = 1);
    void finish();

    // Whether bars are drawn at all (stderr is a tty and ISOCUT_NO_PROGRESS unset).
    static bool enabled();

  private:
    void draw(std::uint64_t done);

    std::string label_;
    std::uint64_t total_;
    std::atomic<std::uint64_t> done_{0};
    std::atomic<bool> finished_{false};
    std::mutex drawMutex_;
    std::chrono::steady_clock::time_point start_, lastDraw_;
    bool enabled_;
};

}  // namespace isocut
