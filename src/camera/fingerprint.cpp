#include "camera/fingerprint.h"

#include <bit>

namespace isocut {

namespace {

class Fnv1a {
  public:
    void bytes(std::uint64_t v, int n)
    {
        for (int i = 0; i < n; ++i) {
            h_ ^= (v >> (8 * i)) & 0xFF;
            h_ *= 0x100000001B3ull;
        }
    }
    void u32(std::uint32_t v) { bytes(v, 4); }
    void f64(double d)
    {
        if (d == 0.0) d = 0.0;  // -0.0 and 0.0 are the same camera
        bytes(std::bit_cast<std::uint64_t>(d), 8);
    }
    void vec(const glm::dvec3& v)
    {
        f64(v.x);
        f64(v.y);
        f64(v.z);
    }
    std::uint64_t value() const { return h_; }

  private:
    std::uint64_t h_ = 0xCBF29CE484222325ull;
};

}  // namespace

std::uint64_t fingerprint(const Camera& c)
{
    Fnv1a h;
    h.u32(1);  // serialisation version: bump when fields are added
    h.u32(c.projection == Projection::Perspective ? 0 : 1);
    h.vec(c.eye);
    h.vec(c.target);
    h.vec(c.up);
    h.f64(c.fovYDegrees);
    h.f64(c.viewWidth);
    h.u32(std::uint32_t(c.width));
    h.u32(std::uint32_t(c.height));
    return h.value();
}

}  // namespace isocut
