// `rotorstudy db backup`: a consistent copy of a live database through SQLite's online backup
// API, written to a temporary file next to the target and renamed into place.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "store/sqlite.h"

namespace rotorstudy::store {

struct BackupOptions {
  bool force = false;          // replace an existing target
  int pages_per_step = 256;    // pages copied per sqlite3_backup_step (1 MiB of 4 KiB pages)
  double busy_timeout_s = 60;  // give up when the files stay busy or locked this long
  // Called after each step with pages copied so far and the total.
  std::function<void(std::int64_t copied, std::int64_t total)> on_progress;
};

struct BackupSummary {
  std::string source;  // absolute path of the source's main file
  std::string target;
  std::int64_t pages = 0;
  std::int64_t page_size = 0;
  int schema_version = 0;
  // Counts read from the copy (0 when it has no such table, e.g. an empty store).
  std::int64_t studies = 0;
  std::int64_t evaluations = 0;
  std::int64_t results = 0;
  int busy_waits = 0;  // steps that found the source or the copy busy and slept
};

// Copies `source` to `target`. The copy is one snapshot of the source: the whole copy runs
// inside one read transaction on `source`, which in WAL mode never blocks writers (they go on
// appending to the WAL while we read). Refuses a target that is one of the source's files, and an
// existing target unless options.force; nothing appears at `target` unless the copy is whole.
BackupSummary BackupDatabase(Connection& source, const std::string& target,
                             const BackupOptions& options = {});

}  // namespace rotorstudy::store
