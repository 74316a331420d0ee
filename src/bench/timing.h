// Repeated timings summarised by their median and spread. The machine these
// benchmarks run on is shared and noisy, so a single run means little and a
// mean is pulled by outliers: every figure is the median of several runs,
// printed with its min–max and interquartile range. Ratios (hdda/flat,
// exact/linear, extract/cast) come from runs interleaved in one loop, so that
// load changes during a run hit both sides alike.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace isocut {

struct Timing {
    std::vector<double> seconds;  // every run, in the order taken
    double median = 0, min = 0, max = 0, q1 = 0, q3 = 0;

    static Timing of(std::vector<double> seconds);
    double ms() const { return median * 1e3; }
    // "12.3 ms (11.9–13.0)" style, in milliseconds.
    std::string text() const;
};

// Runs fn warmup times untimed, then repeats times, and summarises.
Timing timeRepeats(int repeats, const std::function<void()>& fn, int warmup = 1);

// Runs each function in turn, repeats rounds (round-robin, so slow phases of
// the machine fall on every side), after one untimed warm-up round.
std::vector<Timing> timeSideBySide(int repeats, const std::vector<std::function<void()>>& fns);

// Median of per-round ratios a[i] / b[i] of two side-by-side timings: steadier
// than the ratio of medians when the load changes between rounds.
double medianRatio(const Timing& a, const Timing& b);

// Least-squares slope of log(y) against log(x): the exponent of y ~ x^k.
double fittedExponent(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace isocut
