#pragma once
// The order twmock keeps a source's particles in (the campaign's particle
// cache, and the Python package's read_snapshot and make_galaxy, so that
// anything that depends on the order, such as a resampling by particle
// index, is the same in both).
#include "mock/particles.hpp"

namespace mock {

// Orders particles along a Morton (Z-order) curve of their disk-plane
// position: neighbours in the disk land near each other on the sky in every
// view, so the deposits of a projection hit the cache. The projector's sums
// are exact integers, so the order changes no map.
void sort_for_locality(ParticleSet& p);

}  // namespace mock
