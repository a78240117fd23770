#include "flsim/util/staged_output.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

#include "flsim/util/error.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

std::string systemError(const std::error_code& ec) {
  return ec.message();
}

}  // namespace

StagedOutput::StagedOutput(fs::path out_dir) : out_dir_(std::move(out_dir)) {
  if (out_dir_.empty()) throw Error("output directory: empty path");
  out_dir_ = fs::absolute(out_dir_).lexically_normal();
  if (out_dir_.has_filename() == false) out_dir_ = out_dir_.parent_path();
  std::error_code ec;
  if (fs::exists(out_dir_, ec) && !fs::is_directory(out_dir_, ec))
    throw Error(out_dir_.string() + ": output path exists and is not a directory");

  // Create missing parents, remembering them so a failed run can take them away again.
  std::vector<fs::path> missing;
  for (fs::path p = out_dir_.parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.root_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && ec) {
      rollback();
      throw Error(out_dir_.string() + ": cannot create output directory: " + systemError(ec));
    }
    created_parents_.push_back(*it);
  }

  const std::string tag = ".flsim-staging-" + std::to_string(::getpid());
  staging_ = fs::is_directory(out_dir_, ec) ? out_dir_ / tag
                                            : out_dir_.parent_path() / ("." + out_dir_.filename().string() + tag);
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec)) {
    const std::string why = ec ? systemError(ec) : "unknown error";
    rollback();
    throw Error(out_dir_.string() + ": cannot write output directory: " + why);
  }
  if (::access(staging_.c_str(), W_OK) != 0) {
    const std::string why = std::strerror(errno);
    rollback();
    throw Error(out_dir_.string() + ": output directory is not writable: " + why);
  }
}

StagedOutput::~StagedOutput() {
  if (!committed_) rollback();
}

fs::path StagedOutput::path(const std::string& name) const {
  const fs::path p = staging_ / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  return p;
}

void StagedOutput::placeable(const fs::path& rel, std::vector<fs::path>* created) const {
  std::error_code ec;
  fs::path d = out_dir_;
  for (const fs::path& part : rel.parent_path()) {
    d /= part;
    if (fs::is_directory(d, ec)) continue;
    if (fs::exists(d, ec))
      throw Error(d.string() + ": cannot move output into place: a file is in the way of a folder");
    if (!created) return;  // the rest does not exist yet: nothing more is in the way
    if (!fs::create_directory(d, ec))
      throw Error(d.string() + ": cannot move output into place: " + (ec ? systemError(ec) : std::string("?")));
    created->push_back(d);
  }
  if (fs::is_directory(out_dir_ / rel, ec))
    throw Error((out_dir_ / rel).string() + ": cannot move output into place: a folder is in the way");
}

void StagedOutput::requirePlaceable(const std::vector<std::string>& names) const {
  std::error_code ec;
  if (!fs::exists(out_dir_, ec)) return;
  for (const std::string& name : names) placeable(name, nullptr);
}

void StagedOutput::commit() {
  std::error_code ec;
  if (!fs::exists(out_dir_, ec)) {
    fs::rename(staging_, out_dir_, ec);
    if (ec) throw Error(out_dir_.string() + ": cannot move output into place: " + systemError(ec));
    committed_ = true;
    return;
  }
  // Into an existing directory, all or nothing. First every destination is checked (a folder or
  // a file where a file or a folder goes fails here, before anything moves), then the files go
  // in one by one, each file they replace moved aside into the staging directory; if a move
  // still fails, the ones made are undone and the files replaced put back.
  std::vector<fs::path> files;  // relative to the staging directory
  for (auto it = fs::recursive_directory_iterator(staging_); it != fs::recursive_directory_iterator(); ++it)
    if (!it->is_directory()) files.push_back(fs::relative(it->path(), staging_));
  std::vector<fs::path> created;  // sub-directories made in the destination
  const auto undoDirectories = [&] {
    for (auto it = created.rbegin(); it != created.rend(); ++it) fs::remove(*it, ec);
  };
  for (const fs::path& rel : files) {
    try {
      placeable(rel, &created);
    } catch (const Error&) {
      undoDirectories();
      throw;
    }
  }
  const fs::path aside = staging_ / ".flsim-replaced";
  struct Move {
    fs::path dst, old;  // `old`: where the file it replaced went (empty if none)
  };
  std::vector<Move> done;
  for (const fs::path& rel : files) {
    Move m{out_dir_ / rel, {}};
    std::error_code move_ec;
    if (fs::exists(fs::symlink_status(m.dst, ec))) {
      m.old = aside / rel;
      fs::create_directories(m.old.parent_path(), move_ec);
      if (!move_ec) fs::rename(m.dst, m.old, move_ec);
    }
    if (!move_ec) fs::rename(staging_ / rel, m.dst, move_ec);
    if (move_ec) {
      if (!m.old.empty() && !fs::exists(fs::symlink_status(m.dst, ec))) fs::rename(m.old, m.dst, ec);
      for (auto it = done.rbegin(); it != done.rend(); ++it) {
        fs::remove(it->dst, ec);
        if (!it->old.empty()) fs::rename(it->old, it->dst, ec);
      }
      undoDirectories();
      throw Error(m.dst.string() + ": cannot move output into place: " + systemError(move_ec));
    }
    done.push_back(std::move(m));
  }
  fs::remove_all(staging_, ec);
  committed_ = true;
}

void StagedOutput::rollback() noexcept {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) fs::remove(*it, ec);
  created_parents_.clear();
}

void writeFileAtomic(const fs::path& path, const std::string& bytes) {
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error(path.string() + ": cannot open for writing: " + std::strerror(errno));
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(path.string() + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();  // before the clean-up resets `ec`
    fs::remove(tmp, ec);
    throw Error(path.string() + ": cannot rename temporary file: " + why);
  }
}

void writeFilesAtomic(const std::vector<std::pair<fs::path, std::string>>& files) {
  std::error_code ec;
  for (const auto& [dst, bytes] : files)
    if (fs::is_directory(fs::symlink_status(dst, ec))) throw Error(dst.string() + ": is a folder, not a file");
  const std::string tag = ".flsim-" + std::to_string(::getpid());
  struct Item {
    fs::path dst, tmp, old;  // `old`: where the file it replaces went (empty if none)
    bool placed = false;
  };
  std::vector<Item> items;
  // Puts every destination back as it was and removes what this call made.
  const auto undo = [&]() noexcept {
    std::error_code e;
    for (auto it = items.rbegin(); it != items.rend(); ++it) {
      if (it->placed) fs::remove(it->dst, e);
      if (!it->old.empty()) fs::rename(it->old, it->dst, e);
      fs::remove(it->tmp, e);
    }
  };
  for (const auto& [dst, bytes] : files) {
    const fs::path dir = dst.parent_path();
    Item item{dst, dir / ("." + dst.filename().string() + tag + ".new"), {}};
    items.push_back(item);
    std::ofstream f(item.tmp, std::ios::binary | std::ios::trunc);
    if (f) {
      f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      f.flush();
    }
    if (!f) {
      const std::string why = std::strerror(errno);
      f.close();
      undo();
      throw Error(dst.string() + ": cannot write: " + why);
    }
  }
  for (Item& item : items) {
    std::error_code move_ec;
    if (fs::exists(fs::symlink_status(item.dst, ec))) {
      const fs::path old = item.dst.parent_path() / ("." + item.dst.filename().string() + tag + ".old");
      fs::rename(item.dst, old, move_ec);
      if (!move_ec) item.old = old;
    }
    if (!move_ec) fs::rename(item.tmp, item.dst, move_ec);
    if (move_ec) {
      const std::string why = systemError(move_ec);
      undo();
      throw Error(item.dst.string() + ": cannot move output into place: " + why);
    }
    item.placed = true;
  }
  for (const Item& item : items)
    if (!item.old.empty()) fs::remove(item.old, ec);
}

}  // namespace flsim
