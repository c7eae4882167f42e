#include "train/trajectory_record.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "core/error.h"
#include "lang/component.h"

namespace rvinav {

namespace {

// Blob layout (every integer little-endian):
//   "RVTR" | u32 format version | fields in the order of write_fields() | u32 CRC32 of everything before it.
// Strings are a u32 byte count then the bytes; vectors a u64 element count then the elements.
constexpr char kMagic[4] = {'R', 'V', 'T', 'R'};
constexpr size_t kHeaderBytes = 8;  // magic + version
constexpr size_t kCrcBytes = 4;

// Any single dimension above this is garbage, not data; it also keeps the size products in int64.
constexpr int64_t kMaxDim = int64_t{1} << 20;

constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

template <class T>
using Bits = std::conditional_t<sizeof(T) == 1, uint8_t,
                                std::conditional_t<sizeof(T) == 2, uint16_t,
                                                   std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;

class Writer {
 public:
  template <class T>
  void scalar(T v) {
    static_assert(std::is_arithmetic_v<T>);
    Bits<T> bits;
    std::memcpy(&bits, &v, sizeof(T));
    for (size_t i = 0; i < sizeof(T); ++i) out_.push_back(static_cast<char>((bits >> (8 * i)) & 0xFF));
  }
  void str(const std::string& s) {
    scalar<uint32_t>(static_cast<uint32_t>(s.size()));
    out_.append(s);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    scalar<uint64_t>(v.size());
    if (kHostLittleEndian || sizeof(T) == 1) {
      out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    } else {
      for (T x : v) scalar(x);
    }
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, size_t begin, size_t end, const std::string& source, const std::string& key)
      : data_(bytes.data()), pos_(begin), end_(end), source_(source), key_(key) {}

  template <class T>
  T scalar(const char* field) {
    need(sizeof(T), field);
    Bits<T> bits = 0;
    for (size_t i = 0; i < sizeof(T); ++i) {
      bits |= static_cast<Bits<T>>(static_cast<uint8_t>(data_[pos_ + i])) << (8 * i);
    }
    pos_ += sizeof(T);
    T v;
    std::memcpy(&v, &bits, sizeof(T));
    return v;
  }
  std::string str(const char* field) {
    uint32_t n = scalar<uint32_t>(field);
    need(n, field);
    std::string s(data_ + pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  std::vector<T> vec(const char* field) {
    uint64_t n = scalar<uint64_t>(field);
    // Divide rather than multiply: a garbage count must not overflow the check.
    if (n > (end_ - pos_) / sizeof(T)) {
      fail_field(field, "truncated (" + std::to_string(n) + " elements announced, " +
                            std::to_string((end_ - pos_) / sizeof(T)) + " fit in the remaining bytes)");
    }
    std::vector<T> v(static_cast<size_t>(n));
    if (kHostLittleEndian || sizeof(T) == 1) {
      if (n) std::memcpy(v.data(), data_ + pos_, n * sizeof(T));
      pos_ += n * sizeof(T);
    } else {
      for (auto& x : v) x = scalar<T>(field);
    }
    return v;
  }
  size_t remaining() const { return end_ - pos_; }
  [[noreturn]] void fail_field(const char* field, const std::string& problem) const {
    fail(source_, "record " + key_, field, problem);
  }

 private:
  void need(size_t n, const char* field) const {
    if (n > end_ - pos_) {
      fail_field(field, "truncated (needs " + std::to_string(n) + " bytes, " + std::to_string(end_ - pos_) +
                            " left)");
    }
  }
  const char* data_;
  size_t pos_, end_;
  const std::string& source_;
  const std::string& key_;
};

uint32_t crc_of(const char* data, size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib's length is a uInt: feed large blobs in chunks.
  while (n > 0) {
    uInt chunk = static_cast<uInt>(std::min<size_t>(n, size_t{1} << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<uint32_t>(crc);
}

template <class T>
void check_size(const std::string& source, const TrajectoryRecord& r, const char* field, const std::vector<T>& v,
                int64_t expect, const char* shape) {
  if (static_cast<int64_t>(v.size()) != expect) {
    fail(source, "record " + r.key, field,
         "has " + std::to_string(v.size()) + " elements, expected " + shape + " = " + std::to_string(expect));
  }
}

template <class T>
void check_range(const std::string& source, const TrajectoryRecord& r, const char* field, const std::vector<T>& v,
                 int lo, int hi) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] < lo || v[i] > hi) {
      fail(source, "record " + r.key, field,
           "element " + std::to_string(i) + " is " + std::to_string(static_cast<int>(v[i])) + ", must be in [" +
               std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  }
}

void check_finite(const std::string& source, const TrajectoryRecord& r, const char* field,
                  const std::vector<float>& v) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      fail(source, "record " + r.key, field, "element " + std::to_string(i) + " is not finite");
    }
  }
}

}  // namespace

void TrajectoryRecord::validate(const std::string& source) const {
  const std::string rec = "record " + key;
  if (key.empty()) fail(source, "record", "key", "is empty");
  auto dim = [&](const char* field, int v, int64_t lo) {
    if (v < lo || v > kMaxDim) {
      fail(source, rec, field,
           std::to_string(v) + " out of range [" + std::to_string(lo) + ", " + std::to_string(kMaxDim) + "]");
    }
  };
  dim("task", task, 0);
  dim("views", views, 1);
  dim("rgb_dim", rgb_dim, 0);
  dim("depth_dim", depth_dim, 0);
  dim("map_size", map_size, 0);
  dim("vsp_categories", vsp_categories, 0);
  dim("steps", steps, 1);
  if (action_space != kLowLevel && action_space != kWaypoint)
    fail(source, rec, "action_space", std::to_string(action_space) + " is not 0 (low_level) or 1 (waypoint)");

  const int64_t T = steps, K = views, H = map_size, C = vsp_categories, L = static_cast<int64_t>(instruction.size());
  check_size(source, *this, "rgb", rgb, T * K * rgb_dim, "steps*views*rgb_dim");
  check_size(source, *this, "depth", depth, T * K * depth_dim, "steps*views*depth_dim");
  check_size(source, *this, "view_heading", view_heading, T * K, "steps*views");
  check_size(source, *this, "pose", pose, T * 4, "steps*4");
  check_size(source, *this, "position", position, T * 2, "steps*2");
  check_size(source, *this, "prev_action", prev_action, T, "steps");
  check_size(source, *this, "expert_action", expert_action, T, "steps");
  check_size(source, *this, "taken_action", taken_action, T, "steps");
  check_size(source, *this, "ego_map", ego_map, T * H * H, "steps*map_size*map_size");
  check_size(source, *this, "vsp_presence", vsp_presence, T * K * C, "steps*views*vsp_categories");
  check_size(source, *this, "vsp_area", vsp_area, T * K * C, "steps*views*vsp_categories");
  check_size(source, *this, "progress", progress, T, "steps");
  check_size(source, *this, "pano_rgb", pano_rgb, T * rgb_dim, "steps*rgb_dim");
  check_size(source, *this, "components", components, L, "instruction length");
  if (sub_instructions.size() % 4 != 0) {
    fail(source, rec, "sub_instructions",
         "has " + std::to_string(sub_instructions.size()) + " elements, not a multiple of 4");
  }

  // Action ids as DESIGN §4: 0 STOP, 1 FORWARD, 2 LEFT, 3 RIGHT; −1 = no previous action. Waypoint space:
  // 0 STOP, 1 + i candidate i, and a label never names a candidate the decision does not have.
  const int last_action = action_space == kWaypoint ? kCandidates : 3;
  check_range(source, *this, "prev_action", prev_action, -1, last_action);
  check_range(source, *this, "expert_action", expert_action, 0, last_action);
  check_range(source, *this, "taken_action", taken_action, 0, last_action);
  if (action_space == kWaypoint) {
    check_size(source, *this, "prev_move", prev_move, T * 4, "steps*4");
    check_size(source, *this, "candidates", candidates, T * kCandidates * 2, "steps*5*2");
    check_size(source, *this, "candidate_count", candidate_count, T, "steps");
    check_range(source, *this, "candidate_count", candidate_count, 0, kCandidates);
    check_finite(source, *this, "prev_move", prev_move);
    check_finite(source, *this, "candidates", candidates);
    for (int64_t t = 0; t < T; ++t) {
      const size_t i = static_cast<size_t>(t);
      if (expert_action[i] > candidate_count[i] || taken_action[i] > candidate_count[i])
        fail(source, rec, expert_action[i] > candidate_count[i] ? "expert_action" : "taken_action",
             "step " + std::to_string(t) + " names a candidate beyond its " + std::to_string(candidate_count[i]));
    }
  } else if (!prev_move.empty() || !candidates.empty() || !candidate_count.empty()) {
    fail(source, rec, "candidates", "waypoint fields in a low-level record");
  }
  check_range(source, *this, "ego_map", ego_map, -1, 40);
  check_range(source, *this, "vsp_presence", vsp_presence, 0, 1);
  check_range(source, *this, "components", components, 0, kNumComponents - 1);
  for (size_t i = 0; i < instruction.size(); ++i) {
    if (instruction[i] < 0) fail(source, rec, "instruction", "token " + std::to_string(i) + " is negative");
  }
  check_finite(source, *this, "progress", progress);
  check_finite(source, *this, "pose", pose);
  check_finite(source, *this, "position", position);
  check_finite(source, *this, "view_heading", view_heading);

  // Spans: token range within the instruction, step range within the trajectory, start <= end (the
  // check holds whether the ends are inclusive or exclusive).
  for (size_t s = 0; s + 3 < sub_instructions.size(); s += 4) {
    const int32_t* q = &sub_instructions[s];
    if (q[0] < 0 || q[0] > q[1] || q[1] > L || q[2] < 0 || q[2] > q[3] || q[3] > T) {
      fail(source, rec, "sub_instructions",
           "span " + std::to_string(s / 4) + " (" + std::to_string(q[0]) + ", " + std::to_string(q[1]) + ", " +
               std::to_string(q[2]) + ", " + std::to_string(q[3]) + ") is outside the instruction (" +
               std::to_string(L) + " tokens) or trajectory (" + std::to_string(T) + " steps)");
    }
  }
}

namespace {

// The one field order shared by encode and decode.
template <class Io, class R>
void visit_fields(Io& io, R& r) {
  io.str(r.key, "key");
  io.str(r.episode_id, "episode_id");
  io.str(r.scene_id, "scene_id");
  io.scalar(r.task, "task");
  io.scalar(r.views, "views");
  io.scalar(r.rgb_dim, "rgb_dim");
  io.scalar(r.depth_dim, "depth_dim");
  io.scalar(r.map_size, "map_size");
  io.scalar(r.vsp_categories, "vsp_categories");
  io.scalar(r.steps, "steps");
  io.vec(r.rgb, "rgb");
  io.vec(r.depth, "depth");
  io.vec(r.view_heading, "view_heading");
  io.vec(r.pose, "pose");
  io.vec(r.position, "position");
  io.vec(r.prev_action, "prev_action");
  io.vec(r.expert_action, "expert_action");
  io.vec(r.taken_action, "taken_action");
  io.vec(r.ego_map, "ego_map");
  io.vec(r.vsp_presence, "vsp_presence");
  io.vec(r.vsp_area, "vsp_area");
  io.vec(r.progress, "progress");
  io.vec(r.pano_rgb, "pano_rgb");
  io.vec(r.instruction, "instruction");
  io.vec(r.components, "components");
  io.vec(r.sub_instructions, "sub_instructions");
}

// Version 2's additions, after the version-1 fields.
template <class Io, class R>
void visit_waypoint_fields(Io& io, R& r) {
  io.scalar(r.action_space, "action_space");
  io.vec(r.prev_move, "prev_move");
  io.vec(r.candidates, "candidates");
  io.vec(r.candidate_count, "candidate_count");
}

struct EncodeIo {
  Writer& w;
  void str(const std::string& s, const char*) { w.str(s); }
  void scalar(int v, const char*) { w.scalar<int32_t>(v); }
  template <class T>
  void vec(const std::vector<T>& v, const char*) { w.vec(v); }
};

struct DecodeIo {
  Reader& rd;
  void str(std::string& s, const char* field) { s = rd.str(field); }
  void scalar(int& v, const char* field) { v = rd.scalar<int32_t>(field); }
  template <class T>
  void vec(std::vector<T>& v, const char* field) { v = rd.vec<T>(field); }
};

}  // namespace

std::string encode_record(const TrajectoryRecord& r) {
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  const bool waypoint = r.action_space != TrajectoryRecord::kLowLevel;
  w.scalar<uint32_t>(waypoint ? TrajectoryRecord::kFormatVersion : 1);
  EncodeIo io{w};
  visit_fields(io, r);
  if (waypoint) visit_waypoint_fields(io, r);
  w.scalar<uint32_t>(crc_of(w.bytes().data(), w.bytes().size()));
  return std::move(w.bytes());
}

TrajectoryRecord decode_record(const std::string& bytes, const std::string& source, const std::string& key) {
  const std::string rec = "record " + key;
  if (bytes.size() < kHeaderBytes + kCrcBytes) {
    fail(source, rec, "header", "truncated (" + std::to_string(bytes.size()) + " bytes)");
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) fail(source, rec, "magic", "not a trajectory record");
  const size_t payload_end = bytes.size() - kCrcBytes;
  Reader header(bytes, 4, payload_end, source, key);
  uint32_t version = header.scalar<uint32_t>("format_version");
  if (version < 1 || version > TrajectoryRecord::kFormatVersion) {
    fail(source, rec, "format_version",
         "is " + std::to_string(version) + ", this build reads 1 to " + std::to_string(TrajectoryRecord::kFormatVersion));
  }
  // Fields first (bounds-checked, so a truncated blob names the field it ends in), then the CRC over them.
  TrajectoryRecord r;
  Reader rd(bytes, kHeaderBytes, payload_end, source, key);
  DecodeIo io{rd};
  visit_fields(io, r);
  if (version >= 2) {
    visit_waypoint_fields(io, r);
    if (r.action_space == TrajectoryRecord::kLowLevel) fail(source, rec, "action_space", "0 in a version-2 record");
  }
  if (rd.remaining() != 0) fail(source, rec, "crc", std::to_string(rd.remaining()) + " unexpected bytes before it");
  Reader tail(bytes, payload_end, bytes.size(), source, key);
  uint32_t stored = tail.scalar<uint32_t>("crc");
  uint32_t actual = crc_of(bytes.data(), payload_end);
  if (stored != actual) fail(source, rec, "crc", "mismatch (corrupt record)");
  if (!key.empty() && r.key != key) fail(source, rec, "key", "blob holds record '" + r.key + "'");
  r.validate(source);
  return r;
}

}  // namespace rvinav
