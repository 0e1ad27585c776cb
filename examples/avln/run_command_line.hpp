// What avln and avln-learn share around their commands: a parse error prints CLI11's message, any
// other failure the one line "avln: error: <file>: <item>: <what>" on stderr and exit status 1. A file
// size limit (ulimit -f) makes writes fail with EFBIG, reported as any other write error, instead of
// killing the process with SIGXFSZ.
// Usage: return avln::cli::run_command_line(app, [&] { app.parse(argc, argv); });
#pragma once

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>

namespace avln::cli {

template <class Body>
int run_command_line(CLI::App& app, Body&& body) {
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    body();
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "avln: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace avln::cli
