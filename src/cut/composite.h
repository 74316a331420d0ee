// Front-to-back compositing of translucent hits: each hit's colour is added
// with weight (1 − A)·opacity and A grows by the same weight, so a ray can stop
// once A is close enough to 1 that nothing behind can change a byte. The
// extraction and a direct cast both composite through this, in depth order.
#pragma once

#include "shade/rgb.h"

namespace isocut {

class FrontToBack {
  public:
    // Beyond this the remaining weight, < 1/510, moves no channel by half a byte.
    static constexpr float kOpaque = 1.0f - 1.0f / 512.0f;

    void add(Rgb8 colour, float opacity)
    {
        const float w = (1.0f - alpha_) * opacity;
        r_ += w * colour.r;
        g_ += w * colour.g;
        b_ += w * colour.b;
        alpha_ += w;
    }
    bool opaque() const { return alpha_ >= kOpaque; }
    float alpha() const { return alpha_; }

    // The composite over the background.
    Rgb8 over(Rgb8 background) const
    {
        const float rest = 1.0f - alpha_;
        return {toByte((r_ + rest * background.r) / 255.0f), toByte((g_ + rest * background.g) / 255.0f),
                toByte((b_ + rest * background.b) / 255.0f)};
    }

  private:
    float r_ = 0.0f, g_ = 0.0f, b_ = 0.0f, alpha_ = 0.0f;
};

}  // namespace isocut
