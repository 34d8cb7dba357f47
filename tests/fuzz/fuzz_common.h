// What every harness shares: a per-process folder laid out like data/ (so that the files the
// inputs name — published_gains.yaml, ../paper/scenario.yaml — resolve as they do for the data/
// files), the input written to a file there (the loaders take paths, as the commands do), and the
// rule of a finding: InputError (exit 2) is the loaders' answer to bad input; any other exception
// escaping is a bug (exit 3 in the CLI), so the harness aborts and libFuzzer records the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "solvers/common/errors.h"

namespace concord::fuzz {

// <tmp>/concord-fuzz-XXXXXX/{in,paper}: in/ holds copies of data/paper/* and data/scenarios/*
// and the input; paper/ a copy of data/paper/* (the studies' base: ../paper/scenario.yaml).
// Removed when the process exits normally.
inline const std::filesystem::path& WorkDir() {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/concord-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) {
      std::perror("concord fuzz: mkdtemp");
      std::abort();
    }
    const fs::path root(pattern), data = fs::path(CONCORD_SOURCE_DIR) / "data";
    for (const char* sub : {"in", "paper"}) fs::create_directory(root / sub);
    for (const char* from : {"paper", "scenarios"})
      for (const auto& e : fs::directory_iterator(data / from))
        fs::copy_file(e.path(), root / "in" / e.path().filename(), fs::copy_options::overwrite_existing);
    for (const auto& e : fs::directory_iterator(data / "paper"))
      fs::copy_file(e.path(), root / "paper" / e.path().filename(), fs::copy_options::overwrite_existing);
    std::atexit([] { std::error_code ec; fs::remove_all(WorkDir(), ec); });
    return root;
  }();
  return dir;
}

// Writes the input to in/input.yaml and returns that path.
inline std::string WriteInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (WorkDir() / "in" / "input.yaml").string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::perror("concord fuzz: writing the input");
    std::abort();
  }
  return path;
}

// Runs fn; InputError is fine, anything else escaping is a finding (abort: libFuzzer saves the
// input as crash-*).
template <class Fn>
void ExpectOnlyInputErrors(const char* harness, Fn&& fn) {
  try {
    fn();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "concord fuzz %s: escaped %s: %s\n", harness, typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "concord fuzz %s: escaped a non-std exception\n", harness);
    std::abort();
  }
}

}  // namespace concord::fuzz
