// `cavopt merge`: shards of one study (Slurm array tasks, or several
// workstations' runs) brought into one database (issue 14).
//
//   MergeShards(DatabaseMerge::Options{}, "study.db", {"shard-1.db", "shard-2.db"});
//
// Cases are matched by their case hash, attempts by their uid (schema v7):
// every attempt of every shard is kept once, so merging a shard twice
// changes nothing. Where two databases hold a solution of the same case, the
// better converged one is kept (lower J; a tie keeps the one already there).
// Shards of another schema version, or holding a study the output does not
// (by name and file hash), are refused before anything is written. A shard
// in a folder this process cannot write (a read-only mount) is read
// immutable, through a copy beside the output, if its -wal holds nothing,
// else refused naming the folder; an output there is refused as the output.
#pragma once

#include <set>
#include <string>
#include <vector>

namespace cavopt {

struct DatabaseMerge {
  struct Options {
    double busy_timeout_s = 30.0;
  };
  struct Summary {
    int shards = 0;
    int jobs_added = 0;
    int attempts_added = 0, attempts_present = 0;
    int runs_added = 0;
    int solutions_added = 0, solutions_replaced = 0, solutions_kept = 0;
    std::string Report() const;
  };
};

/// What a database held before a shard's run: the uids of its attempts and
/// runs (the shard started as a copy of the merged database).
struct ShardBaseline {
  std::set<std::string> attempts, runs;
};
ShardBaseline ReadShardBaseline(const std::string& db_path);

/// Writes to `out_path` (atomically: a `.part` file renamed) what the shard
/// `db_path` added to its baseline: its new attempts with their points, its
/// runs, the solutions of the cases it made attempts of, and every case and
/// study row (small). Merged into the database the baseline was a copy of,
/// it gives what the whole shard would, at a fraction of the size.
void WriteShardDelta(const std::string& db_path, const std::string& out_path, const ShardBaseline& baseline);

/// Merges each shard into `out_path` (created if missing), one transaction
/// per shard. Throws SqliteError or std::runtime_error naming the file for a
/// shard it refuses; nothing is written then.
DatabaseMerge::Summary MergeShards(const DatabaseMerge::Options& options, const std::string& out_path,
                                   const std::vector<std::string>& shard_paths);

}  // namespace cavopt
