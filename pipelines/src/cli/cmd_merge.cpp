// twmock merge OUT DIR_1 ... DIR_N: the shards of one campaign (twmock run
// --shard K/N) made into the outputs a single run writes.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "pipelines/campaign.hpp"
#include "twmock_version.hpp"

namespace pipelines::cli {

void add_merge_command(CLI::App& app) {
  auto out = std::make_shared<std::string>();
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto quiet = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("merge",
                                 "Merge the shards of one campaign (twmock run --shard K/N, each into its "
                                 "own directory) into OUT: checks "
                                 "that they share one config, snapshots and FFT plans and that none is "
                                 "missing or given twice, then writes "
                                 "the files a single twmock run writes, byte for byte.");
  cmd->add_option("out", *out, "output directory of the merged campaign")->required();
  cmd->add_option("shards", *dirs, "the shard directories, in any order")->required();
  cmd->add_flag("--quiet", *quiet, "no summary line");
  cmd->callback([out, dirs, quiet] {
    MergeOptions options;
    options.out_dir = *out;
    for (const auto& d : *dirs) options.shards.emplace_back(d);
    options.version = TWMOCK_VERSION;
    options.git_hash = TWMOCK_GIT_HASH;
    options.command_line = "twmock merge " + *out;
    for (const auto& d : *dirs) options.command_line += " " + d;
    const RunSummary summary = merge_shards(options);
    if (!*quiet)
      std::printf("twmock merge: %zu tasks from %zu shards -> %s\n", summary.n_tasks, dirs->size(),
                  out->c_str());
  });
}

}  // namespace pipelines::cli
