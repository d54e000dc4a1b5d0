// Shell commands from tests that drive the built tools and scripts.
#pragma once

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace cemrl {

// Runs `command` with popen; returns its stdout and sets `status` (pclose's, -1 if it
// could not start).
inline std::string runCommand(const std::string& command, int& status) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    status = -1;
    return out;
  }
  std::array<char, 512> chunk;
  while (fgets(chunk.data(), chunk.size(), pipe)) out += chunk.data();
  status = pclose(pipe);
  return out;
}

// A program built next to this test binary (CMakeLists makes the test depend on it).
inline std::string siblingProgram(const std::string& name) {
  std::array<char, 4096> self{};
  if (readlink("/proc/self/exe", self.data(), self.size() - 1) <= 0) return "";
  return (std::filesystem::path(self.data()).parent_path() / name).string();
}

}  // namespace cemrl
