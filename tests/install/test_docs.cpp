// The code of docs/api.md and docs/extending.md against the installed package: every ```cpp
// block is a whole file that compiles; the blocks with a main are linked (with the other blocks
// of the same page as a library, as a program of one's own would be) and run on the installed
// paper scenario. A block preceded by `<!-- compile with NAME=VALUE ...: why -->` is compiled with
// those definitions (for a snippet that needs an edit of concord's own headers: the page says which).
#define BOOST_TEST_MODULE docs
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "package.h"

namespace fs = std::filesystem;
using concord_package::Quoted;
using concord_package::Run;

namespace {

struct Block {
  std::string file;     // as the block's first line names it (// name.cpp ...), else <page>_<k>.cpp
  std::string text;
  std::string defines;  // from <!-- compile with ...: ... -->, as a CMake list
  bool program = false;  // has a main
};

std::vector<Block> CppBlocks(const std::string& page) {
  std::ifstream in(fs::path(CONCORD_SOURCE_DIR) / "docs" / (page + ".md"));
  std::vector<Block> blocks;
  std::string line, previous;
  const std::regex name(R"(^// (?:[\w./-]*/)?([\w-]+\.cpp)\b)"), compile(R"(^<!-- compile with ([^:]*):.* -->$)");
  while (std::getline(in, line)) {
    if (line == "```cpp") {
      Block b;
      std::smatch m;
      if (std::regex_search(previous, m, compile)) b.defines = std::regex_replace(m[1].str(), std::regex(" +"), ";");
      while (std::getline(in, line) && line != "```") b.text += line + "\n";
      b.file = std::regex_search(b.text, m, name) ? m[1].str() : page + "_" + std::to_string(blocks.size() + 1) + ".cpp";
      b.program = b.text.find("int main(") != std::string::npos;
      blocks.push_back(b);
    }
    if (!line.empty()) previous = line;
  }
  return blocks;
}

// A project of one page's blocks: the non-programs as a library, each program linked with it.
std::string ProjectOf(const std::string& page, const std::vector<Block>& blocks) {
  std::ostringstream s;
  s << "cmake_minimum_required(VERSION 3.25)\nproject(docs_" << page << " LANGUAGES CXX)\n"
    << "set(CMAKE_CXX_STANDARD 20)\nset(CMAKE_CXX_STANDARD_REQUIRED ON)\nadd_compile_options(-Wall -Wextra -Wno-unused-parameter -Werror)\n"
    << "find_package(concord 0.1 REQUIRED)\nadd_library(plugins INTERFACE)\n"
    << "target_link_libraries(plugins INTERFACE concord::studies)\n";
  std::string library;
  for (const auto& b : blocks) {
    if (!b.program) library += " " + b.file;
    if (!b.defines.empty())
      s << "set_source_files_properties(" << b.file << " PROPERTIES COMPILE_DEFINITIONS \"" << b.defines << "\")\n";
  }
  if (!library.empty())
    s << "add_library(page_plugins STATIC" << library << ")\ntarget_link_libraries(page_plugins PUBLIC concord::studies)\n"
      << "target_link_libraries(plugins INTERFACE page_plugins)\n";
  for (const auto& b : blocks)
    if (b.program) {
      const std::string exe = fs::path(b.file).stem().string();
      s << "add_executable(" << exe << " " << b.file << ")\ntarget_link_libraries(" << exe << " PRIVATE plugins)\n";
    }
  return s.str();
}

void CheckPage(const std::string& page, std::size_t at_least, std::size_t programs_at_least) {
  BOOST_REQUIRE_MESSAGE(concord_package::Installed(), concord_package::kNotInstalled);
  const std::vector<Block> blocks = CppBlocks(page);
  BOOST_TEST_REQUIRE(blocks.size() >= at_least, "docs/" << page << ".md: " << blocks.size() << " cpp blocks");
  const fs::path work = concord_package::kWork / ("docs-" + page), source = work / "source", logs = work / "logs";
  fs::remove_all(work);
  fs::create_directories(source);
  for (const auto& b : blocks) {
    BOOST_TEST_REQUIRE(!fs::exists(source / b.file), "docs/" << page << ".md: two blocks named " << b.file);
    std::ofstream(source / b.file) << b.text;
  }
  std::ofstream(source / "CMakeLists.txt") << ProjectOf(page, blocks);
  const auto build = concord_package::BuildAgainstPackage(source, work / "build", logs);
  BOOST_REQUIRE_MESSAGE(build.ok(), "docs/" << page << ".md: " << build.Failure());
  std::size_t programs = 0;
  for (const auto& b : blocks) {
    if (!b.program) continue;
    ++programs;
    const std::string exe = fs::path(b.file).stem().string();
    const Run r = concord_package::Shell(logs, exe, Quoted(work / "build" / exe) + " " +
                                                        Quoted(concord_package::kInstalledPaper));
    BOOST_TEST(r.code == 0, "docs/" << page << ".md, " << b.file << " exited " << r.code << ":\n" << r.out << r.err);
    BOOST_TEST(!r.out.empty(), b.file << " printed nothing");
  }
  BOOST_TEST(programs >= programs_at_least);
}

}  // namespace

BOOST_AUTO_TEST_CASE(api_page_compiles_and_its_example_runs) { CheckPage("api", 1, 1); }

BOOST_AUTO_TEST_CASE(extending_page_compiles_and_its_program_runs) { CheckPage("extending", 5, 1); }
