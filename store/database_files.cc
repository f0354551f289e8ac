// Database files and the output-file guard; see database_files.h.
#include "store/database_files.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "engine/core/errors.h"

namespace rotorstudy::store {
namespace {

namespace fs = std::filesystem;

// The absolute, symlink-free spelling of `path`, also for paths that do not exist (the existing
// prefix is resolved) and for dangling symlinks (followed by hand, as an open() would).
std::string Resolve(const std::string& path) {
  std::error_code ec;
  fs::path current = fs::absolute(path, ec);
  if (ec) return path;
  for (int hops = 0; hops < 40; ++hops) {
    const fs::file_status link = fs::symlink_status(current, ec);
    if (ec || !fs::is_symlink(link) || fs::exists(current, ec)) break;
    const fs::path to = fs::read_symlink(current, ec);
    if (ec) break;
    current = to.is_absolute() ? to : current.parent_path() / to;
  }
  const fs::path resolved = fs::weakly_canonical(current, ec);
  return (ec ? current.lexically_normal() : resolved).string();
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) == 0 && stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  return Resolve(a) == Resolve(b);
}

}  // namespace

std::vector<std::string> DatabaseFiles(const Connection& connection) {
  sqlite3* db = SqliteHandle(connection);
  if (db == nullptr) return {};  // a server's files are not the client's
  const char* main = sqlite3_db_filename(db, "main");
  if (main == nullptr || *main == '\0') return {};
  const std::string path = main;
  return {path, path + "-wal", path + "-shm", path + "-journal"};
}

void RefuseDatabaseFileTarget(const Connection& connection, const std::string& target,
                              std::string_view what) {
  static const char* const kRoles[] = {"the database", "the write-ahead log (-wal) of the database",
                                       "the shared-memory index (-shm) of the database",
                                       "the rollback journal (-journal) of the database"};
  const std::vector<std::string> files = DatabaseFiles(connection);
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (SameFile(target, files[i])) {
      throw InputError(fmt::format("refusing to write the {} to '{}': it is {} '{}'", what, target,
                                   kRoles[i], files[0]));
    }
  }
}

PartialFile::PartialFile(const std::string& target)
    : target_(target), path_(fmt::format("{}.partial-{}", target, getpid())) {
  const int fd = open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw InputError(fmt::format("cannot write '{}': {}", target_, std::strerror(errno)));
  }
  close(fd);
}

PartialFile::~PartialFile() {
  if (committed_) return;
  for (const char* suffix : {"", "-journal", "-wal", "-shm"}) unlink((path_ + suffix).c_str());
}

void PartialFile::Commit() {
  const int fd = open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0) close(fd);
    throw InputError(fmt::format("cannot write '{}': {}", target_, std::strerror(error)));
  }
  close(fd);
  if (std::rename(path_.c_str(), target_.c_str()) != 0) {
    throw InputError(fmt::format("cannot move '{}' into place as '{}': {}", path_, target_,
                                 std::strerror(errno)));
  }
  committed_ = true;
  // The rename itself survives a crash once the directory is on disk too.
  const std::string directory = fs::path(fs::absolute(target_)).parent_path().string();
  const int dir = open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    (void)fsync(dir);
    close(dir);
  }
}

}  // namespace rotorstudy::store
