// The avln executable's heap: one malloc arena whose heap grows in large steps and is backed by
// transparent huge pages where the kernel allows them (the "madvise" mode of most distributions).
// Loading and searching 90 scans touches ~30 MB; with 4 KiB pages that is ~8,000 page faults, a third
// of a short command's time on a virtual machine. Call it first thing in main(), before threads start.
// Usage: int main(int argc, char** argv) { avln::cli::prepare_process_heap(); ... }
#pragma once

namespace avln::cli {

void prepare_process_heap();

}  // namespace avln::cli
