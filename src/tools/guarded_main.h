#pragma once

#include <cstdio>
#include <exception>

namespace cemrl::tools {

// A tool's main: runs `run` and turns anything that escapes it (bad_alloc, CLI11's own
// errors while the options are set up, a failed load) into "<tool>: <message>" on
// stderr and exit status 1, instead of an abort without a message.
template <typename Run>
int guardedMain(const char* tool, Run run, int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tool, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: unknown error\n", tool);
  }
  return 1;
}

}  // namespace cemrl::tools
