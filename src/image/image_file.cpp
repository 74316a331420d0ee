#include "image/image_file.h"

#include "util/atomic_file.h"
#include "util/error.h"

#include <OpenImageIO/imageio.h>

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

// Writes one image to tmp with the named OIIO format; path is the name users see in errors.
void writeWithOiio(const char* format, const fs::path& path, const fs::path& tmp, const OIIO::ImageSpec& spec,
                   const void* pixels)
{
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(format);
    if (!out)
        throw Error("cannot write " + quoted(path) + ": OpenImageIO has no " + format +
                    " writer: " + OIIO::geterror());
    if (!out->open(tmp.string(), spec)) throw Error("cannot write " + quoted(path) + ": " + out->geterror());
    const bool wrote = out->write_image(spec.format, pixels);
    const std::string writeError = wrote ? std::string() : out->geterror();
    if (!out->close() || !wrote)
        throw Error("cannot write " + quoted(path) + ": " + (wrote ? out->geterror() : writeError));
}

struct OpenedImage {
    std::unique_ptr<OIIO::ImageInput> in;
    OIIO::ImageSpec spec;
};

OpenedImage openForReading(const fs::path& path)
{
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw Error("cannot read image " + quoted(path) + ": no such file");
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path.string());
    if (!in) throw Error("cannot read image " + quoted(path) + ": " + OIIO::geterror());
    OIIO::ImageSpec spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw Error("cannot read image " + quoted(path) + ": it is empty");
    return {std::move(in), spec};
}

template <typename T>
std::vector<T> readPixels(const OpenedImage& img, const fs::path& path, OIIO::TypeDesc type)
{
    const auto& s = img.spec;
    std::vector<T> pixels(std::size_t(s.width) * std::size_t(s.height) * std::size_t(s.nchannels));
    if (!img.in->read_image(0, 0, 0, s.nchannels, type, pixels.data()))
        throw Error("cannot read image " + quoted(path) + ": " + img.in->geterror());
    return pixels;
}

}  // namespace

void writePng(const fs::path& path, const Rgb8Image& image)
{
    checkSize(path, image.width, image.height, 3, image.rgb.size(), "image");
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    writeAtomically(path,
                    [&](const fs::path& tmp) { writeWithOiio("png", path, tmp, spec, image.rgb.data()); });
}

void writeExr(const fs::path& path, const FloatImage& image)
{
    checkSize(path, image.width, image.height, image.channels, image.data.size(), "float image");
    if (image.channelNames.size() != std::size_t(image.channels))
        throw Error("cannot write " + quoted(path) + ": " + std::to_string(image.channels) +
                    " channels but " + std::to_string(image.channelNames.size()) + " channel names");
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
    spec.channelnames = image.channelNames;
    spec.attribute("compression", "zip");
    writeAtomically(
        path, [&](const fs::path& tmp) { writeWithOiio("openexr", path, tmp, spec, image.data.data()); });
}

FloatImage readImage(const fs::path& path)
{
    const OpenedImage img = openForReading(path);
    FloatImage out;
    out.width = img.spec.width;
    out.height = img.spec.height;
    out.channels = img.spec.nchannels;
    out.channelNames = img.spec.channelnames;
    out.channelNames.resize(std::size_t(out.channels));
    out.data = readPixels<float>(img, path, OIIO::TypeDesc::FLOAT);
    return out;
}

Rgb8Image readRgb8(const fs::path& path)
{
    const OpenedImage img = openForReading(path);
    const int n = img.spec.nchannels;
    if (n == 2) throw Error("cannot read " + quoted(path) + " as RGB: it has 2 channels (grey + alpha?)");
    const std::vector<std::uint8_t> pixels = readPixels<std::uint8_t>(img, path, OIIO::TypeDesc::UINT8);
    Rgb8Image out(img.spec.width, img.spec.height);
    const std::size_t count = std::size_t(out.width) * std::size_t(out.height);
    for (std::size_t i = 0; i < count; ++i)
        for (int c = 0; c < 3; ++c)
            out.rgb[i * 3 + std::size_t(c)] = pixels[i * std::size_t(n) + std::size_t(n == 1 ? 0 : c)];
    return out;
}

}  // namespace isocut
