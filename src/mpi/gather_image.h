// The ranks' bands of an image to rank 0: under mpirun each rank extracts
// the rows of every cut's image that its merged band of the hit buffer holds
// (cut/extract.h extractRows), and rank 0 only stacks the rows and writes the
// files, so neither the extraction nor the whole buffer is serial on rank 0
// (issue 18). A band is 3 bytes a pixel of colour and 4 of depth, against
// 5-20 bytes a hit of the buffer.
#pragma once

#include "cut/extract.h"

namespace isocut {

class MpiSession;

// Collective. Every rank passes its band (colour, and depth when the image
// has one; rows in rank order, top to bottom, zero rows allowed); rank 0
// returns the width x height image, the other ranks an empty one. Throws
// isocut::Error on every rank when the bands' rows do not add up to height.
CutImage gatherImage(const MpiSession& session, const CutImage& band, int width, int height);

}  // namespace isocut
