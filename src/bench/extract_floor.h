// The least an extraction from the intersection buffer does: per pixel its
// offset, its first hit's intensity, a table lookup and the colour written,
// no cut tested at all, in the TBB row loop extraction uses. bench_cast's
// `floor_first_hit` times it alone; the mesh-route suite interleaves it with
// a real extraction, to see how far a cut stays from this floor.
#pragma once

#include "hitbuffer/hit_buffer.h"
#include "image/rgb8_image.h"
#include "shade/shade_table.h"

namespace isocut {

// out must have the buffer's size.
void extractFloorFirstHit(const HitBuffer& buffer, const ShadeTable& shade, Rgb8Image& out);

// The same, and every cache line of each row's depths read once (one load a
// line, as the extraction's own touch does): what any cut must move from
// memory on top of the floor, since it decides by the depths and the floor
// reads none. Against it the mesh-route suite sees how much of a cut's cost
// over the floor is that traffic.
void extractFloorWithDepths(const HitBuffer& buffer, const ShadeTable& shade, Rgb8Image& out);

}  // namespace isocut
