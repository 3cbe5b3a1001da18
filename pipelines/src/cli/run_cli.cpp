#include <cstdio>
#include <exception>
#include <string>

#include "cli/commands.hpp"
#include "pipelines/cli.hpp"
#include "twcore/error.hpp"
#include "twmock_version.hpp"

namespace pipelines::cli {

int run_cli(int argc, char** argv) {
  CLI::App app{
      "twmock: mock integral-field observations of N-body barred galaxies and their\n"
      "Tremaine-Weinberg bar pattern speeds (Zou, Shen, Bureau & Li)."};
  app.set_version_flag("--version",
                       std::string("twmock ") + TWMOCK_VERSION + " (git " + TWMOCK_GIT_HASH + ")");
  app.require_subcommand(1);
  add_info_command(app);
  add_intrinsic_command(app);
  add_make_galaxy_command(app);
  add_measure_command(app);
  add_run_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const twcore::Error& e) {
    std::fprintf(stderr, "twmock: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twmock: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace pipelines::cli
