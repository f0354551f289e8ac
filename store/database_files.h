// The files SQLite keeps for a database — the main file and its -wal, -shm and -journal
// companions — and the guard that keeps a command's output file (export, backup) off them.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "store/sqlite.h"

namespace rotorstudy::store {

// The absolute path of the open database's main file and its companion files, in that order.
std::vector<std::string> DatabaseFiles(const Connection& connection);

// Throws InputError ("refusing to write the <what> to 'target': it is the database ...") when
// `target` names one of DatabaseFiles(connection), however it is spelled: by device and inode
// when both exist (hard links, symlinks, relative paths), otherwise by canonical path (after
// following symlinks, dangling ones included).
void RefuseDatabaseFileTarget(const Connection& connection, const std::string& target,
                              std::string_view what);

// A temporary file next to `target` that the caller fills and then moves into place with
// Commit(); unless committed, the destructor removes it (and the SQLite companions of it, for a
// temporary database). The name is `<target>.partial-<pid>` created with O_EXCL, so it never
// replaces anything.
class PartialFile {
 public:
  explicit PartialFile(const std::string& target);
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;
  ~PartialFile();
  const std::string& path() const { return path_; }
  // Flushes the file to disk, renames it onto the target and syncs the directory.
  void Commit();

 private:
  std::string target_;
  std::string path_;
  bool committed_ = false;
};

}  // namespace rotorstudy::store
