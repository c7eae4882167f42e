#include "train/trajectory_store.h"

#include <lmdb.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <utility>

#include "core/error.h"
#include "core/log.h"

namespace rvinav {

namespace {

// Reserved keys: the schema header and the producing config. Every key starting with "__" is reserved so
// that later headers can be added without colliding with a record; keys()/size() never list them.
const char* const kSchemaKey = "__schema__";
const char* const kProducerKey = "__producer__";
bool is_reserved(const std::string& key) { return key.size() >= 2 && key[0] == '_' && key[1] == '_'; }

// The map starts small so that the growth path runs in ordinary use (and in the tests) rather than only on
// huge collections; it doubles on MDB_MAP_FULL up to a limit far beyond any collection here.
constexpr size_t kInitialMapSize = size_t{64} << 20;
constexpr size_t kMaxMapSize = size_t{1} << 40;

[[noreturn]] void fail_mdb(const std::string& path, const std::string& record, const std::string& what, int rc) {
  fail(path, record, "", what + ": " + mdb_strerror(rc));
}

// RAII for MDB_env: closed on destruction.
class Env {
 public:
  Env() = default;
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;
  ~Env() {
    if (env_) mdb_env_close(env_);
  }
  MDB_env* get() const { return env_; }
  MDB_env** out() { return &env_; }

 private:
  MDB_env* env_ = nullptr;
};

// RAII for MDB_txn: aborted on destruction unless committed.
class Txn {
 public:
  Txn(MDB_env* env, unsigned flags, const std::string& path) : path_(path) {
    int rc = mdb_txn_begin(env, nullptr, flags, &txn_);
    if (rc == MDB_MAP_RESIZED) {
      // Another process grew the map: adopt its size and retry.
      mdb_env_set_mapsize(env, 0);
      rc = mdb_txn_begin(env, nullptr, flags, &txn_);
    }
    if (rc != 0) {
      txn_ = nullptr;
      fail_mdb(path, "", "cannot begin a transaction", rc);
    }
  }
  Txn(const Txn&) = delete;
  Txn& operator=(const Txn&) = delete;
  ~Txn() { abort(); }
  MDB_txn* get() const { return txn_; }
  // Returns the LMDB code (the transaction is gone either way).
  int commit() {
    int rc = mdb_txn_commit(txn_);
    txn_ = nullptr;
    return rc;
  }
  void abort() {
    if (txn_) mdb_txn_abort(txn_);
    txn_ = nullptr;
  }

 private:
  MDB_txn* txn_ = nullptr;
  std::string path_;
};

MDB_val as_val(const std::string& s) {
  MDB_val v;
  v.mv_size = s.size();
  v.mv_data = const_cast<char*>(s.data());
  return v;
}

// Returns false when the key is absent; `check` (may be empty) vets the value before it is copied.
bool get_value(MDB_txn* txn, MDB_dbi dbi, const std::string& key, std::string& out, const std::string& path,
               const std::function<void(const MDB_val&)>& check = {}) {
  MDB_val k = as_val(key), v;
  int rc = mdb_get(txn, dbi, &k, &v);
  if (rc == MDB_NOTFOUND) return false;
  if (rc != 0) fail_mdb(path, "record " + key, "cannot read", rc);
  if (check) check(v);
  out.assign(static_cast<const char*>(v.mv_data), v.mv_size);
  return true;
}

// The JSON header stored under `key` (null when absent); Error naming the file and key when unreadable.
Json read_header(MDB_txn* txn, MDB_dbi dbi, const char* key, const std::string& path, const char* what,
                 const std::function<void(const MDB_val&)>& check = {}) {
  std::string text;
  if (!get_value(txn, dbi, key, text, path, check)) return Json();
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail(path, key, "", std::string("unreadable ") + what + " header: " + e.what());
  }
}


}  // namespace

uint32_t store_format_version(int action_space) { return action_space == TrajectoryRecord::kLowLevel ? 1 : 2; }

void to_json(Json& j, const StoreSchema& s) {
  j = Json{{"format_version", s.format_version},
           {"task", s.task},
           {"views", s.views},
           {"rgb_dim", s.rgb_dim},
           {"depth_dim", s.depth_dim},
           {"map_size", s.map_size},
           {"vsp_categories", s.vsp_categories}};
  // Only waypoint stores carry the key: a low-level store's header is what it was before the waypoint space.
  if (s.action_space != TrajectoryRecord::kLowLevel) j["action_space"] = s.action_space;
}

void from_json(const Json& j, StoreSchema& s) {
  j.at("format_version").get_to(s.format_version);
  j.at("task").get_to(s.task);
  j.at("views").get_to(s.views);
  j.at("rgb_dim").get_to(s.rgb_dim);
  j.at("depth_dim").get_to(s.depth_dim);
  j.at("map_size").get_to(s.map_size);
  j.at("vsp_categories").get_to(s.vsp_categories);
  s.action_space = j.value("action_space", static_cast<int>(TrajectoryRecord::kLowLevel));
}

struct TrajectoryStore::Impl {
  std::string path;
  StoreSchema schema;
  Json producer;
  bool read_only = true;
  int commit_every = 16;
  size_t map_size = kInitialMapSize;
  Env env;
  MDB_dbi dbi = 0;
  // Encoded records not yet committed, by key (a second put of a key replaces the first).
  std::map<std::string, std::string> pending;
  // Where data.mdb is mapped and how long the file is: LMDB hands out pointers into the map and trusts
  // the sizes stored in the file, so a value that reaches past the end of the file would be a SIGBUS
  // on reading. 0 when the mapping could not be found (the checks are then skipped).
  uintptr_t map_begin = 0;
  mutable uint64_t file_bytes = 0;

  std::string data_file() const { return (std::filesystem::path(path) / "data.mdb").string(); }

  uint64_t current_file_bytes() const {
    std::error_code ec;
    auto n = std::filesystem::file_size(data_file(), ec);
    return ec ? 0 : static_cast<uint64_t>(n);
  }

  // The file must hold every page the environment's newest meta page says is in use; a truncated
  // data.mdb is an Error here instead of a SIGBUS inside LMDB later.
  void check_file_covers_pages() {
    MDB_envinfo info;
    MDB_stat st;
    int rc = mdb_env_info(env.get(), &info);
    if (rc != 0) fail_mdb(path, "", "cannot read the environment info", rc);
    rc = mdb_env_stat(env.get(), &st);
    if (rc != 0) fail_mdb(path, "", "cannot read the environment statistics", rc);
    file_bytes = current_file_bytes();
    const uint64_t needed = (static_cast<uint64_t>(info.me_last_pgno) + 1) * st.ms_psize;
    if (file_bytes < needed) {
      fail(data_file(), "", "",
           "truncated: " + std::to_string(file_bytes) + " bytes, the store's last page " +
               std::to_string(info.me_last_pgno) + " needs " + std::to_string(needed) + " (a damaged store: collect it again)");
    }
  }

  // Finds the mapping of data.mdb that holds `inside` (a pointer LMDB returned) in /proc/self/maps.
  void locate_map(const void* inside) {
    std::ifstream maps("/proc/self/maps");
    std::string line;
    const auto p = reinterpret_cast<uintptr_t>(inside);
    while (std::getline(maps, line)) {
      unsigned long long lo = 0, hi = 0, offset = 0;
      if (std::sscanf(line.c_str(), "%llx-%llx %*s %llx", &lo, &hi, &offset) != 3) continue;
      if (p >= lo && p < hi && offset <= lo) {
        map_begin = static_cast<uintptr_t>(lo - offset);  // the file's byte 0 (the map may be split in pieces)
        return;
      }
    }
  }

  // Error unless [v, v + size) lies inside data.mdb (re-reading the size once: a writer grows it).
  void check_value_bounds(const MDB_val& v, const std::string& key) const {
    if (map_begin == 0) return;
    const auto p = reinterpret_cast<uintptr_t>(v.mv_data);
    auto inside = [&] { return p >= map_begin && v.mv_size <= file_bytes && p - map_begin <= file_bytes - v.mv_size; };
    if (inside()) return;
    file_bytes = current_file_bytes();
    if (inside()) return;
    fail(path, "record " + key, "size",
         "the value (" + std::to_string(v.mv_size) + " bytes) reaches past the end of data.mdb (" +
             std::to_string(file_bytes) + " bytes): a damaged store");
  }

  ~Impl() {
    try {
      commit();
    } catch (const std::exception& e) {
      spdlog::error("trajectory store {}: {} uncommitted record(s) lost: {}", path, pending.size(), e.what());
    }
  }

  void open_env(unsigned flags) {
    int rc = mdb_env_create(env.out());
    if (rc != 0) fail_mdb(path, "", "cannot create an LMDB environment", rc);
    // On reopen LMDB raises a smaller requested size to the data already in the file.
    rc = mdb_env_set_mapsize(env.get(), map_size);
    if (rc != 0) fail_mdb(path, "", "cannot set the map size", rc);
    // NOTLS: read transactions are not tied to the thread that opened them (a store may be used from a
    // worker thread); the store itself is not thread-safe and keeps every read transaction short.
    if (std::filesystem::exists(data_file()) && current_file_bytes() == 0 && (flags & MDB_RDONLY)) {
      fail(data_file(), "", "", "empty file: not a trajectory store");
    }
    rc = mdb_env_open(env.get(), path.c_str(), flags | MDB_NOTLS, 0664);
    if (rc == EACCES && (flags & MDB_RDONLY)) {
      // A read-only copy (a shared, write-protected data folder): the lock file cannot be opened for
      // writing, so read without it. Readers need no lock as long as nobody writes the store meanwhile.
      mdb_env_close(env.get());
      *env.out() = nullptr;
      rc = mdb_env_create(env.out());
      if (rc != 0) fail_mdb(path, "", "cannot create an LMDB environment", rc);
      mdb_env_set_mapsize(env.get(), map_size);
      rc = mdb_env_open(env.get(), path.c_str(), flags | MDB_NOTLS | MDB_NOLOCK, 0664);
    }
    if (rc != 0) fail_mdb(path, "", "cannot open the trajectory store", rc);
    check_file_covers_pages();
    MDB_envinfo info;
    if (mdb_env_info(env.get(), &info) == 0) map_size = info.me_mapsize;
  }

  // Opens the main database handle inside `txn`; it becomes shared once the transaction commits.
  void open_dbi(Txn& txn) {
    int rc = mdb_dbi_open(txn.get(), nullptr, 0, &dbi);
    if (rc != 0) fail_mdb(path, "", "cannot open the main database", rc);
  }

  // The header read finds the mapping (its value points into it) and then checks that value too.
  std::function<void(const MDB_val&)> locate_and_check() {
    return [this](const MDB_val& v) {
      locate_map(v.mv_data);
      check_value_bounds(v, kSchemaKey);
    };
  }

  void grow_map() {
    if (map_size >= kMaxMapSize) {
      fail(path, "", "", "LMDB map full at the " + std::to_string(kMaxMapSize >> 30) + " GiB limit");
    }
    size_t next = std::min(map_size * 2, kMaxMapSize);
    int rc = mdb_env_set_mapsize(env.get(), next);
    if (rc != 0) fail_mdb(path, "", "cannot grow the map to " + std::to_string(next) + " bytes", rc);
    spdlog::debug("trajectory store {}: map grown to {} MiB", path, next >> 20);
    map_size = next;
  }

  void commit() {
    if (pending.empty() || read_only) return;
    // The whole batch goes in one transaction; when the map fills, abort, grow and redo the batch, so that
    // a batch is either entirely committed or entirely pending.
    for (;;) {
      Txn txn(env.get(), 0, path);
      int rc = 0;
      for (const auto& [key, blob] : pending) {
        MDB_val k = as_val(key), v = as_val(blob);
        rc = mdb_put(txn.get(), dbi, &k, &v, 0);
        if (rc == MDB_MAP_FULL) break;
        if (rc != 0) fail_mdb(path, "record " + key, "cannot write", rc);
      }
      if (rc == 0) {
        rc = txn.commit();
        if (rc == 0) break;
        if (rc != MDB_MAP_FULL) fail_mdb(path, "", "cannot commit " + std::to_string(pending.size()) + " record(s)", rc);
      }
      txn.abort();
      grow_map();
    }
    pending.clear();
  }
};

TrajectoryStore::TrajectoryStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TrajectoryStore::TrajectoryStore(TrajectoryStore&&) noexcept = default;
TrajectoryStore& TrajectoryStore::operator=(TrajectoryStore&&) noexcept = default;
TrajectoryStore::~TrajectoryStore() = default;  // Impl's destructor commits and logs

TrajectoryStore TrajectoryStore::open_for_write(const std::string& path, const StoreSchema& schema,
                                                const Json& producer, int commit_every) {
  if (commit_every < 1) fail(path, "", "commit_every", "must be >= 1, got " + std::to_string(commit_every));
  if (schema.format_version != store_format_version(schema.action_space)) {
    fail(path, "schema", "format_version",
         "is " + std::to_string(schema.format_version) + ", this build writes " +
             std::to_string(store_format_version(schema.action_space)) + " for action space " +
             std::to_string(schema.action_space));
  }
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) fail(path, "", "", "cannot create the store directory: " + ec.message());

  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->read_only = false;
  impl->commit_every = commit_every;
  impl->open_env(0);

  Txn txn(impl->env.get(), 0, path);
  impl->open_dbi(txn);
  Json stored = read_header(txn.get(), impl->dbi, kSchemaKey, path, "schema", impl->locate_and_check());
  if (!stored.is_null()) {
    StoreSchema have;
    try {
      have = stored.get<StoreSchema>();
    } catch (const nlohmann::json::exception& e) {
      fail(path, kSchemaKey, "", std::string("unreadable schema header: ") + e.what());
    }
    // The first differing field, in declaration order.
    const std::pair<const char*, std::pair<int64_t, int64_t>> fields[] = {
        {"format_version", {have.format_version, schema.format_version}},
        {"task", {have.task, schema.task}},
        {"views", {have.views, schema.views}},
        {"rgb_dim", {have.rgb_dim, schema.rgb_dim}},
        {"depth_dim", {have.depth_dim, schema.depth_dim}},
        {"map_size", {have.map_size, schema.map_size}},
        {"vsp_categories", {have.vsp_categories, schema.vsp_categories}},
        {"action_space", {have.action_space, schema.action_space}},
    };
    for (const auto& [name, values] : fields) {
      if (values.first != values.second) {
        fail(path, "schema", name,
             "the store has " + std::to_string(values.first) + ", this run has " + std::to_string(values.second));
      }
    }
    impl->schema = have;
    impl->producer = read_header(txn.get(), impl->dbi, kProducerKey, path, "producer");
    if (impl->producer.is_null()) impl->producer = Json::object();
  } else {
    impl->schema = schema;
    impl->producer = producer;
    for (const auto& [key, text] : {std::pair<std::string, std::string>{kSchemaKey, Json(schema).dump()},
                                    std::pair<std::string, std::string>{kProducerKey, producer.dump()}}) {
      MDB_val k = as_val(key), v = as_val(text);
      int rc = mdb_put(txn.get(), impl->dbi, &k, &v, 0);
      if (rc != 0) fail_mdb(path, key, "cannot write", rc);
    }
  }
  int rc = txn.commit();
  if (rc != 0) fail_mdb(path, "", "cannot commit the store header", rc);
  return TrajectoryStore(std::move(impl));
}

TrajectoryStore TrajectoryStore::open_for_read(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(path) || !fs::exists(fs::path(path) / "data.mdb")) {
    fail(path, "", "", "no trajectory store here (expected an LMDB directory with data.mdb)");
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->read_only = true;
  impl->open_env(MDB_RDONLY);

  Txn txn(impl->env.get(), MDB_RDONLY, path);
  impl->open_dbi(txn);
  Json stored = read_header(txn.get(), impl->dbi, kSchemaKey, path, "schema", impl->locate_and_check());
  if (stored.is_null()) fail(path, "", kSchemaKey, "no schema header: not a trajectory store");
  try {
    impl->schema = stored.get<StoreSchema>();
  } catch (const nlohmann::json::exception& e) {
    fail(path, kSchemaKey, "", std::string("unreadable schema header: ") + e.what());
  }
  if (impl->schema.format_version != store_format_version(impl->schema.action_space)) {
    fail(path, "schema", "format_version",
         "is " + std::to_string(impl->schema.format_version) + ", this build reads " +
             std::to_string(store_format_version(impl->schema.action_space)) + " for action space " +
             std::to_string(impl->schema.action_space));
  }
  impl->producer = read_header(txn.get(), impl->dbi, kProducerKey, path, "producer");
  if (impl->producer.is_null()) impl->producer = Json::object();
  // Committing (not aborting) the read transaction keeps the database handle open for the store's life.
  int rc = txn.commit();
  if (rc != 0) fail_mdb(path, "", "cannot finish reading the store header", rc);
  return TrajectoryStore(std::move(impl));
}

const std::string& TrajectoryStore::path() const { return impl_->path; }
const StoreSchema& TrajectoryStore::schema() const { return impl_->schema; }
const Json& TrajectoryStore::producer() const { return impl_->producer; }

void TrajectoryStore::put(const TrajectoryRecord& record) {
  Impl& s = *impl_;
  const std::string rec = "record " + record.key;
  if (s.read_only) fail(s.path, rec, "", "the store is open read-only");
  if (is_reserved(record.key)) fail(s.path, rec, "key", "keys starting with \"__\" are reserved for store headers");
  if (record.key.size() > static_cast<size_t>(mdb_env_get_maxkeysize(s.env.get()))) {
    fail(s.path, rec, "key", "longer than LMDB's " + std::to_string(mdb_env_get_maxkeysize(s.env.get())) + " bytes");
  }
  record.validate(s.path);
  const std::pair<const char*, std::pair<int, int>> dims[] = {
      {"task", {record.task, s.schema.task}},
      {"views", {record.views, s.schema.views}},
      {"rgb_dim", {record.rgb_dim, s.schema.rgb_dim}},
      {"depth_dim", {record.depth_dim, s.schema.depth_dim}},
      {"map_size", {record.map_size, s.schema.map_size}},
      {"vsp_categories", {record.vsp_categories, s.schema.vsp_categories}},
      {"action_space", {record.action_space, s.schema.action_space}},
  };
  for (const auto& [name, values] : dims) {
    if (values.first != values.second) {
      fail(s.path, rec, name,
           "the record has " + std::to_string(values.first) + ", the store's schema " +
               std::to_string(values.second));
    }
  }
  s.pending[record.key] = encode_record(record);
  if (static_cast<int>(s.pending.size()) >= s.commit_every) s.commit();
}

void TrajectoryStore::commit() { impl_->commit(); }

bool TrajectoryStore::contains(const std::string& key) const {
  const Impl& s = *impl_;
  if (s.pending.count(key)) return true;
  if (key.empty() || is_reserved(key)) return false;
  Txn txn(s.env.get(), MDB_RDONLY, s.path);
  MDB_val k = as_val(key), v;
  int rc = mdb_get(txn.get(), s.dbi, &k, &v);
  if (rc == MDB_NOTFOUND) return false;
  if (rc != 0) fail_mdb(s.path, "record " + key, "cannot read", rc);
  s.check_value_bounds(v, key);
  return true;
}

size_t TrajectoryStore::size() const {
  const Impl& s = *impl_;
  Txn txn(s.env.get(), MDB_RDONLY, s.path);
  MDB_stat st;
  int rc = mdb_stat(txn.get(), s.dbi, &st);
  if (rc != 0) fail_mdb(s.path, "", "cannot read the database statistics", rc);
  size_t reserved = 0;
  // "__" sorts before every letter and digit but not before every byte: count the reserved keys directly.
  MDB_cursor* cur = nullptr;
  rc = mdb_cursor_open(txn.get(), s.dbi, &cur);
  if (rc != 0) fail_mdb(s.path, "", "cannot open a cursor", rc);
  MDB_val k, v;
  std::string prefix = "__";
  k = as_val(prefix);
  for (rc = mdb_cursor_get(cur, &k, &v, MDB_SET_RANGE); rc == 0; rc = mdb_cursor_get(cur, &k, &v, MDB_NEXT)) {
    std::string key(static_cast<const char*>(k.mv_data), k.mv_size);
    if (!is_reserved(key)) break;
    ++reserved;
  }
  mdb_cursor_close(cur);
  if (rc != 0 && rc != MDB_NOTFOUND) fail_mdb(s.path, "", "cannot iterate the store", rc);
  return st.ms_entries - reserved;
}

std::vector<std::string> TrajectoryStore::keys() const {
  const Impl& s = *impl_;
  Txn txn(s.env.get(), MDB_RDONLY, s.path);
  MDB_cursor* cur = nullptr;
  int rc = mdb_cursor_open(txn.get(), s.dbi, &cur);
  if (rc != 0) fail_mdb(s.path, "", "cannot open a cursor", rc);
  std::vector<std::string> out;
  MDB_val k, v;
  // LMDB's default order is bytewise (memcmp, shorter first on a tie): the same as std::string's operator<.
  for (rc = mdb_cursor_get(cur, &k, &v, MDB_FIRST); rc == 0; rc = mdb_cursor_get(cur, &k, &v, MDB_NEXT)) {
    std::string key(static_cast<const char*>(k.mv_data), k.mv_size);
    if (!is_reserved(key)) out.push_back(std::move(key));
  }
  mdb_cursor_close(cur);
  if (rc != MDB_NOTFOUND) fail_mdb(s.path, "", "cannot iterate the store", rc);
  return out;
}

TrajectoryRecord TrajectoryStore::get(const std::string& key) const {
  const Impl& s = *impl_;
  auto it = s.pending.find(key);
  if (it != s.pending.end()) return decode_record(it->second, s.path, key);
  if (key.empty() || is_reserved(key)) fail(s.path, "record " + key, "", "no such record");
  std::string blob;
  {
    Txn txn(s.env.get(), MDB_RDONLY, s.path);
    if (!get_value(txn.get(), s.dbi, key, blob, s.path, [&](const MDB_val& v) { s.check_value_bounds(v, key); }))
      fail(s.path, "record " + key, "", "no such record");
  }  // the read transaction ends before decoding
  return decode_record(blob, s.path, key);
}

}  // namespace rvinav
