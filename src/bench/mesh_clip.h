// A new cut on the mesh route: the triangles clipped by a keep plane, what a
// mesh-based viewer has to do before it can rebuild its BVH and draw the cut.
// The kept side is the one isocut's keep plane keeps, (X − P)·N >= 0
// (cut/cut_set.h). Triangles wholly on the kept side stay, wholly on the
// other side go; a triangle crossing the plane is cut along it (Sutherland–
// Hodgman against one plane: a triangle or a quad, the quad split in two).
// The result is compacted: only points some kept triangle uses remain, and
// the points made on the plane are per triangle (a crossed edge's point is
// made once for each of its two triangles — harmless for ray casting, and no
// edge map to build).
#pragma once

#include "bench/isosurface_mesh.h"
#include "cut/cut_set.h"

namespace isocut {

TriangleMesh clipMesh(const TriangleMesh& mesh, const CutPlane& keep);

}  // namespace isocut
