#pragma once
// The text `twmock plan` and `twmock run --dry-run` print: a few lines for a
// person, or one JSON object (--json) for a script.
#include <cstdio>
#include <string>

#include "campaign/campaign_estimate.hpp"

namespace pipelines::cli {

void print_estimate(std::FILE* out, const std::string& config, const CampaignEstimate& e, bool json);

// "172 MB" (powers of 1000, as gigabytes()).
std::string megabytes(double bytes);

}  // namespace pipelines::cli
