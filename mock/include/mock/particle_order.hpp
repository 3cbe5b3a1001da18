#pragma once
// The order twmock keeps a source's particles in (the campaign's particle
// cache, and the Python package's read_snapshot and make_galaxy, so that
// anything that depends on the order, such as a resampling by particle
// index, is the same in both).
#include <cstddef>

#include "mock/particles.hpp"

namespace mock {

// Orders particles along a Morton (Z-order) curve of their disk-plane
// position: neighbours in the disk land near each other on the sky in every
// view, so the deposits of a projection hit the cache. The projector's sums
// are exact integers, so the order changes no map.
void sort_for_locality(ParticleSet& p);

// The same order; the arrays are permuted through one buffer of n floats
// when n <= buffered_up_to (fast), in place otherwise (no memory, ~3x
// slower). The one-argument form buffers up to 2^24 particles.
void sort_for_locality(ParticleSet& p, std::size_t buffered_up_to);

}  // namespace mock
