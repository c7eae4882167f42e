#include "render/renderer.h"

#include <embree3/rtcore.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <new>

#include "core/error.h"
#include "core/log.h"
#include "core/threads.h"
#include "render/detail/sampled_shading.h"
#include "scene/pattern_texture.h"

namespace rvinav {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Shading constants: ambient + headlight (view-aligned Lambert) + one fixed "sun" direction, mild distance
// falloff. The sun makes differently oriented walls differ in brightness so corners read in RGB.
constexpr float kAmbient = 0.32f, kHeadlight = 0.50f, kSun = 0.38f, kFalloff = 0.045f;
const Vec3 kSunDirection{0.35, 0.85, 0.40};  // normalised where used
constexpr float kSkyR = 0.55f, kSkyG = 0.62f, kSkyB = 0.72f;  // colour where a ray leaves the scene

// Flattened per-triangle shading record, read once per pixel (one cache line).
struct alignas(64) TriShade {
  float a[3];                 // pattern texture coordinate u = a . p, in texels
  float b[3];                 // v = b . p, in texels
  float n[3];                 // unit geometric normal
  float sun_front, sun_back;  // directional term for the two sides
  int32_t texture;            // offset of the pattern's kTexSize^2 factors in the texture array
  float gain[3];              // 255 * sqrt(albedo): output channel = gain * sqrt(intensity) (gamma 2)
  int32_t sampled;            // Shading::kSampled: index into Impl::sampled; -1: procedural (the fields above)
};
static_assert(sizeof(TriShade) == 64, "one cache line per shading record");

// Patterns are baked once into periodic textures of one pattern period, so that shading is one texel load
// whatever the pattern. Output encoding is gamma 2 (a square root), so that sqrt(albedo) is baked per
// shading record and a pixel costs one square root.
constexpr int kTexSize = kPatternTexels;  // texels per pattern period (power of two)

inline int fast_floor(float x) {
  int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

// Embree's packet calls load the valid mask (and we load directions) with aligned SIMD loads.
template <class T>
struct Aligned64 {
  using value_type = T;
  Aligned64() = default;
  template <class U>
  Aligned64(const Aligned64<U>&) {}
  T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64))); }
  void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t(64)); }
  template <class U>
  bool operator==(const Aligned64<U>&) const { return true; }
  template <class U>
  bool operator!=(const Aligned64<U>&) const { return false; }
};
template <class T>
using AlignedVector = std::vector<T, Aligned64<T>>;

// Per-camera, per-packet-width ray table: camera-frame directions (x, y, 1) in packet (tile) order.
struct RayTable {
  int width = 0, height = 0, packet = 0;
  double hfov = 0;
  int num_packets = 0;
  AlignedVector<float> dx, dy, inv_len;  // num_packets * packet; padding lanes have dx = dy = 0
  AlignedVector<int32_t> pixel;          // row-major pixel index, -1 for padding lanes
  AlignedVector<int32_t> valid;          // -1 active, 0 padding (Embree's valid mask)
};

void tile_shape(int packet, int& tw, int& th) {
  switch (packet) {
    case 16: tw = 4; th = 4; break;
    case 8: tw = 4; th = 2; break;
    case 4: tw = 2; th = 2; break;
    default: tw = 1; th = 1; break;
  }
}

std::unique_ptr<RayTable> make_table(const CameraSpec& cam, int packet) {
  auto t = std::make_unique<RayTable>();
  t->width = cam.width;
  t->height = cam.height;
  t->packet = packet;
  t->hfov = cam.hfov_deg;
  int tw, th;
  tile_shape(packet, tw, th);
  int tiles_x = (cam.width + tw - 1) / tw, tiles_y = (cam.height + th - 1) / th;
  t->num_packets = tiles_x * tiles_y;
  size_t n = static_cast<size_t>(t->num_packets) * packet;
  t->dx.assign(n, 0.f);
  t->dy.assign(n, 0.f);
  t->inv_len.assign(n, 1.f);
  t->pixel.assign(n, -1);
  t->valid.assign(n, 0);
  size_t k = 0;
  for (int ty = 0; ty < tiles_y; ++ty)
    for (int tx = 0; tx < tiles_x; ++tx)
      for (int ly = 0; ly < th; ++ly)
        for (int lx = 0; lx < tw; ++lx, ++k) {
          int col = tx * tw + lx, row = ty * th + ly;
          if (col >= cam.width || row >= cam.height) continue;
          Vec3 d = camera_ray(cam, col, row);
          t->dx[k] = static_cast<float>(d.x);
          t->dy[k] = static_cast<float>(d.y);
          t->inv_len[k] = static_cast<float>(1.0 / d.norm());
          t->pixel[k] = row * cam.width + col;
          t->valid[k] = -1;
        }
  return t;
}

template <int P>
struct Packet;
template <>
struct Packet<4> {
  using T = RTCRayHit4;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, T* r) { rtcIntersect4(v, s, c, r); }
};
template <>
struct Packet<8> {
  using T = RTCRayHit8;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, T* r) { rtcIntersect8(v, s, c, r); }
};
template <>
struct Packet<16> {
  using T = RTCRayHit16;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, T* r) { rtcIntersect16(v, s, c, r); }
};

// World-space camera: origin and heading cosine/sine; world direction of camera ray (dx, dy, 1) is
// dx * right + dy * up + forward with right = (s, 0, c), forward = (c, 0, -s).
struct CamPose {
  float ox, oy, oz, c, s;
};

CamPose cam_pose(const CameraSpec& cam, const Vec3& position, double heading) {
  return {static_cast<float>(position.x), static_cast<float>(position.y + cam.sensor_height),
          static_cast<float>(position.z), static_cast<float>(std::cos(heading)), static_cast<float>(std::sin(heading))};
}

template <class RH>
inline void fill_packet(RH& rh, const CamPose& cp, const float* dx, const float* dy, int P) {
  for (int i = 0; i < P; ++i) {
    rh.ray.org_x[i] = cp.ox;
    rh.ray.org_y[i] = cp.oy;
    rh.ray.org_z[i] = cp.oz;
    rh.ray.dir_x[i] = dx[i] * cp.s + cp.c;
    rh.ray.dir_y[i] = dy[i];
    rh.ray.dir_z[i] = dx[i] * cp.c - cp.s;
    rh.ray.tnear[i] = 0.f;
    rh.ray.tfar[i] = kInf;
    rh.ray.time[i] = 0.f;
    rh.ray.mask[i] = 0xffffffffu;
    rh.ray.id[i] = 0;
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  }
}

template <class Img>
void ensure(Img& img, int w, int h, int c) {
  if (img.width != w || img.height != h || img.channels != c) {
    img.width = w;
    img.height = h;
    img.channels = c;
    img.data.assign(static_cast<size_t>(w) * h * c, {});
  }
}
template <class Img>
void drop(Img& img) {
  img.width = img.height = 0;
  img.data.clear();
}

void embree_error(void*, RTCError code, const char* str) {
  spdlog::error("embree error {}: {}", static_cast<int>(code), str ? str : "");
}

// An Embree device on num_threads() threads, its kernels capped at `max_isa` ("": the CPU's best), errors
// logged; a device Embree cannot create is an Error naming `src`.
RTCDevice new_device(const std::string& src, const std::string& max_isa) {
  std::string config = "threads=" + std::to_string(std::max(1, num_threads())) + ",verbose=0";
  if (!max_isa.empty()) config += ",max_isa=" + max_isa;
  RTCDevice device = rtcNewDevice(config.c_str());
  if (!device) fail(src, "", "embree", "cannot create an Embree device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  rtcSetDeviceErrorFunction(device, embree_error, nullptr);
  return device;
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define RVINAV_HAVE_AVX512_KERNEL 1
// GCC 12 reports its own _mm512_undefined_* placeholders inside the intrinsics headers as "maybe uninitialized".
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Shading of a 16-ray packet that hit one shading record (the common case inside a face): the same math
// as the scalar loop in render_packets, 16 lanes at a time. Compiled for AVX-512 only; called only when
// the CPU has it (checked once in the constructor).
__attribute__((target("avx512f"))) inline __m512i texel_coord16(const float* a, __m512 px, __m512 py, __m512 pz) {
  __m512 v = _mm512_mul_ps(_mm512_set1_ps(a[0]), px);
  v = _mm512_fmadd_ps(_mm512_set1_ps(a[1]), py, v);
  v = _mm512_fmadd_ps(_mm512_set1_ps(a[2]), pz, v);
  __m512i i = _mm512_cvtps_epi32(_mm512_roundscale_ps(v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
  return _mm512_and_si512(i, _mm512_set1_epi32(kTexSize - 1));
}

// Colours of the lanes of a 16-ray packet for one shading record: the same math as the scalar loop in
// render_packets, 16 lanes at a time.
__attribute__((target("avx512f"))) inline __m512i shade16(const TriShade& ts, const float* texture, __m512 z,
                                                           __m512 dx, __m512 dy, __m512 dz, __m512 inv_len,
                                                           const CamPose& cp) {
  const __m512 px = _mm512_fmadd_ps(z, dx, _mm512_set1_ps(cp.ox));
  const __m512 py = _mm512_fmadd_ps(z, dy, _mm512_set1_ps(cp.oy));
  const __m512 pz = _mm512_fmadd_ps(z, dz, _mm512_set1_ps(cp.oz));
  const __m512i u = texel_coord16(ts.a, px, py, pz), v = texel_coord16(ts.b, px, py, pz);
  static_assert(kTexSize == 64, "texel index uses a shift by 6");
  const __m512i texel = _mm512_add_epi32(_mm512_slli_epi32(v, 6), u);
  const __m512 tex = _mm512_i32gather_ps(texel, texture + ts.texture, 4);
  __m512 ndd = _mm512_mul_ps(_mm512_set1_ps(ts.n[0]), dx);
  ndd = _mm512_fmadd_ps(_mm512_set1_ps(ts.n[1]), dy, ndd);
  ndd = _mm512_fmadd_ps(_mm512_set1_ps(ts.n[2]), dz, ndd);
  const __m512 head = _mm512_mul_ps(_mm512_abs_ps(ndd), inv_len);
  const __mmask16 front = _mm512_cmp_ps_mask(ndd, _mm512_setzero_ps(), _CMP_LT_OQ);
  const __m512 sun = _mm512_mask_blend_ps(front, _mm512_set1_ps(ts.sun_back), _mm512_set1_ps(ts.sun_front));
  __m512 light = _mm512_fmadd_ps(_mm512_set1_ps(kHeadlight), head, _mm512_set1_ps(kAmbient));
  light = _mm512_fmadd_ps(_mm512_set1_ps(kSun), sun, light);
  light = _mm512_div_ps(light, _mm512_fmadd_ps(_mm512_set1_ps(kFalloff), z, _mm512_set1_ps(1.0f)));
  const __m512 root = _mm512_sqrt_ps(_mm512_mul_ps(light, tex));
  const __m512 lim = _mm512_set1_ps(255.f), half = _mm512_set1_ps(0.5f);
  const __m512i r = _mm512_cvttps_epi32(_mm512_min_ps(lim, _mm512_fmadd_ps(root, _mm512_set1_ps(ts.gain[0]), half)));
  const __m512i g = _mm512_cvttps_epi32(_mm512_min_ps(lim, _mm512_fmadd_ps(root, _mm512_set1_ps(ts.gain[1]), half)));
  const __m512i b = _mm512_cvttps_epi32(_mm512_min_ps(lim, _mm512_fmadd_ps(root, _mm512_set1_ps(ts.gain[2]), half)));
  return _mm512_or_si512(r, _mm512_or_si512(_mm512_slli_epi32(g, 8), _mm512_slli_epi32(b, 16)));
}

struct PacketTables {
  const TriShade* shades;
  const float* texture;
  const int32_t* category;   // shading record -> mpcat40
  const int32_t* instance;   // shading record -> instance id
  uint32_t sky;              // shading record of missing rays
};

struct PacketImages {
  uint8_t* rgb;
  float* depth;
  uint8_t* sem;
  int32_t* inst;
};

// A full 4 x 4 tile after rtcIntersect16: shading and image writes, all in AVX-512 registers. Lanes that
// share a shading record are shaded together (one pass per distinct record, usually one).
__attribute__((target("avx512f"))) void tile16_avx512(const RTCRayHit16& rh, const CamPose& cp, const PacketTables& tb,
                                                       const float* inv_len, const int32_t* pixel, float dmin,
                                                       float dmax, const PacketImages& im) {
  const __m512i geom = _mm512_load_si512(rh.hit.geomID);
  const __mmask16 hit = _mm512_cmpneq_epi32_mask(geom, _mm512_set1_epi32(static_cast<int>(RTC_INVALID_GEOMETRY_ID)));
  const __m512i shade = _mm512_mask_blend_epi32(hit, _mm512_set1_epi32(static_cast<int>(tb.sky)), geom);
  const __m512 z = _mm512_maskz_mov_ps(hit, _mm512_load_ps(rh.ray.tfar));  // unit forward component: z-depth
  size_t pix[4];
  for (int r = 0; r < 4; ++r) pix[r] = static_cast<size_t>(pixel[4 * r]);
  const __m512 dx = _mm512_load_ps(rh.ray.dir_x), dy = _mm512_load_ps(rh.ray.dir_y), dz = _mm512_load_ps(rh.ray.dir_z);
  const __m512 il = _mm512_load_ps(inv_len);
  alignas(64) uint32_t lanes[16];
  _mm512_store_si512(lanes, shade);
  __m512i col = _mm512_setzero_si512(), cat = _mm512_setzero_si512(), ids = _mm512_setzero_si512();
  __mmask16 todo = 0xffff;
  while (todo) {
    const uint32_t s = lanes[__builtin_ctz(todo)];
    const __mmask16 m = _mm512_mask_cmpeq_epi32_mask(todo, shade, _mm512_set1_epi32(static_cast<int>(s)));
    if (im.rgb) col = _mm512_mask_mov_epi32(col, m, shade16(tb.shades[s], tb.texture, z, dx, dy, dz, il, cp));
    cat = _mm512_mask_mov_epi32(cat, m, _mm512_set1_epi32(tb.category[s]));
    ids = _mm512_mask_mov_epi32(ids, m, _mm512_set1_epi32(tb.instance[s]));
    todo = static_cast<__mmask16>(todo & ~m);
  }
  if (im.rgb) {
    // Each 128-bit lane holds one tile row of 4 packed colours: squeeze 4 x 4 bytes to 4 x 3.
    const __m128i squeeze = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    const __m128i r0 = _mm_shuffle_epi8(_mm512_extracti32x4_epi32(col, 0), squeeze);
    const __m128i r1 = _mm_shuffle_epi8(_mm512_extracti32x4_epi32(col, 1), squeeze);
    const __m128i r2 = _mm_shuffle_epi8(_mm512_extracti32x4_epi32(col, 2), squeeze);
    const __m128i r3 = _mm_shuffle_epi8(_mm512_extracti32x4_epi32(col, 3), squeeze);
    auto put = [&](uint8_t* dst, __m128i row) __attribute__((target("avx512f"))) {
      _mm_storel_epi64(reinterpret_cast<__m128i*>(dst), row);
      const uint32_t hi = static_cast<uint32_t>(_mm_extract_epi32(row, 2));
      std::memcpy(dst + 8, &hi, 4);
    };
    put(im.rgb + 3 * pix[0], r0);
    put(im.rgb + 3 * pix[1], r1);
    put(im.rgb + 3 * pix[2], r2);
    put(im.rgb + 3 * pix[3], r3);
  }
  if (im.depth) {
    const __m512 clipped = _mm512_min_ps(_mm512_set1_ps(dmax), _mm512_max_ps(_mm512_set1_ps(dmin), z));
    const __m512 d = _mm512_mask_blend_ps(hit, _mm512_set1_ps(dmax), clipped);
    _mm_storeu_ps(im.depth + pix[0], _mm512_extractf32x4_ps(d, 0));
    _mm_storeu_ps(im.depth + pix[1], _mm512_extractf32x4_ps(d, 1));
    _mm_storeu_ps(im.depth + pix[2], _mm512_extractf32x4_ps(d, 2));
    _mm_storeu_ps(im.depth + pix[3], _mm512_extractf32x4_ps(d, 3));
  }
  if (im.sem) {
    const __m128i bytes = _mm512_cvtepi32_epi8(cat);
    const uint32_t w0 = static_cast<uint32_t>(_mm_extract_epi32(bytes, 0)), w1 = static_cast<uint32_t>(_mm_extract_epi32(bytes, 1));
    const uint32_t w2 = static_cast<uint32_t>(_mm_extract_epi32(bytes, 2)), w3 = static_cast<uint32_t>(_mm_extract_epi32(bytes, 3));
    std::memcpy(im.sem + pix[0], &w0, 4);
    std::memcpy(im.sem + pix[1], &w1, 4);
    std::memcpy(im.sem + pix[2], &w2, 4);
    std::memcpy(im.sem + pix[3], &w3, 4);
  }
  if (im.inst) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(im.inst + pix[0]), _mm512_extracti32x4_epi32(ids, 0));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(im.inst + pix[1]), _mm512_extracti32x4_epi32(ids, 1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(im.inst + pix[2]), _mm512_extracti32x4_epi32(ids, 2));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(im.inst + pix[3]), _mm512_extracti32x4_epi32(ids, 3));
  }
}
#pragma GCC diagnostic pop
#else
struct PacketTables {};
struct PacketImages {};
#endif

}  // namespace

struct Renderer::Impl {
  const Scene& scene;
  RTCDevice device = nullptr;
  RTCScene rtc_scene = nullptr;
  RTCScene semantic_scene = nullptr;  // Scene::semantic_mesh when the scan has one
  // Shading records deduplicated over triangles that share a surface and a plane (the two triangles of
  // a quad), so that a packet inside one face is "uniform" and takes the SIMD path.
  std::vector<TriShade> shades;
  std::vector<int32_t> shade_category, shade_instance;  // per shading record
  uint32_t sky_shade = 0;           // the last record: what missing rays see
  // One Embree geometry per shading record, so that geomID is the record; primID indexes its triangles.
  std::vector<std::vector<uint32_t>> shade_triangles;
  std::vector<float> textures;      // kTexSize^2 per Pattern value
  detail::SampledTables sampled;    // Shading::kSampled surfaces (imported meshes)
  std::vector<uint8_t> is_sampled;  // per shading record: 1 when kSampled (gates the AVX-512 tile path)
  std::array<float, 3> sun_dir{};   // unit
  bool avx512 = false;
  int native_packet = 8;
  mutable std::mutex table_mu;
  mutable std::vector<std::unique_ptr<RayTable>> tables;

  // The triangles as one Embree geometry per shading record (geomID = record, primID = its triangle).
  RTCScene build_scene(RTCDevice device_) const {
    RTCScene rs = rtcNewScene(device_);
    rtcSetSceneFlags(rs, RTC_SCENE_FLAG_NONE);
    rtcSetSceneBuildQuality(rs, RTC_BUILD_QUALITY_HIGH);
    if (scene.num_triangles() > 0) {
      // One shared vertex buffer (Embree reads 16 bytes past the last vertex: padded by one float).
      RTCBuffer vbuf = rtcNewBuffer(device_, (3 * scene.vertices.size() + 1) * sizeof(float));
      auto* vb = static_cast<float*>(rtcGetBufferData(vbuf));
      for (size_t i = 0; i < scene.vertices.size(); ++i) {
        vb[3 * i] = static_cast<float>(scene.vertices[i].x);
        vb[3 * i + 1] = static_cast<float>(scene.vertices[i].y);
        vb[3 * i + 2] = static_cast<float>(scene.vertices[i].z);
      }
      vb[3 * scene.vertices.size()] = 0.f;
      for (size_t sh = 0; sh < shade_triangles.size(); ++sh) {
        const auto& tris = shade_triangles[sh];
        RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
        rtcSetGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vbuf, 0, 3 * sizeof(float),
                             scene.vertices.size());
        auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                  3 * sizeof(uint32_t), tris.size()));
        for (size_t k = 0; k < tris.size(); ++k)
          for (int c = 0; c < 3; ++c) ib[3 * k + c] = scene.indices[3 * static_cast<size_t>(tris[k]) + c];
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(rs, geom, static_cast<unsigned>(sh));
        rtcReleaseGeometry(geom);
      }
      rtcReleaseBuffer(vbuf);
    }
    rtcCommitScene(rs);
    return rs;
  }

  // cast_ray's own device and scene, built on first use with Embree's AVX2 kernels whatever the CPU: its
  // AVX-512 kernels return hits that differ in their last bits, and the episode generator's landmark
  // visibility sits on some of those edges — the default train split came out different on AVX-512
  // machines (docs/DECISIONS.md "Ray queries on Embree's AVX2 kernels"). Pixels keep the fastest kernels.
  mutable std::once_flag query_once;
  mutable RTCDevice query_device = nullptr;
  mutable RTCScene query_scene = nullptr;
  RTCScene queries() const {
    std::call_once(query_once, [this] {
      query_device = new_device(src, "avx2");
      query_scene = build_scene(query_device);
    });
    return query_scene;
  }

  // How errors name the scene.
  std::string src;

  explicit Impl(const Scene& s) : scene(s), src(s.id.empty() ? std::string("scene") : "scene " + s.id) {}
  ~Impl() {
    if (query_scene) rtcReleaseScene(query_scene);
    if (query_device) rtcReleaseDevice(query_device);
    if (rtc_scene) rtcReleaseScene(rtc_scene);
    if (semantic_scene) rtcReleaseScene(semantic_scene);
    if (device) rtcReleaseDevice(device);
  }

  const RayTable& table(const CameraSpec& cam, int packet) const {
    std::lock_guard<std::mutex> lock(table_mu);
    for (const auto& t : tables)
      if (t->width == cam.width && t->height == cam.height && t->packet == packet && t->hfov == cam.hfov_deg)
        return *t;
    tables.push_back(make_table(cam, packet));
    return *tables.back();
  }

  template <class RH>
  bool any_sampled(const RH& rh, int P) const {
    for (int i = 0; i < P; ++i)
      if (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID && is_sampled[rh.hit.geomID[i]]) return true;
    return false;
  }
  // Packed colour of a kSampled hit: the procedural path's lighting with the hit triangle's normal, times the
  // sampled base colour (texture, vertex colour).
  uint32_t shade_sampled(const TriShade& ts, uint32_t geom, uint32_t prim, float bu, float bv, float z, float dx, float dy,
                         float dz, float inv_len, float pixel_angle) const {
    const uint32_t tri = shade_triangles[geom][prim];
    const float* n = &sampled.normal[3 * static_cast<size_t>(tri)];
    const float ndd = n[0] * dx + n[1] * dy + n[2] * dz;
    const float head = std::fabs(ndd) * inv_len;
    const float ns = n[0] * sun_dir[0] + n[1] * sun_dir[1] + n[2] * sun_dir[2];
    const float sun = ndd < 0.f ? std::max(0.f, ns) : std::max(0.f, -ns);
    const float light = (kAmbient + kHeadlight * head + kSun * sun) / (1.0f + kFalloff * z);
    // Footprint of the pixel on the surface: distance x pixel angle, stretched by the grazing angle (the
    // geometric mean of the two axes, for an isotropic mip level).
    const float dist = z / inv_len;
    const float footprint = dist * pixel_angle / std::sqrt(std::max(head, 1.0f / 64.0f));
    float rgb[3];
    detail::sampled_colour(sampled, ts.sampled, tri, bu, bv, footprint, rgb);
    uint32_t c = 0;
    for (int ch = 0; ch < 3; ++ch)
      c |= static_cast<uint32_t>(std::min(255.f, 255.f * std::sqrt(light * rgb[ch]) + 0.5f)) << (8 * ch);
    return c;
  }

  template <int P>
  void render_packets(const RayTable& t, const CamPose& cp, const CameraSpec& cam, const RenderFlags& f,
                      Frame& out) const;
  template <int P>
  size_t trace_packets(const RayTable& t, const CamPose& cp) const;
  size_t trace_single(const RayTable& t, const CamPose& cp) const;
};

template <int P>
void Renderer::Impl::render_packets(const RayTable& t, const CamPose& cp, const CameraSpec& cam,
                                    const RenderFlags& f, Frame& out) const {
  using RH = typename Packet<P>::T;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const float dmin = static_cast<float>(cam.min_depth), dmax = static_cast<float>(cam.max_depth);
  // Width of one pixel at unit distance on the optical axis (radians, small-angle): the texture footprint.
  const float pixel_angle = static_cast<float>(2.0 * std::tan(cam.hfov_deg * kPi / 360.0) / cam.width);
  uint8_t* rgb = f.rgb ? out.rgb.data.data() : nullptr;
  float* depth = f.depth ? out.depth.data.data() : nullptr;
  uint8_t* sem = f.semantic ? out.semantic.data.data() : nullptr;
  int32_t* inst = f.instance ? out.instance.data.data() : nullptr;
  const TriShade* tri_table = shades.data();
  const uint32_t sky_tri = sky_shade;
  const float* texture = textures.data();
  const int32_t* cat_of = shade_category.data();
  const int32_t* inst_of = shade_instance.data();
#ifdef RVINAV_HAVE_AVX512_KERNEL
  const PacketTables tables{tri_table, texture, cat_of, inst_of, sky_tri};
  const PacketImages images{rgb, depth, sem, inst};
#endif
  RH rh;
  // Per-packet results are staged in local arrays and written out at the end: byte stores into the
  // images may alias anything, so interleaving them with the shading math would force reloads.
  alignas(64) uint32_t col[P];
  alignas(64) float dep[P];
  alignas(64) uint32_t tri[P];
  for (int p = 0; p < t.num_packets; ++p) {
    const size_t base = static_cast<size_t>(p) * P;
    fill_packet(rh, cp, &t.dx[base], &t.dy[base], P);
    Packet<P>::intersect(&t.valid[base], rtc_scene, &ctx, &rh);
#ifdef RVINAV_HAVE_AVX512_KERNEL
    if constexpr (P == 16) {
      if (avx512 && t.pixel[base + P - 1] >= 0 && !(sampled.any() && any_sampled(rh, P))) {
        tile16_avx512(rh, cp, tables, &t.inv_len[base], &t.pixel[base], dmin, dmax, images);
        continue;
      }
    }
#endif
    for (int i = 0; i < P; ++i) {
      const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
      tri[i] = hit ? rh.hit.geomID[i] : sky_tri;
      dep[i] = hit ? rh.ray.tfar[i] : 0.f;  // unit forward component: tfar is the z-depth
    }
    if (rgb) {
      for (int i = 0; i < P; ++i) {
        const TriShade& ts = tri_table[tri[i]];
        const float z = dep[i];
        const float dxw = rh.ray.dir_x[i], dyw = rh.ray.dir_y[i], dzw = rh.ray.dir_z[i];
        if (ts.sampled >= 0) {
          col[i] = shade_sampled(ts, rh.hit.geomID[i], rh.hit.primID[i], rh.hit.u[i], rh.hit.v[i], z, dxw, dyw, dzw,
                                 t.inv_len[base + i], pixel_angle);
          continue;
        }
        const float px = cp.ox + z * dxw, py = cp.oy + z * dyw, pz = cp.oz + z * dzw;
        const int u = fast_floor(ts.a[0] * px + ts.a[1] * py + ts.a[2] * pz) & (kTexSize - 1);
        const int v = fast_floor(ts.b[0] * px + ts.b[1] * py + ts.b[2] * pz) & (kTexSize - 1);
        const float ndd = ts.n[0] * dxw + ts.n[1] * dyw + ts.n[2] * dzw;
        const float head = std::fabs(ndd) * t.inv_len[base + i];
        const float sun = ndd < 0.f ? ts.sun_front : ts.sun_back;
        const float light = (kAmbient + kHeadlight * head + kSun * sun) / (1.0f + kFalloff * z);
        const float root = std::sqrt(light * texture[ts.texture + v * kTexSize + u]);
        uint32_t c = 0;
        for (int ch = 0; ch < 3; ++ch)
          c |= static_cast<uint32_t>(std::min(255.f, root * ts.gain[ch] + 0.5f)) << (8 * ch);
        col[i] = c;
      }
    }
    if ((P == 16 || P == 8) && t.pixel[base + P - 1] >= 0) {
      // Full tile: each tile row is a run of 4 contiguous pixels in every image, written as packed words
      // built in registers (staging them through memory would stall store-to-load forwarding).
      for (int r = 0; r < P / 4; ++r) {
        const size_t pix = static_cast<size_t>(t.pixel[base + r * 4]);
        const int i = r * 4;
        if (depth)
          for (int k = 0; k < 4; ++k)
            depth[pix + k] = tri[i + k] == sky_tri ? dmax : std::min(dmax, std::max(dmin, dep[i + k]));
        if (sem) {
          const uint32_t word = static_cast<uint32_t>(cat_of[tri[i]]) | static_cast<uint32_t>(cat_of[tri[i + 1]]) << 8 |
                                static_cast<uint32_t>(cat_of[tri[i + 2]]) << 16 | static_cast<uint32_t>(cat_of[tri[i + 3]]) << 24;
          std::memcpy(sem + pix, &word, 4);
        }
        if (inst)
          for (int k = 0; k < 4; ++k) inst[pix + k] = inst_of[tri[i + k]];
        if (rgb) {
          const uint64_t c0 = col[i], c1 = col[i + 1], c2 = col[i + 2], c3 = col[i + 3];
          const uint64_t lo = c0 | c1 << 24 | c2 << 48;
          const uint32_t hi = static_cast<uint32_t>(c2 >> 16) | static_cast<uint32_t>(c3 << 8);
          std::memcpy(rgb + 3 * pix, &lo, 8);
          std::memcpy(rgb + 3 * pix + 8, &hi, 4);
        }
      }
      continue;
    }
    for (int i = 0; i < P; ++i) {
      const int pix = t.pixel[base + i];
      if (pix < 0) continue;
      if (depth) depth[pix] = tri[i] == sky_tri ? dmax : std::min(dmax, std::max(dmin, dep[i]));
      if (sem) sem[pix] = static_cast<uint8_t>(cat_of[tri[i]]);
      if (inst) inst[pix] = inst_of[tri[i]];
      if (rgb) {
        rgb[3 * pix] = static_cast<uint8_t>(col[i]);
        rgb[3 * pix + 1] = static_cast<uint8_t>(col[i] >> 8);
        rgb[3 * pix + 2] = static_cast<uint8_t>(col[i] >> 16);
      }
    }
  }
  if (semantic_scene && (sem || inst)) {
    // A scan's labels live on its own semantic mesh: the same rays, a second BVH, overwriting the
    // render mesh's (void) labels.
    const SemanticMesh& sm = scene.semantic_mesh;
    for (int p = 0; p < t.num_packets; ++p) {
      const size_t base = static_cast<size_t>(p) * P;
      fill_packet(rh, cp, &t.dx[base], &t.dy[base], P);
      Packet<P>::intersect(&t.valid[base], semantic_scene, &ctx, &rh);
      for (int i = 0; i < P; ++i) {
        const int pix = t.pixel[base + i];
        if (pix < 0) continue;
        const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        if (sem) sem[pix] = hit ? static_cast<uint8_t>(sm.category[rh.hit.primID[i]]) : 0;
        if (inst) inst[pix] = hit ? sm.instance[rh.hit.primID[i]] : -1;
      }
    }
  }
}

template <int P>
size_t Renderer::Impl::trace_packets(const RayTable& t, const CamPose& cp) const {
  using RH = typename Packet<P>::T;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RH rh;
  size_t rays = 0;
  for (int p = 0; p < t.num_packets; ++p) {
    const size_t base = static_cast<size_t>(p) * P;
    fill_packet(rh, cp, &t.dx[base], &t.dy[base], P);
    Packet<P>::intersect(&t.valid[base], rtc_scene, &ctx, &rh);
    for (int i = 0; i < P; ++i) rays += t.valid[base + i] != 0;
  }
  return rays;
}

size_t Renderer::Impl::trace_single(const RayTable& t, const CamPose& cp) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCRayHit rh;
  size_t rays = 0;
  for (size_t k = 0; k < t.pixel.size(); ++k) {
    if (t.pixel[k] < 0) continue;
    rh.ray.org_x = cp.ox;
    rh.ray.org_y = cp.oy;
    rh.ray.org_z = cp.oz;
    rh.ray.dir_x = t.dx[k] * cp.s + cp.c;
    rh.ray.dir_y = t.dy[k];
    rh.ray.dir_z = t.dx[k] * cp.c - cp.s;
    rh.ray.tnear = 0.f;
    rh.ray.tfar = kInf;
    rh.ray.time = 0.f;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(rtc_scene, &ctx, &rh);
    ++rays;
  }
  return rays;
}

Renderer::Renderer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {
  Impl& m = *impl_;
  const std::string& src = m.src;
  const size_t ntri = scene.num_triangles();
  if (scene.indices.size() % 3 != 0) fail(src, "", "indices", "size is not a multiple of 3");
  if (scene.triangle_surface.size() != ntri) fail(src, "", "triangle_surface", "size differs from the triangle count");
  for (size_t i = 0; i < scene.indices.size(); ++i)
    if (scene.indices[i] >= scene.vertices.size())
      fail(src, "triangle " + std::to_string(i / 3), "indices", "vertex index out of range");

  m.textures = pattern_textures();
  detail::build_sampled_tables(scene, m.sampled);
  const Vec3 sun_dir = kSunDirection.normalized();
  m.sun_dir = {static_cast<float>(sun_dir.x), static_cast<float>(sun_dir.y), static_cast<float>(sun_dir.z)};
  std::map<std::array<int64_t, 4>, uint32_t> shade_ids;  // (surface, normal in 1e-5 steps) -> shade
  for (size_t t = 0; t < ntri; ++t) {
    uint32_t si = scene.triangle_surface[t];
    if (si >= scene.surfaces.size()) fail(src, "triangle " + std::to_string(t), "triangle_surface", "surface index out of range");
    const Surface& surf = scene.surfaces[si];
    Material mat;
    if (!scene.materials.empty()) {
      if (surf.material < 0 || static_cast<size_t>(surf.material) >= scene.materials.size())
        fail(src, "surface " + surf.name, "material", "index out of range");
      mat = scene.materials[surf.material];
    }
    const int pattern = static_cast<int>(mat.pattern);
    if (pattern < 0 || pattern >= kNumPatterns) fail(src, "material " + mat.name, "pattern", "unknown pattern");
    if (surf.category < 0 || surf.category >= 256) fail(src, "surface " + surf.name, "category", "out of range");
    const Vec3& a = scene.vertices[scene.indices[3 * t]];
    const Vec3& b = scene.vertices[scene.indices[3 * t + 1]];
    const Vec3& c = scene.vertices[scene.indices[3 * t + 2]];
    Vec3 n = (b - a).cross(c - a).normalized();
    if (n.norm() == 0) n = {0, 1, 0};
    const bool sampled = mat.shading == Shading::kSampled;
    if (sampled)
      for (int k = 0; k < 3; ++k) m.sampled.normal[3 * t + k] = static_cast<float>(k == 0 ? n.x : k == 1 ? n.y : n.z);
    // A sampled surface is one record (its normal is read per hit): a scan has a plane per triangle.
    std::array<int64_t, 4> key{si, sampled ? INT64_MIN : std::llround(n.x * 1e5), sampled ? 0 : std::llround(n.y * 1e5),
                               sampled ? 0 : std::llround(n.z * 1e5)};
    auto found = shade_ids.find(key);
    if (found != shade_ids.end()) {
      m.shade_triangles[found->second].push_back(static_cast<uint32_t>(t));
      if (sampled) detail::set_triangle_density(m.sampled, t, m.shades[found->second].sampled);
      continue;
    }
    shade_ids.emplace(key, static_cast<uint32_t>(m.shades.size()));
    m.shade_triangles.push_back({static_cast<uint32_t>(t)});
    m.shades.emplace_back();
    TriShade& ts = m.shades.back();
    ts.sampled = sampled ? detail::add_sampled_record(m.sampled, mat, src) : -1;
    m.is_sampled.push_back(sampled ? 1 : 0);
    if (sampled) detail::set_triangle_density(m.sampled, t, ts.sampled);
    ts.n[0] = static_cast<float>(n.x);
    ts.n[1] = static_cast<float>(n.y);
    ts.n[2] = static_cast<float>(n.z);
    double ns = n.dot(sun_dir);
    ts.sun_front = static_cast<float>(std::max(0.0, ns));
    ts.sun_back = static_cast<float>(std::max(0.0, -ns));
    m.shade_category.push_back(surf.category);
    m.shade_instance.push_back(surf.instance_id);
    ts.texture = pattern * kTexSize * kTexSize;
    std::array<float, 3> albedo = scene.materials.empty() ? std::array<float, 3>{0.7f, 0.7f, 0.7f} : mat.albedo;
    for (int k = 0; k < 3; ++k) ts.gain[k] = static_cast<float>(255.0 * std::sqrt(std::clamp(albedo[k], 0.f, 1.f)));
    // Pattern plane, in texels.
    double inv = kTexSize / std::max(1e-3, static_cast<double>(mat.pattern_scale));
    Vec3 ua, va;
    pattern_plane_axes(n, ua, va);
    ts.a[0] = static_cast<float>(ua.x * inv);
    ts.a[1] = static_cast<float>(ua.y * inv);
    ts.a[2] = static_cast<float>(ua.z * inv);
    ts.b[0] = static_cast<float>(va.x * inv);
    ts.b[1] = static_cast<float>(va.y * inv);
    ts.b[2] = static_cast<float>(va.z * inv);
  }
  // The sky entry: no normal, plain texture, the constant sky colour table, void / no instance.
  m.sky_shade = static_cast<uint32_t>(m.shades.size());
  m.shades.emplace_back();
  TriShade& sky_ts = m.shades.back();
  sky_ts.sampled = -1;
  m.is_sampled.push_back(0);
  // Missing rays shade with zero normal and depth: intensity kAmbient, plain texture (factor 1).
  sky_ts.texture = static_cast<int>(Pattern::kPlain) * kTexSize * kTexSize;
  const float sky[3] = {kSkyR, kSkyG, kSkyB};
  for (int k = 0; k < 3; ++k) sky_ts.gain[k] = static_cast<float>(255.0 * std::sqrt(sky[k] / kAmbient));
  m.shade_category.push_back(0);
  m.shade_instance.push_back(-1);

  // A run that must match another kind of CPU's pixels pins their kernels too (DECISIONS.md, render).
  std::string pixel_isa;
  if (const char* isa = std::getenv("RVINAV_EMBREE_MAX_ISA"); isa && *isa) {
    pixel_isa = isa;
    if (pixel_isa.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789.") != std::string::npos)
      fail("RVINAV_EMBREE_MAX_ISA", "", "", "'" + pixel_isa + "' is not an Embree ISA name (sse2, sse4.2, avx, avx2, avx512)");
  }
  m.device = new_device(src, pixel_isa);
  if (rtcGetDeviceProperty(m.device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) m.native_packet = 16;
  else if (rtcGetDeviceProperty(m.device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) m.native_packet = 8;
  else m.native_packet = 4;
#ifdef RVINAV_HAVE_AVX512_KERNEL
  m.avx512 = __builtin_cpu_supports("avx512f");
#endif
  if (const char* e = std::getenv("RVINAV_RENDER_NO_SIMD"); e && *e && std::string(e) != "0") m.avx512 = false;

  m.rtc_scene = m.build_scene(m.device);
  const SemanticMesh& sm = scene.semantic_mesh;
  if (!sm.indices.empty()) {
    if (sm.indices.size() % 3 != 0 || sm.category.size() != sm.num_triangles() || sm.instance.size() != sm.num_triangles())
      fail(src, "semantic mesh", "category", "per-triangle labels do not match the triangles");
    for (size_t i = 0; i < sm.indices.size(); ++i)
      if (sm.indices[i] >= sm.vertices.size()) fail(src, "semantic mesh triangle " + std::to_string(i / 3), "indices", "vertex index out of range");
    for (int32_t c : sm.category)
      if (c < 0 || c >= 256) fail(src, "semantic mesh", "category", "out of range");
    m.semantic_scene = rtcNewScene(m.device);
    rtcSetSceneBuildQuality(m.semantic_scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Padded by one float: Embree reads 16 bytes past the last vertex.
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                           sm.vertices.size() + 1));
    for (size_t i = 0; i < sm.vertices.size(); ++i) {
      vb[3 * i] = static_cast<float>(sm.vertices[i].x);
      vb[3 * i + 1] = static_cast<float>(sm.vertices[i].y);
      vb[3 * i + 2] = static_cast<float>(sm.vertices[i].z);
    }
    auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(uint32_t), sm.num_triangles()));
    std::copy(sm.indices.begin(), sm.indices.end(), ib);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(m.semantic_scene, geom, 0);
    rtcReleaseGeometry(geom);
    rtcCommitScene(m.semantic_scene);
  }
  RTCError err = rtcGetDeviceError(m.device);
  if (err != RTC_ERROR_NONE) fail(src, "", "embree", "BVH build failed (error " + std::to_string(err) + ")");
}

Renderer::~Renderer() = default;

const Scene& Renderer::scene() const { return impl_->scene; }

void Renderer::render(const Vec3& position, double heading, const CameraSpec& cam, const RenderFlags& flags,
                      Frame& out) const {
  const int w = cam.width, h = cam.height;
  if (flags.rgb) ensure(out.rgb, w, h, 3); else drop(out.rgb);
  if (flags.depth) ensure(out.depth, w, h, 1); else drop(out.depth);
  if (flags.semantic) ensure(out.semantic, w, h, 1); else drop(out.semantic);
  if (flags.instance) ensure(out.instance, w, h, 1); else drop(out.instance);
  const CamPose cp = cam_pose(cam, position, heading);
  const int P = impl_->native_packet;
  const RayTable& t = impl_->table(cam, P);
  if (P == 16) impl_->render_packets<16>(t, cp, cam, flags, out);
  else if (P == 8) impl_->render_packets<8>(t, cp, cam, flags, out);
  else impl_->render_packets<4>(t, cp, cam, flags, out);
}

Panorama Renderer::render_panorama(const Vec3& position, double heading, const CameraSpec& cam, int K,
                                   const RenderFlags& flags, int threads) const {
  Panorama p;
  render_panorama(position, heading, cam, K, flags, p, threads);
  return p;
}

void Renderer::render_panorama(const Vec3& position, double heading, const CameraSpec& cam, int K,
                               const RenderFlags& flags, Panorama& out, int threads) const {
  if (K < 1) fail("", "", "views", "panorama needs at least 1 view, got " + std::to_string(K));
  out.views.resize(static_cast<size_t>(K));
  out.view_headings.resize(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) out.view_headings[k] = wrap_angle(heading + k * 2.0 * kPi / K);
  // Build the ray table before the workers start so they only ever read it.
  impl_->table(cam, impl_->native_packet);
  parallel_chunks(
      static_cast<size_t>(K),
      [&](size_t b, size_t e, int) {
        for (size_t k = b; k < e; ++k) render(position, out.view_headings[k], cam, flags, out.views[k]);
      },
      threads);
}

size_t Renderer::trace_only(const Vec3& position, double heading, const CameraSpec& cam, int packet_width) const {
  const CamPose cp = cam_pose(cam, position, heading);
  switch (packet_width) {
    case 1: return impl_->trace_single(impl_->table(cam, 1), cp);
    case 4: return impl_->trace_packets<4>(impl_->table(cam, 4), cp);
    case 8: return impl_->trace_packets<8>(impl_->table(cam, 8), cp);
    case 16: return impl_->trace_packets<16>(impl_->table(cam, 16), cp);
    default: fail("", "", "packet_width", "must be 1, 4, 8 or 16, got " + std::to_string(packet_width));
  }
}

Renderer::Hit Renderer::cast_ray(const Vec3& origin, const Vec3& dir, double t_max) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x);
  rh.ray.org_y = static_cast<float>(origin.y);
  rh.ray.org_z = static_cast<float>(origin.z);
  rh.ray.dir_x = static_cast<float>(dir.x);
  rh.ray.dir_y = static_cast<float>(dir.y);
  rh.ray.dir_z = static_cast<float>(dir.z);
  rh.ray.tnear = 0.f;
  rh.ray.tfar = static_cast<float>(std::min(t_max, 1e30));
  rh.ray.time = 0.f;
  rh.ray.mask = 0xffffffffu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->queries(), &ctx, &rh);
  Hit hit;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.t = rh.ray.tfar;
    hit.triangle = static_cast<int>(impl_->shade_triangles[rh.hit.geomID][rh.hit.primID]);
  }
  return hit;
}

}  // namespace rvinav
