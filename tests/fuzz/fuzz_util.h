#pragma once
// Shared by the libFuzzer harnesses of this folder: most readers take a path, so a harness writes each input to one
// scratch file of its own process (removed at exit) and hands the reader that path.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace pushflow::fuzz {

// Writes `size` bytes to this process's scratch file with extension `ext` (".ply", ...) and returns its path.
inline const std::string& write_scratch(const uint8_t* data, size_t size, const std::string& ext) {
  static const std::string path = [&ext] {
    const char* dir = std::getenv("TMPDIR");
    std::string p = std::string(dir && *dir ? dir : "/tmp") + "/pushflow_fuzz_" + std::to_string(getpid()) + ext;
    static std::string removed_at_exit;
    removed_at_exit = p;
    std::atexit([] { std::remove(removed_at_exit.c_str()); });
    return p;
  }();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "cannot write the scratch file %s\n", path.c_str());
    std::abort();
  }
  return path;
}

// A harness stops the run when a reader breaks its own contract (not just when a sanitizer reports).
#define PUSHFLOW_FUZZ_CHECK(cond)                                                              \
  do {                                                                                         \
    if (!(cond)) {                                                                             \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);            \
      std::abort();                                                                            \
    }                                                                                          \
  } while (0)

}  // namespace pushflow::fuzz
