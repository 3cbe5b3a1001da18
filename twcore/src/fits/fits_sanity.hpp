#pragma once
// The values read_maps takes from a file's cards (or its options), checked
// against what they can physically be, so that nonsense in a header is an
// error naming the card and never a number labelled ok further on (a PA of
// 1e300 deg, a LOSVD channel of 1e-300 km/s that made MK's Omega_p 0).
#include <string>

#include "twcore/maps.hpp"

namespace twcore::detail {

// InputError "<file>: <card> = <value>: expected ..." on the first bad value.
void check_map_values(const MapSet& maps, const std::string& file);

}  // namespace twcore::detail
