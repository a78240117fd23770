// StagedOutput and writeFileAtomic: a run either writes everything or leaves nothing.
#include "flsim/util/staged_output.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "../support/read_file.h"
#include "flsim/util/error.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

using flsim::testing::readFile;

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

std::set<std::string> recursiveListing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.insert(fs::relative(e.path(), dir).string());
  return names;
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  ASSERT_TRUE(f.good()) << p;
}

class StagedOutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    base_ = fs::path(::testing::TempDir()) / ("flsim_staged_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(base_);
    fs::create_directories(base_);
    writeText(base_ / "marker.txt", "x");  // the parent is not empty
  }
  void TearDown() override { fs::remove_all(base_); }
  fs::path base_;
};

TEST_F(StagedOutputTest, FilesAppearOnlyAfterCommit) {
  const fs::path out = base_ / "out";
  {
    StagedOutput staged(out);
    writeText(staged.path("a.txt"), "alpha");
    writeText(staged.path("sub/b.txt"), "beta");
    EXPECT_FALSE(fs::exists(out / "a.txt"));
    EXPECT_FALSE(fs::exists(out));
    staged.commit();
    EXPECT_EQ(readFile(out / "a.txt"), "alpha");
    EXPECT_EQ(readFile(out / "sub" / "b.txt"), "beta");
  }
  // Nothing but the destination was added to the parent, and the destination holds only the files.
  EXPECT_EQ(listing(base_), (std::set<std::string>{"marker.txt", "out"}));
  EXPECT_EQ(recursiveListing(out), (std::set<std::string>{"a.txt", "sub", "sub/b.txt"}));
}

TEST_F(StagedOutputTest, DestinationIsAbsolute) {
  StagedOutput staged(base_ / "out");
  EXPECT_TRUE(staged.destination().is_absolute());
  EXPECT_EQ(staged.destination(), (base_ / "out").lexically_normal());
}

TEST_F(StagedOutputTest, NoCommitLeavesNothing) {
  const auto before = listing(base_);
  {
    StagedOutput staged(base_ / "out");
    writeText(staged.path("a.txt"), "alpha");
    writeText(staged.path("deep/er/b.txt"), "beta");
  }
  EXPECT_FALSE(fs::exists(base_ / "out"));
  EXPECT_EQ(listing(base_), before);
}

TEST_F(StagedOutputTest, NoCommitAfterThrowLeavesNothing) {
  const auto before = listing(base_);
  try {
    StagedOutput staged(base_ / "out");
    writeText(staged.path("a.txt"), "alpha");
    throw Error("simulated failure half-way");
  } catch (const Error&) {
  }
  EXPECT_FALSE(fs::exists(base_ / "out"));
  EXPECT_EQ(listing(base_), before);
}

TEST_F(StagedOutputTest, NoCommitRemovesParentsItCreated) {
  const auto before = listing(base_);
  {
    StagedOutput staged(base_ / "x" / "y" / "out");
    EXPECT_TRUE(fs::is_directory(base_ / "x" / "y"));  // created for the staging directory
    writeText(staged.path("a.txt"), "alpha");
  }
  EXPECT_FALSE(fs::exists(base_ / "x"));
  EXPECT_EQ(listing(base_), before);
}

TEST_F(StagedOutputTest, CommitCreatesMissingParents) {
  {
    StagedOutput staged(base_ / "x" / "y" / "out");
    writeText(staged.path("a.txt"), "alpha");
    staged.commit();
  }
  EXPECT_EQ(readFile(base_ / "x" / "y" / "out" / "a.txt"), "alpha");
  EXPECT_EQ(listing(base_ / "x" / "y"), (std::set<std::string>{"out"}));
}

TEST_F(StagedOutputTest, CommitIntoExistingDirReplacesSameNameKeepsOthers) {
  const fs::path out = base_ / "out";
  fs::create_directories(out / "sub");
  writeText(out / "a.txt", "old a");
  writeText(out / "keep.txt", "kept");
  writeText(out / "sub" / "c.txt", "old c");
  {
    StagedOutput staged(out);
    writeText(staged.path("a.txt"), "new a");
    writeText(staged.path("b.txt"), "new b");
    writeText(staged.path("sub/c.txt"), "new c");
    // Before commit the old files are untouched.
    EXPECT_EQ(readFile(out / "a.txt"), "old a");
    EXPECT_FALSE(fs::exists(out / "b.txt"));
    staged.commit();
  }
  EXPECT_EQ(readFile(out / "a.txt"), "new a");
  EXPECT_EQ(readFile(out / "b.txt"), "new b");
  EXPECT_EQ(readFile(out / "keep.txt"), "kept");
  EXPECT_EQ(readFile(out / "sub" / "c.txt"), "new c");
  EXPECT_EQ(recursiveListing(out), (std::set<std::string>{"a.txt", "b.txt", "keep.txt", "sub", "sub/c.txt"}));
  EXPECT_EQ(listing(base_), (std::set<std::string>{"marker.txt", "out"}));
}

TEST_F(StagedOutputTest, NoCommitIntoExistingDirLeavesItUnchanged) {
  const fs::path out = base_ / "out";
  fs::create_directories(out);
  writeText(out / "a.txt", "old a");
  const auto before = recursiveListing(out);
  {
    StagedOutput staged(out);
    writeText(staged.path("a.txt"), "new a");
    writeText(staged.path("b.txt"), "new b");
  }
  EXPECT_EQ(recursiveListing(out), before);
  EXPECT_EQ(readFile(out / "a.txt"), "old a");
}

// All or nothing into an existing directory too: a folder where a staged file goes (or a file
// where a staged folder goes) fails the commit, naming it, and no file has been moved in or
// replaced. (Twenty files besides, so whatever order they are visited in, some come first.)
TEST_F(StagedOutputTest, CommitThatCannotPlaceAFileChangesNothing) {
  for (const bool folder_in_the_way : {true, false}) {
    SCOPED_TRACE(folder_in_the_way ? "a folder where a file goes" : "a file where a folder goes");
    const fs::path out = base_ / (folder_in_the_way ? "out1" : "out2");
    fs::create_directories(out);
    writeText(out / "a00.txt", "old a00");
    writeText(out / "keep.txt", "kept");
    fs::path blocked;
    if (folder_in_the_way) {
      fs::create_directories(out / "m.txt" / "inner");
      blocked = out / "m.txt";
    } else {
      writeText(out / "sub", "a file");
      blocked = out / "sub";
    }
    const auto before = recursiveListing(out);
    {
      StagedOutput staged(out);
      for (int i = 0; i < 20; ++i) writeText(staged.path((i < 10 ? "a0" : "a") + std::to_string(i) + ".txt"), "new");
      writeText(staged.path("m.txt"), "new m");
      writeText(staged.path("sub/deep/b.txt"), "new b");
      try {
        staged.commit();
        ADD_FAILURE() << "commit did not throw";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(blocked.string()), std::string::npos) << e.what();
      }
    }
    EXPECT_EQ(recursiveListing(out), before);
    EXPECT_EQ(readFile(out / "a00.txt"), "old a00");
    EXPECT_EQ(readFile(out / "keep.txt"), "kept");
  }
}

// requirePlaceable(): the same checks before any work, changing nothing.
TEST_F(StagedOutputTest, RequirePlaceableChecksBeforeAnyWork) {
  const fs::path out = base_ / "out";
  fs::create_directories(out / "b.txt");
  writeText(out / "sub", "a file");
  const auto before = recursiveListing(out);
  StagedOutput staged(out);
  EXPECT_NO_THROW(staged.requirePlaceable({"a.txt", "new/deep/c.txt"}));
  const auto messageOf = [&](const std::string& name) {
    try {
      staged.requirePlaceable({"a.txt", name});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(messageOf("b.txt"), (out / "b.txt").string() + ": cannot move output into place: a folder is in the way");
  EXPECT_EQ(messageOf("sub/c.txt"),
            (out / "sub").string() + ": cannot move output into place: a file is in the way of a folder");
  std::set<std::string> now = recursiveListing(out);
  for (auto it = now.begin(); it != now.end();)  // (the staging directory aside)
    it = it->rfind(".flsim-staging-", 0) == 0 ? now.erase(it) : std::next(it);
  EXPECT_EQ(now, before);
  StagedOutput fresh(base_ / "new");
  EXPECT_NO_THROW(fresh.requirePlaceable({"b.txt"}));
}

TEST_F(StagedOutputTest, PathUnderRegularFileThrowsNamingPath) {
  writeText(base_ / "file.txt", "not a directory");
  const auto before = listing(base_);
  for (const fs::path& bad : {base_ / "file.txt" / "out", base_ / "file.txt" / "a" / "b" / "out", base_ / "file.txt"}) {
    try {
      StagedOutput staged(bad);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
    EXPECT_EQ(listing(base_), before) << bad;
    EXPECT_EQ(readFile(base_ / "file.txt"), "not a directory");
  }
}

TEST_F(StagedOutputTest, WriteFileAtomicLeavesNoTempFile) {
  const fs::path p = base_ / "data.bin";
  std::string bytes("\x00\x01\x02\xff binary", 11);
  writeFileAtomic(p, bytes);
  EXPECT_EQ(readFile(p), bytes);
  EXPECT_EQ(listing(base_), (std::set<std::string>{"data.bin", "marker.txt"}));
  // Replacing an existing file works the same way.
  writeFileAtomic(p, "second");
  EXPECT_EQ(readFile(p), "second");
  EXPECT_EQ(listing(base_), (std::set<std::string>{"data.bin", "marker.txt"}));
}

TEST_F(StagedOutputTest, WriteFileAtomicFailureNamesPath) {
  const fs::path p = base_ / "no_such_dir" / "data.bin";
  try {
    writeFileAtomic(p, "x");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(listing(base_), (std::set<std::string>{"marker.txt"}));
}

// A folder where the file goes: the rename fails, and the error says why (it said "Success":
// the clean-up had reset the error before it was read).
TEST_F(StagedOutputTest, WriteFileAtomicOntoAFolderSaysWhy) {
  const fs::path p = base_ / "taken";
  fs::create_directories(p / "inner");
  try {
    writeFileAtomic(p, "x");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string() + ": cannot rename temporary file: "), std::string::npos) << msg;
    EXPECT_EQ(msg.find("Success"), std::string::npos) << msg;
  }
  EXPECT_EQ(listing(base_), (std::set<std::string>{"marker.txt", "taken"}));
}

// Several files in different folders: each gets its bytes, a file it replaces included, and
// no temporaries or set-aside copies are left.
TEST_F(StagedOutputTest, WriteFilesAtomicWritesEveryFile) {
  fs::create_directories(base_ / "other");
  writeText(base_ / "gt.tum", "old truth");
  writeFilesAtomic({{base_ / "gt.tum", "new truth"}, {base_ / "other" / "map.png", "png bytes"}});
  EXPECT_EQ(readFile(base_ / "gt.tum"), "new truth");
  EXPECT_EQ(readFile(base_ / "other" / "map.png"), "png bytes");
  EXPECT_EQ(listing(base_), (std::set<std::string>{"gt.tum", "marker.txt", "other"}));
  EXPECT_EQ(listing(base_ / "other"), (std::set<std::string>{"map.png"}));
}

// The last file cannot be written: the error names it, and the first, which exists, keeps its
// old bytes (it was deleted after being overwritten before: the user lost the old file).
TEST_F(StagedOutputTest, WriteFilesAtomicFailureLeavesEveryDestinationAsItWas) {
  writeText(base_ / "gt.tum", "old truth");
  writeText(base_ / "a_file", "x");
  const fs::path bad = base_ / "a_file" / "dr.tum";  // under a regular file
  try {
    writeFilesAtomic({{base_ / "gt.tum", "new truth"}, {base_ / "new.csv", "new"}, {bad, "dr"}});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find(bad.string() + ": cannot write: "), 0U) << e.what();
  }
  EXPECT_EQ(readFile(base_ / "gt.tum"), "old truth");
  EXPECT_EQ(listing(base_), (std::set<std::string>{"a_file", "gt.tum", "marker.txt"}));
}

// A folder where a file goes is refused before anything is written.
TEST_F(StagedOutputTest, WriteFilesAtomicRefusesAFolderBeforeWriting) {
  writeText(base_ / "gt.tum", "old truth");
  fs::create_directories(base_ / "map.png" / "inner");
  try {
    writeFilesAtomic({{base_ / "gt.tum", "new truth"}, {base_ / "map.png", "png"}});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (base_ / "map.png").string() + ": is a folder, not a file");
  }
  EXPECT_EQ(readFile(base_ / "gt.tum"), "old truth");
  EXPECT_EQ(listing(base_), (std::set<std::string>{"gt.tum", "map.png", "marker.txt"}));
}

}  // namespace
}  // namespace flsim
