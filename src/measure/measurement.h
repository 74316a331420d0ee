// Distances measured in a scene (scene.h MeasurementSpec: two world points)
// and how every renderer draws them into its image, so that isocut-view's
// frame and isocut-render's PNG of the same scene agree pixel for pixel. The
// points are world points, so a measurement stays on the volume as the view
// turns; its length is in world units, the volume's spacing included (CThead's
// 1:1:2 slices make a step along z two units long).
//
// Drawing: the segment between the two points' images as a one-pixel line,
// then each end as a 5x5 square in a 1-pixel dark border, in kMeasureColour,
// over whatever the image shows (a measurement is an annotation, never hidden
// by a surface). An end behind the eye is not drawn, nor the segment to it.
// Pure arithmetic on the camera's doubles: the same inputs give the same pixels.
#pragma once

#include "camera/camera.h"
#include "image/rgb8_image.h"
#include "scene/scene.h"

#include <vector>

namespace isocut {

inline constexpr std::uint8_t kMeasureColour[3] = {255, 214, 40};

// |b - a| in world units.
double measuredLength(const MeasurementSpec& m);

// Draws every measurement into image, which camera made (its size must be the
// camera's; throws isocut::Error otherwise).
void drawMeasurements(Rgb8Image& image, const Camera& camera,
                      const std::vector<MeasurementSpec>& measurements);

}  // namespace isocut
