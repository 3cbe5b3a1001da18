#pragma once
// SIGINT, SIGTERM and SIGHUP during `twmock run` (docs/RELIABILITY.md): the
// signals are blocked in every thread and taken by a thread of their own,
// which removes this process's temporary files in the output directory,
// says what is kept for --resume and ends the process with 128 + the signal.
// Completed groups are in the journal already (each entry fsync'd); a kill
// (SIGKILL) that skips this leaves temporaries the next run removes.
#include <filesystem>

namespace pipelines::cli {

// Call before any thread starts (OpenMP, MPI): threads inherit the mask.
void handle_interrupts();
// The directory whose temporaries an interrupt removes (once it is known).
void set_interrupt_directory(const std::filesystem::path& dir);

}  // namespace pipelines::cli
