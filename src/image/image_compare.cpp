#include "image/image_compare.h"

#include "image/image_file.h"
#include "util/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace isocut {

namespace {

std::string sizeText(int w, int h, int c)
{
    return std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(c);
}

void requireSameShape(int wa, int ha, int ca, int wb, int hb, int cb)
{
    if (wa != wb || ha != hb || ca != cb)
        throw Error("cannot compare images of different sizes: " + sizeText(wa, ha, ca) + " and " +
                    sizeText(wb, hb, cb));
}

// Shared accumulation: diff(i) gives the absolute difference of value i.
template <typename Diff>
ImageDifference accumulate(std::size_t pixels, int channels, double tolerance, Diff diff)
{
    ImageDifference d;
    d.pixels = pixels;
    d.maxAbs.assign(std::size_t(channels), 0.0);
    d.meanAbs.assign(std::size_t(channels), 0.0);
    std::vector<double> sum(std::size_t(channels), 0.0);
    for (std::size_t p = 0; p < pixels; ++p) {
        bool over = false;
        for (int c = 0; c < channels; ++c) {
            const double e = diff(p * std::size_t(channels) + std::size_t(c));
            d.maxAbs[std::size_t(c)] = std::max(d.maxAbs[std::size_t(c)], e);
            sum[std::size_t(c)] += e;
            over = over || e > tolerance;
        }
        if (over) ++d.pixelsOverTolerance;
    }
    double all = 0.0;
    for (int c = 0; c < channels; ++c) {
        all += sum[std::size_t(c)];
        d.meanAbs[std::size_t(c)] = pixels ? sum[std::size_t(c)] / double(pixels) : 0.0;
    }
    d.meanAbsAll = pixels && channels ? all / (double(pixels) * channels) : 0.0;
    return d;
}

double floatDifference(float a, float b)
{
    if (a == b) return 0.0;  // equal infinities included
    if (std::isnan(a) && std::isnan(b)) return 0.0;
    if (!std::isfinite(a) || !std::isfinite(b)) return std::numeric_limits<double>::infinity();
    return std::abs(double(a) - double(b));
}

}  // namespace

double ImageDifference::maxAbsAll() const
{
    double m = 0.0;
    for (double v : maxAbs) m = std::max(m, v);
    return m;
}

ImageDifference compareImages(const Rgb8Image& a, const Rgb8Image& b, int tolerance)
{
    requireSameShape(a.width, a.height, 3, b.width, b.height, 3);
    if (a.rgb.size() != b.rgb.size())
        throw Error("cannot compare images: pixel data does not match their size");
    return accumulate(std::size_t(a.width) * std::size_t(a.height), 3, double(tolerance),
                      [&](std::size_t i) { return std::abs(double(a.rgb[i]) - double(b.rgb[i])); });
}

ImageDifference compareImages(const FloatImage& a, const FloatImage& b, double tolerance)
{
    requireSameShape(a.width, a.height, a.channels, b.width, b.height, b.channels);
    if (a.data.size() != b.data.size())
        throw Error("cannot compare images: pixel data does not match their size");
    return accumulate(std::size_t(a.width) * std::size_t(a.height), a.channels, tolerance,
                      [&](std::size_t i) { return floatDifference(a.data[i], b.data[i]); });
}

Rgb8Image differenceImage(const Rgb8Image& a, const Rgb8Image& b, int gain)
{
    requireSameShape(a.width, a.height, 3, b.width, b.height, 3);
    Rgb8Image out(a.width, a.height);
    for (std::size_t i = 0; i < out.rgb.size(); ++i) {
        const int d = std::abs(int(a.rgb[i]) - int(b.rgb[i])) * std::clamp(gain, 0, 255);
        out.rgb[i] = std::uint8_t(std::min(d, 255));
    }
    return out;
}

void writeDifferencePng(const std::filesystem::path& path, const Rgb8Image& a, const Rgb8Image& b, int gain)
{
    writePng(path, differenceImage(a, b, gain));
}

}  // namespace isocut
