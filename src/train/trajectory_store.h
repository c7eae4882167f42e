#pragma once
// The LMDB trajectory store (`data/trajectories/<name>.lmdb`, an LMDB environment directory). A schema
// header (format version, dimensions, task) and the config that produced the store live under reserved
// keys; every other key holds one encoded TrajectoryRecord. Writes are buffered and committed every
// `commit_every` records, so an interrupted collection loses at most the uncommitted records, which a
// resumed run (skipping contains(key)) redoes: nothing is duplicated or lost. The map grows on
// MDB_MAP_FULL instead of failing. LMDB never appears in this header.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "train/trajectory_record.h"

namespace rvinav {

struct StoreSchema {
  uint32_t format_version = 1;  // 1: low-level stores (as before the waypoint space), 2: waypoint stores
  int task = 0;  // TaskKind as int
  int action_space = TrajectoryRecord::kLowLevel;  // every record's
  int views = 0, rgb_dim = 0, depth_dim = 0, map_size = 0, vsp_categories = 0;
};
// The record format version a store of `action_space` is written in.
uint32_t store_format_version(int action_space);
void to_json(Json& j, const StoreSchema& s);
void from_json(const Json& j, StoreSchema& s);

class TrajectoryStore {
 public:
  // Opens `path` for writing, creating it when absent. An existing store must have an equal schema: any
  // differing field is an Error naming the file and the field. `producer` (the collection config) is
  // stored on creation and kept on reopen.
  static TrajectoryStore open_for_write(const std::string& path, const StoreSchema& schema, const Json& producer,
                                        int commit_every = 16);
  // Opens an existing store read-only; Error naming the file when it is missing or has no schema header.
  static TrajectoryStore open_for_read(const std::string& path);

  TrajectoryStore(TrajectoryStore&&) noexcept;
  TrajectoryStore& operator=(TrajectoryStore&&) noexcept;
  ~TrajectoryStore();  // commits pending writes (errors are logged, not thrown)

  const std::string& path() const;
  const StoreSchema& schema() const;
  const Json& producer() const;

  // Buffers a record (validated, and its dimensions checked against the schema); commits once
  // commit_every records are pending. A key already in the store is overwritten.
  void put(const TrajectoryRecord& record);
  void commit();  // writes every pending record in one transaction

  bool contains(const std::string& key) const;  // committed or pending
  size_t size() const;                          // committed records
  std::vector<std::string> keys() const;        // committed record keys, sorted
  // Error naming the file and key when the key is absent or its record is corrupt.
  TrajectoryRecord get(const std::string& key) const;

 private:
  struct Impl;
  explicit TrajectoryStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace rvinav
