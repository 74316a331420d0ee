#include "bench/timing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace isocut {

namespace {

double quantile(const std::vector<double>& sorted, double q)
{
    if (sorted.empty()) return 0;
    const double pos = q * double(sorted.size() - 1);
    const std::size_t i = std::size_t(pos);
    const double f = pos - double(i);
    return i + 1 < sorted.size() ? sorted[i] * (1 - f) + sorted[i + 1] * f : sorted[i];
}

double secondsOf(const std::function<void()>& fn)
{
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Timing Timing::of(std::vector<double> s)
{
    Timing t;
    t.seconds = s;
    std::sort(s.begin(), s.end());
    if (s.empty()) return t;
    t.min = s.front();
    t.max = s.back();
    t.median = quantile(s, 0.5);
    t.q1 = quantile(s, 0.25);
    t.q3 = quantile(s, 0.75);
    return t;
}

std::string Timing::text() const
{
    char buf[96];
    const double f = 1e3;
    const char* fmt = median * f < 10 ? "%.3g ms (%.3g–%.3g)" : "%.1f ms (%.1f–%.1f)";
    std::snprintf(buf, sizeof buf, fmt, median * f, min * f, max * f);
    return buf;
}

Timing timeRepeats(int repeats, const std::function<void()>& fn, int warmup)
{
    for (int i = 0; i < warmup; ++i) fn();
    std::vector<double> s;
    for (int i = 0; i < std::max(1, repeats); ++i) s.push_back(secondsOf(fn));
    return Timing::of(std::move(s));
}

std::vector<Timing> timeSideBySide(int repeats, const std::vector<std::function<void()>>& fns)
{
    for (const auto& fn : fns) fn();
    std::vector<std::vector<double>> s(fns.size());
    for (int r = 0; r < std::max(1, repeats); ++r)
        for (std::size_t i = 0; i < fns.size(); ++i) s[i].push_back(secondsOf(fns[i]));
    std::vector<Timing> out;
    for (auto& v : s) out.push_back(Timing::of(std::move(v)));
    return out;
}

double medianRatio(const Timing& a, const Timing& b)
{
    std::vector<double> r;
    for (std::size_t i = 0; i < std::min(a.seconds.size(), b.seconds.size()); ++i)
        if (b.seconds[i] > 0) r.push_back(a.seconds[i] / b.seconds[i]);
    return Timing::of(std::move(r)).median;
}

double fittedExponent(const std::vector<double>& x, const std::vector<double>& y)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
        if (!(x[i] > 0 && y[i] > 0)) continue;
        const double lx = std::log(x[i]), ly = std::log(y[i]);
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
        ++n;
    }
    const double den = n * sxx - sx * sx;
    return n >= 2 && den != 0 ? (n * sxy - sx * sy) / den : 0.0;
}

}  // namespace isocut
