#pragma once
// All-or-nothing output. Files are written into a staging directory beside the destination and
// moved into place by commit(); if anything throws first, the destructor removes the staging
// directory (and any parent directories it had to create), so a failed run leaves nothing.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace flsim {

class StagedOutput {
 public:
  /// Prepares staging for `out_dir`. Throws Error naming the directory when it cannot be
  /// created or written (a path under a regular file, a read-only filesystem, ...).
  explicit StagedOutput(std::filesystem::path out_dir);
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  /// Where to write the file `name` (relative, may contain sub-directories) before commit.
  std::filesystem::path path(const std::string& name) const;
  /// Moves every staged file into the destination, replacing files of the same name. All or
  /// nothing: if a file cannot go in (a folder in its way, ...), it throws Error naming it and
  /// the destination is as it was before.
  void commit();
  const std::filesystem::path& destination() const { return out_dir_; }
  /// Throws the Error commit() would if the files `names` (relative) could not go into the
  /// destination (a folder where one goes, a file where its folder goes): a command that knows
  /// what it will write calls it before a long run, not only to find out at the end.
  void requirePlaceable(const std::vector<std::string>& names) const;

 private:
  void rollback() noexcept;
  /// Throws unless the staged file `rel` can go into the destination; makes its missing folders
  /// there (listing them in `created`), or, with `created` null, only checks.
  void placeable(const std::filesystem::path& rel, std::vector<std::filesystem::path>* created) const;

  std::filesystem::path out_dir_;
  std::filesystem::path staging_;
  std::vector<std::filesystem::path> created_parents_;
  bool committed_{false};
};

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so a
/// reader never sees a torn file. Throws Error naming the path on failure.
void writeFileAtomic(const std::filesystem::path& path, const std::string& bytes);

/// Writes several files, wherever they are, all or nothing: each through a temporary beside it,
/// then each moved into place, a file it replaces moved aside first. If any step fails, it
/// throws Error naming the file, and every destination is as it was (a replaced file back, a
/// new one gone, no temporaries left). A destination that is a folder is an error before
/// anything is written.
void writeFilesAtomic(const std::vector<std::pair<std::filesystem::path, std::string>>& files);

}  // namespace flsim
