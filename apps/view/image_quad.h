// The viewer's only drawing of the image: an RGB8 texture on a quad covering
// a viewport, sampled GL_NEAREST so that at 1:1 each screen pixel is exactly
// one image pixel (what the scripted tests read back and compare with
// isocut-render), and a smaller preview simply stretches. OpenGL 3.3 core.
#pragma once

#include "image/rgb8_image.h"

namespace isocut::view {

class ImageQuad {
  public:
    ImageQuad();  // needs a current GL context
    ~ImageQuad();
    ImageQuad(const ImageQuad&) = delete;
    ImageQuad& operator=(const ImageQuad&) = delete;

    // Replaces the texture's contents (reallocating only on a size change).
    void upload(const Rgb8Image& image);
    // Draws the texture over the GL viewport (x, y from the bottom-left, GL's way).
    void draw(int x, int y, int width, int height) const;

    int width() const { return width_; }
    unsigned texture() const { return texture_; }  // for ImGui::Image (the slice panel)
    int height() const { return height_; }

  private:
    unsigned program_ = 0, vao_ = 0, texture_ = 0;
    int width_ = 0, height_ = 0;
};

}  // namespace isocut::view
