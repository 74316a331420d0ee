#include "image/image_file.h"

#include "util/atomic_file.h"
#include "util/error.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfTestFile.h>
#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace isocut {

namespace fs = std::filesystem;

namespace {

std::string quoted(const fs::path& p)
{
    return "'" + p.string() + "'";
}

void checkSize(const fs::path& path, int width, int height, int channels, std::size_t have, const char* what)
{
    if (width <= 0 || height <= 0 || channels <= 0)
        throw Error("cannot write " + quoted(path) + ": empty " + what + " (" + std::to_string(width) + "x" +
                    std::to_string(height) + ", " + std::to_string(channels) + " channels)");
    const std::size_t need = std::size_t(width) * std::size_t(height) * std::size_t(channels);
    if (have != need)
        throw Error("cannot write " + quoted(path) + ": " + what + " holds " + std::to_string(have) +
                    " values, " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                    std::to_string(channels) + " needs " + std::to_string(need));
}

// libpng's error callback: keeps the message and returns to the setjmp in
// writeFastPng (libpng's own error model; no C++ object lives across it).
void onPngError(png_structp png, png_const_charp text)
{
    char* message = static_cast<char*>(png_get_error_ptr(png));
    std::snprintf(message, 200, "%s", text);
    png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}

// An 8-bit RGB PNG at zlib level 1 with the Sub and Up filters: a 1024²
// render writes in a fifth of the time of libpng's defaults (level 6, every
// filter tried per row) for 12% more bytes (BENCHMARKS.md, "Start-up").
// Plain C state only between setjmp and longjmp. False with message set on failure.
bool writeFastPng(const char* file, const std::uint8_t* rgb, png_uint_32 width, png_uint_32 height,
                  char* message)
{
    FILE* f = std::fopen(file, "wb");
    if (!f) {
        std::snprintf(message, 200, "%s", std::strerror(errno));
        return false;
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, message, onPngError, onPngWarning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        std::snprintf(message, 200, "libpng could not allocate its state");
        png_destroy_write_struct(&png, &info);
        std::fclose(f);
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        std::fclose(f);
        return false;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB | PNG_FILTER_UP);
    png_write_info(png, info);
    for (png_uint_32 y = 0; y < height; ++y) png_write_row(png, rgb + std::size_t(y) * width * 3);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    if (std::fclose(f) != 0) {
        std::snprintf(message, 200, "%s", std::strerror(errno));
        return false;
    }
    return true;
}

// libpng's simplified API: one struct, no longjmp; its message is kept in the struct.
std::string pngMessage(const png_image& img)
{
    return img.message[0] ? std::string(img.message) : std::string("libpng failed");
}

// The image's format at 8 bits per channel (a 16-bit file is refused: isocut
// writes 8-bit PNGs, and libpng would convert a 16-bit one through its gamma).
png_uint_32 pngBeginRead(png_image& img, const fs::path& path)
{
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw Error("cannot read image " + quoted(path) + ": no such file");
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path.c_str()))
        throw Error("cannot read image " + quoted(path) + ": " + pngMessage(img));
    if (img.format & PNG_FORMAT_FLAG_LINEAR) {
        png_image_free(&img);
        throw Error("cannot read image " + quoted(path) + ": a 16-bit PNG (8-bit PNG and OpenEXR are read)");
    }
    if (img.width == 0 || img.height == 0) {
        png_image_free(&img);
        throw Error("cannot read image " + quoted(path) + ": it is empty");
    }
    return img.format & (PNG_FORMAT_FLAG_COLOR | PNG_FORMAT_FLAG_ALPHA);
}

std::vector<std::uint8_t> pngFinishRead(png_image& img, const fs::path& path, png_uint_32 format)
{
    img.format = format;
    std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(img));
    if (!png_image_finish_read(&img, nullptr, pixels.data(), 0, nullptr))
        throw Error("cannot read image " + quoted(path) + ": " + pngMessage(img));
    return pixels;
}

// Channel names as OpenEXR viewers and OpenImageIO call them.
std::vector<std::string> pngChannelNames(png_uint_32 format)
{
    const bool colour = format & PNG_FORMAT_FLAG_COLOR, alpha = format & PNG_FORMAT_FLAG_ALPHA;
    std::vector<std::string> names =
        colour ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"};
    if (alpha) names.push_back("A");
    return names;
}

bool isPngFile(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    return in && std::memcmp(magic, "\x89PNG\r\n\x1a\n", 8) == 0;
}

FloatImage readExr(const fs::path& path)
{
    try {
        Imf::InputFile in(path.c_str());
        const Imath::Box2i window = in.header().dataWindow();
        const long long w = (long long)window.max.x - window.min.x + 1;
        const long long h = (long long)window.max.y - window.min.y + 1;
        if (w <= 0 || h <= 0 || w > INT32_MAX || h > INT32_MAX)
            throw Error("cannot read image " + quoted(path) + ": it is empty");
        std::vector<std::string> names;
        for (auto c = in.header().channels().begin(); c != in.header().channels().end(); ++c)
            names.push_back(c.name());
        if (names.empty()) throw Error("cannot read image " + quoted(path) + ": it has no channels");
        FloatImage out(int(w), int(h), names);
        const std::size_t px = sizeof(float) * std::size_t(out.channels);
        const std::size_t row = px * std::size_t(w);
        // The frame buffer is addressed by data-window coordinates: shift the
        // base so that (min.x, min.y) lands on the first pixel.
        char* base = reinterpret_cast<char*>(out.data.data()) -
                     std::ptrdiff_t(window.min.x) * std::ptrdiff_t(px) -
                     std::ptrdiff_t(window.min.y) * std::ptrdiff_t(row);
        Imf::FrameBuffer frame;
        for (std::size_t c = 0; c < names.size(); ++c)
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), px, row));
        in.setFrameBuffer(frame);
        in.readPixels(window.min.y, window.max.y);
        return out;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error("cannot read image " + quoted(path) + ": " + e.what());
    }
}

}  // namespace

void writePng(const fs::path& path, const Rgb8Image& image)
{
    checkSize(path, image.width, image.height, 3, image.rgb.size(), "image");
    writeAtomically(path, [&](const fs::path& tmp) {
        char message[200] = "";
        if (!writeFastPng(tmp.c_str(), image.rgb.data(), png_uint_32(image.width), png_uint_32(image.height),
                          message))
            throw Error("cannot write " + quoted(path) + ": " + message);
    });
}

void writeExr(const fs::path& path, const FloatImage& image)
{
    checkSize(path, image.width, image.height, image.channels, image.data.size(), "float image");
    if (image.channelNames.size() != std::size_t(image.channels))
        throw Error("cannot write " + quoted(path) + ": " + std::to_string(image.channels) +
                    " channels but " + std::to_string(image.channelNames.size()) + " channel names");
    for (std::size_t c = 0; c < image.channelNames.size(); ++c) {
        const std::string& name = image.channelNames[c];
        if (name.empty())
            throw Error("cannot write " + quoted(path) + ": channel " + std::to_string(c) + " has no name");
        if (std::count(image.channelNames.begin(), image.channelNames.end(), name) > 1)
            throw Error("cannot write " + quoted(path) + ": two channels are named '" + name + "'");
    }
    writeAtomically(path, [&](const fs::path& tmp) {
        try {
            Imf::Header header(image.width, image.height);
            header.compression() = Imf::ZIP_COMPRESSION;
            const std::size_t px = sizeof(float) * std::size_t(image.channels);
            const std::size_t row = px * std::size_t(image.width);
            // OpenEXR reads through the slices and never writes to them.
            char* base = const_cast<char*>(reinterpret_cast<const char*>(image.data.data()));
            Imf::FrameBuffer frame;
            for (std::size_t c = 0; c < image.channelNames.size(); ++c) {
                header.channels().insert(image.channelNames[c], Imf::Channel(Imf::FLOAT));
                frame.insert(image.channelNames[c],
                             Imf::Slice(Imf::FLOAT, base + c * sizeof(float), px, row));
            }
            Imf::OutputFile out(tmp.c_str(), header);
            out.setFrameBuffer(frame);
            out.writePixels(image.height);
        } catch (const std::exception& e) {
            throw Error("cannot write " + quoted(path) + ": " + e.what());
        }
    });
}

FloatImage readImage(const fs::path& path)
{
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw Error("cannot read image " + quoted(path) + ": no such file");
    if (!isPngFile(path)) {
        if (!Imf::isOpenExrFile(path.c_str()))
            throw Error("cannot read image " + quoted(path) + ": neither a PNG nor an OpenEXR file");
        return readExr(path);
    }
    png_image img{};
    const png_uint_32 format = pngBeginRead(img, path);
    const std::vector<std::uint8_t> pixels = pngFinishRead(img, path, format);
    FloatImage out(int(img.width), int(img.height), pngChannelNames(format));
    for (std::size_t i = 0; i < pixels.size(); ++i) out.data[i] = float(pixels[i]) / 255.0f;
    return out;
}

Rgb8Image readRgb8(const fs::path& path)
{
    std::error_code ec;
    if (fs::is_regular_file(path, ec) && !isPngFile(path)) {
        // OpenEXR (or a refusal): its floats in [0, 1] rounded to bytes.
        const FloatImage f = readImage(path);
        if (f.channels == 2)
            throw Error("cannot read " + quoted(path) + " as RGB: it has 2 channels (grey + alpha?)");
        // R, G, B by name where the file has all three, else its first channels
        // (one channel: grey, replicated).
        const int r = f.channelIndex("R"), g = f.channelIndex("G"), b = f.channelIndex("B");
        const bool named = r >= 0 && g >= 0 && b >= 0;
        const int from[3] = {named ? r : 0, named ? g : std::min(1, f.channels - 1),
                             named ? b : std::min(2, f.channels - 1)};
        Rgb8Image out(f.width, f.height);
        for (int y = 0; y < f.height; ++y)
            for (int x = 0; x < f.width; ++x)
                for (int c = 0; c < 3; ++c) {
                    const float v = f.at(x, y, from[c]);
                    out.rgb[(std::size_t(y) * std::size_t(f.width) + std::size_t(x)) * 3 + std::size_t(c)] =
                        std::uint8_t(std::lround(std::clamp(std::isnan(v) ? 0.0f : v, 0.0f, 1.0f) * 255.0f));
                }
        return out;
    }
    png_image img{};
    const png_uint_32 format = pngBeginRead(img, path);
    if (format == PNG_FORMAT_GA) {
        png_image_free(&img);
        throw Error("cannot read " + quoted(path) + " as RGB: it has 2 channels (grey + alpha?)");
    }
    // Read as the file holds it (grey, RGB or RGBA); grey is replicated and
    // alpha dropped here, not composited by libpng.
    const std::vector<std::uint8_t> pixels = pngFinishRead(img, path, format);
    const int n = int(PNG_IMAGE_PIXEL_CHANNELS(format));
    Rgb8Image out(int(img.width), int(img.height));
    const std::size_t count = std::size_t(out.width) * std::size_t(out.height);
    for (std::size_t i = 0; i < count; ++i)
        for (int c = 0; c < 3; ++c)
            out.rgb[i * 3 + std::size_t(c)] = pixels[i * std::size_t(n) + std::size_t(n == 1 ? 0 : c)];
    return out;
}

}  // namespace isocut
