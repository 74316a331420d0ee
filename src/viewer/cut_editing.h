// What the viewer does to a scene's cuts and lights when a person edits them
// with the mouse, as plain functions on the scene's own specs (so what the
// viewer shows is what it saves): a plane through a picked point facing the
// viewer, an axis-aligned plane, a drag along the normal that follows the
// mouse, an arcball rotation, carved box corners and wedges, a dragged light.
// GL-free so the geometry is unit-tested; the viewer only maps input to these.
#pragma once

#include "camera/camera.h"
#include "camera/framing.h"
#include "scene/scene.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace isocut {

// The world point at depth t (the distance along the unit ray) of the ray
// through continuous image position p (pixels, (0, 0) the top-left corner).
glm::dvec3 pointOnRay(const Camera& camera, glm::dvec2 p, double t);

// A keep plane through point whose normal is the view direction: what lies
// between the eye and the point's plane is cut away.
CutPlaneSpec planeFacingViewer(const Camera& camera, const glm::dvec3& point);

// A keep plane through the box centre, normal along +-axis (0 x, 1 y, 2 z),
// the sign chosen so that the half nearer the eye is cut away.
CutPlaneSpec axisPlane(const Camera& camera, const WorldBox& box, int axis);

// How far along its (unit) normal the plane moves when the mouse goes from a
// to b: the mouse motion projected on the normal's image, so that the plane
// point follows the cursor along it. A normal seen end-on (its image under a
// pixel long) has no image direction to follow: the plane then moves with the
// vertical mouse motion, up = away from the viewer, at the world size of a
// pixel at the plane point's depth.
double dragAlongNormal(const Camera& camera, const CutPlaneSpec& plane, glm::dvec2 a, glm::dvec2 b);

// The plane moved by distance along its unit normal.
CutPlaneSpec moved(CutPlaneSpec plane, double distance);

// Arcball (Shoemake): the mouse going from a to b on a sphere centred on the
// plane point's image (radius a third of the smaller image side) rotates the
// normal as it would rotate that sphere. Returns the plane with its normal
// rotated (unit length); the point is unchanged.
CutPlaneSpec arcballRotate(const Camera& camera, CutPlaneSpec plane, glm::dvec2 a, glm::dvec2 b);

// The carve planes that remove the box octant nearest the eye, cornered at
// corner (a classic cut-away): three planes in a new region id (one more than
// the largest in cuts). A wedge removes the quarter between the two axes most
// facing the eye.
std::vector<CutPlaneSpec> carvedCorner(const Camera& camera, const glm::dvec3& corner,
                                       const std::vector<CutPlaneSpec>& cuts);
std::vector<CutPlaneSpec> carvedWedge(const Camera& camera, const glm::dvec3& corner,
                                      const std::vector<CutPlaneSpec>& cuts);

// keep <-> carve. A plane turned carve gets a region of its own (the next
// free id), so it removes its own negative half-space.
CutPlaneSpec toggledMode(CutPlaneSpec plane, const std::vector<CutPlaneSpec>& cuts);

// The light turned as if dragged on a sphere seen from the camera: dx pixels
// right turn its direction about the camera's up, dy down about its right, at
// degreesPerPixel. A headlight (no direction) starts from the view direction;
// a point light orbits its position about target.
LightSpec draggedLight(const Camera& camera, LightSpec light, double dxPixels, double dyPixels,
                       double degreesPerPixel = 0.5);

}  // namespace isocut
