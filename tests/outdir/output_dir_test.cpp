// OutputDir::open's one rule (issue 26): the folder a path names is never a link, however the
// path is written, and nothing is created through a link on the way to it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cmasim/outdir/output_dir.hpp"

namespace cmasim {
namespace {

namespace fs = std::filesystem;

// A scratch folder holding `target/` (with a file of its own) and `link -> target`.
struct Scratch {
  fs::path root;
  Scratch() {
    root = fs::temp_directory_path() / ("cmasim_outdir_test_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root / "target");
    std::ofstream(root / "target" / "keep.txt") << "not cmasim's\n";
    fs::create_directory_symlink("target", root / "link");
  }
  ~Scratch() { fs::remove_all(root); }
  std::string at(const std::string& rel) const { return (root / rel).string(); }
  // The link's target holds only its own file.
  bool target_untouched() const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(root / "target")) n += e.path().filename() != "x";
    return n == 1 && fs::exists(root / "target" / "keep.txt");
  }
};

TEST(OutputDir, ALinkedFolderIsRefusedHoweverThePathEnds) {
  const Scratch s;
  for (const std::string rel : {"link", "link/", "link/.", "link//", "link/./", "link/./.",
                                "target/../link/", "link/sub/.."}) {
    for (const bool existing : {false, true}) {
      try {
        existing ? OutputDir::open_existing(s.at(rel)) : OutputDir::open(s.at(rel));
        ADD_FAILURE() << "opened " << rel << (existing ? " (existing)" : "");
      } catch (const OutputDirError& e) {
        EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos)
            << rel << ": " << e.what();
      }
    }
  }
  EXPECT_TRUE(s.target_untouched());
  EXPECT_FALSE(fs::exists(s.root / "target" / "sub"));
}

TEST(OutputDir, DotDotNeverClimbsOutOfALink) {
  const Scratch s;
  // link/.. is the target's parent for the kernel, not the folder the path seems to name.
  EXPECT_THROW(OutputDir::open(s.at("link/../fresh")), OutputDirError);
  EXPECT_FALSE(fs::exists(s.root / "fresh"));
  // Through real folders ".." is what it says.
  const OutputDir d = OutputDir::open(s.at("target/../fresh/"));
  d.write_atomically("f", "x");
  EXPECT_TRUE(fs::exists(s.root / "fresh" / "f"));
  const OutputDir up = OutputDir::open(s.at("fresh/deeper/.."));
  EXPECT_TRUE(up.exists("f"));
}

TEST(OutputDir, FoldersBeforeTheOutputFolderMayBeLinks) {
  const Scratch s;
  // The user's choice of place (/tmp is a link on some systems): created inside the target.
  const OutputDir d = OutputDir::open(s.at("link/a/b/"));
  d.write_atomically("f", "x");
  EXPECT_TRUE(fs::exists(s.root / "target" / "a" / "b" / "f"));
}

TEST(OutputDir, TrailingSlashesAndDotsNameTheSameFolder) {
  const Scratch s;
  for (const std::string rel : {"plain", "plain/", "plain/.", "plain//", "./plain/./"}) {
    const OutputDir d = OutputDir::open(s.at(rel));
    EXPECT_EQ(d.path(), s.at(rel));
  }
  EXPECT_TRUE(fs::is_directory(s.root / "plain"));
}

TEST(OutputDir, WhatIsNotAFolderIsNamed) {
  const Scratch s;
  try {
    OutputDir::open(s.at("target/keep.txt/sub"));
    ADD_FAILURE() << "opened a folder below a file";
  } catch (const OutputDirError& e) {
    EXPECT_NE(std::string(e.what()).find("is a file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OutputDir::open(s.at("target/keep.txt/")), OutputDirError);
  EXPECT_THROW(OutputDir::open_existing(s.at("missing")), OutputDirError);
  EXPECT_FALSE(fs::exists(s.root / "missing"));
}

TEST(OutputDir, SubfoldersAreNeverLinks) {
  const Scratch s;
  const OutputDir d = OutputDir::open(s.at("out"));
  fs::create_directory_symlink("../target", s.root / "out" / "slurm");
  EXPECT_THROW(d.subdir("slurm"), OutputDirError);
  EXPECT_TRUE(s.target_untouched());
}

}  // namespace
}  // namespace cmasim
