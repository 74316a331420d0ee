// From the bricks' partial intersection buffers to the one buffer a single
// process casts, bit for bit (issue 18). MPI-free: the transport (mpi/) only
// moves the bytes these functions pack.
//
// Why a merge by depth with ties in brick order gives exactly one process's
// buffer: one process receives a ray's hits in traversal order and keeps them
// stably sorted by depth (hitbuffer/hit_buffer_builder.h). Each brick
// receives the subsequence of its own cubes; along a ray the bricks come in
// the order brickOrders gives (bricks are convex, a ray crosses each once), so
// the traversal order is the concatenation in that order, and the stable
// sort of that concatenation is a merge of the sorted parts by depth with
// equal depths taken from the earlier brick first.
//
// The per-ray cap (maxHitsPerRay) applies here, after the merge, as in one
// process; the bricks cast uncapped.
#pragma once

#include "hitbuffer/hit_buffer.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace isocut {

class Camera;
class RenderVolume;

// Per pixel of rows y0 .. y1 - 1 (row-major), the sign pattern of its ray's
// direction: bit a set where the component on axis a is negative (the index
// into brickOrders, distrib/brick_plan.h). The ray is the camera's through
// the pixel centre, in the volume's index space (the traversal's own rays).
std::vector<std::uint8_t> raySigns(const RenderVolume& volume, const Camera& camera, int y0, int y1);

// parts[b]: brick b's buffer of the same pixels (same size and layout);
// signs: per pixel, raySigns; orders: brickOrders of the plan the parts were
// cast over. Throws isocut::Error when they differ.
HitBuffer mergeBricks(std::span<const HitBuffer> parts, std::span<const std::uint8_t> signs,
                      const std::array<std::vector<int>, 8>& orders, int maxHitsPerRay);

// Rows y0 .. y1 - 1 of a buffer, as a buffer of width x (y1 - y0).
HitBuffer bufferRows(const HitBuffer& buffer, int y0, int y1);
// Bands of rows stacked top to bottom (same width and layout) into one buffer.
HitBuffer stackRows(std::span<const HitBuffer> bands);

// A buffer as bytes for transport, and back (unpackBuffer checks it as
// HitBuffer's constructor does).
std::vector<std::uint8_t> packBuffer(const HitBuffer& buffer);
HitBuffer unpackBuffer(std::span<const std::uint8_t> bytes);

}  // namespace isocut
