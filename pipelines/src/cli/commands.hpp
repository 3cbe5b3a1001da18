#pragma once
// The twmock subcommands. Each add_*_command registers one subcommand, its
// options, help text and callback on the top-level app.
#include <CLI/CLI.hpp>

namespace pipelines::cli {

void add_info_command(CLI::App& app);         // twmock info SNAPSHOT
void add_intrinsic_command(CLI::App& app);    // twmock intrinsic SNAP [SNAP ...] [--out DIR]
void add_make_galaxy_command(CLI::App& app);  // twmock make-galaxy [CONFIG] --out FILE
void add_measure_command(CLI::App& app);      // twmock measure MAPS.fits
void add_merge_command(CLI::App& app);        // twmock merge OUT DIR_1 ... DIR_N
void add_plan_command(CLI::App& app);         // twmock plan CONFIG
void add_report_command(CLI::App& app);       // twmock report DIR
void add_run_command(CLI::App& app);          // twmock run CONFIG

// Thrown by a command whose failure is already reported (a child process
// printed the message): run_cli exits with `code` and prints nothing more.
struct ExitStatus {
  int code;
};

}  // namespace pipelines::cli
