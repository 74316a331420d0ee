// A turntable: N views of a scene from a camera turned step by step about an
// axis through its target, for movies (isocut-render --turntable N). Frame k
// turns the eye and the up vector by 360 k / N degrees about the axis
// (right-handed: counter-clockwise looking down the axis), so the volume seems
// to spin the other way; the target, projection, field of view and image size
// stay. Frame 0 is the camera itself.
#pragma once

#include "camera/camera.h"

#include <glm/vec3.hpp>

#include <string>

namespace isocut {

// Throws isocut::Error for frames < 1, a frame outside [0, frames) or a zero
// or non-finite axis.
Camera turntableFrame(const Camera& camera, const glm::dvec3& axis, int frame, int frames);

// "x", "y", "z" or "up" (the camera's up vector) to an axis; throws
// isocut::Error naming the valid ones otherwise.
glm::dvec3 turntableAxis(const Camera& camera, const std::string& name);

}  // namespace isocut
