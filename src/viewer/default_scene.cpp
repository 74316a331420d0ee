#include "viewer/default_scene.h"

#include "scene/palette.h"

namespace isocut {

Scene defaultViewerScene(int width, int height)
{
    Scene s;
    s.volume.generate = kDefaultViewerVolume;
    SurfaceSpec shell, ball;
    shell.name = "shell";
    shell.threshold = 0.0;
    shell.color = surfaceColour(0);
    ball.name = "ball";
    ball.threshold = 0.15;
    ball.color = surfaceColour(1);
    s.surfaces = {shell, ball};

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

    // The corner x > -0.4, y < 0.4, z > -0.4 (facing the eye) carved out of
    // the shell's surface alone: it holds the whole inner ball, so the T = 0
    // sphere around the ball goes with it and the ball's own surface shows.
    for (const glm::dvec3 n : {glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, -1)}) {
        CutPlaneSpec c;
        c.point = glm::dvec3(-0.4, 0.4, -0.4);
        c.normal = n;
        c.mode = CutPlaneSpec::Mode::Carve;
        c.region = 0;
        c.surfaces = std::vector<int>{0};
        s.cuts.push_back(c);
    }
    s.effects.caps = true;
    s.hitFinder = parseHitFinderSpec("exact");
    return s;
}

}  // namespace isocut
