#include "viewer/default_scene.h"

#include "scene/palette.h"

namespace isocut {

Scene defaultViewerScene(int width, int height)
{
    Scene s;
    // volume left empty: the embedded default (render/scene_setup.h).
    SurfaceSpec spheres, cores;
    spheres.name = "spheres";
    spheres.threshold = 0.0;
    spheres.color = surfaceColour(0);
    cores.name = "cores";
    cores.threshold = 0.05;
    cores.color = surfaceColour(1);
    s.surfaces = {spheres, cores};

    s.camera.eye = glm::dvec3(2.2, -2.6, 1.8);
    s.camera.target = glm::dvec3(0.0);
    s.camera.up = glm::dvec3(0.0, 0.0, 1.0);
    s.camera.fov = 32.0;
    s.camera.width = width;
    s.camera.height = height;

    LightSpec head, fill;
    head.intensity = 0.75;
    fill.direction = glm::dvec3(-0.5, 1.0, -1.0);
    fill.intensity = 0.35;
    s.lights = {head, fill};

    // The octant x > 0, y < 0, z > 0 (the one facing the eye) carved away.
    for (const glm::dvec3 n : {glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, -1)}) {
        CutPlaneSpec c;
        c.point = glm::dvec3(0.0);
        c.normal = n;
        c.mode = CutPlaneSpec::Mode::Carve;
        c.region = 0;
        s.cuts.push_back(c);
    }
    s.effects.caps = true;
    s.hitFinder = parseHitFinderSpec("exact");
    return s;
}

}  // namespace isocut
