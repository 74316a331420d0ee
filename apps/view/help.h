// The viewer's keys and mouse, one table for `--help` and the F1/H overlay.
#pragma once

namespace isocut::view {

inline constexpr const char* kHelp = R"(Mouse (over the image)
  left drag            orbit about the target
  middle / shift+left  pan
  right drag, wheel    zoom
  ctrl+left drag       move the selected cut along its normal
  ctrl+right drag      turn the selected cut (arcball)
  alt+left drag        move the light (relights from stored normals)
Keys
  c        add a cut facing you through the point under the mouse
  x y z    add an axis-aligned cut through the volume centre
  b        carve a box corner under the mouse, at the depth of the target
  w        carve a wedge under the mouse, at the depth of the target
  tab      select the next cut          delete  delete the selected cut
  m        keep <-> carve (selected)    1..9    toggle surface N for the selected cut
  v        record the camera path (again: stop and save it, for isocut-render --camera-path)
  l        the linked slice: the selected cut's plane, density and contours
  d        measure: click two points on surfaces or caps (again: stop)
  k        caps on/off                  t       translucency on/off
  shift+k  caps coloured by surface <-> by density
  r        reset the view               F2, p   panel on/off (the image fills the rest)
  s        screenshot (PNG + the scene it shows, in --out)
  shift+s  big screenshot: isocut-render of this scene at K x (the panel's K, default 4)
  ctrl+s   save the scene (--save)
  F1, h    this help                    esc, q  quit
Resizing the window recasts at the new size. Views recast in the background (quarter resolution first); cuts, colours,
opacity and lights are extractions from the hit buffer, shown the same frame.)";

}  // namespace isocut::view
