#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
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
  add_merge_command(app);
  add_plan_command(app);
  add_report_command(app);
  add_run_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version (exit code 0) print their text; a usage error is
    // one line and exit code 2, as for other command-line tools.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "twmock: error: %s (twmock --help lists the commands and options)\n", e.what());
    return 2;
  } catch (const ExitStatus& e) {
    return e.code;
  } catch (const twcore::Error& e) {
    std::fprintf(stderr, "twmock: error: %s\n", e.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A directory or file the system refused (permissions, a full disk).
    std::fprintf(stderr, "twmock: error: %s: %s\n", e.path1().c_str(), e.code().message().c_str());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "twmock: error: out of memory: the input or the campaign needs more than this machine has\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twmock: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace pipelines::cli
