// The .scm file: a subdivision-connectivity hierarchy (refine/hierarchy.h)
// as a sequence of checksummed chunks, one per level, that can be read
// progressively: any prefix of a file that ends on a level chunk is a
// valid coarser hierarchy. The byte layout is specified in
// format-spec/README.md; this is its reference implementation.
//
// Positions are predicted from the coarser levels (the midpoint of the
// parent edge, or the butterfly stencil around it) and coded either
// losslessly (the XOR of the bits of position and prediction:
// decoded positions are bit-identical to the encoder's) or quantized (the
// residual rounded to a grid step stored per level, predicted from the
// decoded coarser positions, so every coordinate is within half a step).
//
// The writer is format/scm_encode.h, the reader format/scm_decode.h; what
// both share (version, limits, HEAD) format/scm_header.h.
#pragma once

#include "scm/format/scm_decode.h"
#include "scm/format/scm_encode.h"
#include "scm/format/scm_header.h"
