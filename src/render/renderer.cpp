#include "render/renderer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <new>

#include "core/error.h"
#include "core/log.h"
#include "core/threads.h"

namespace rvinav {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Shading constants: ambient + headlight (view-aligned Lambert) + one fixed "sun" direction, mild distance
// falloff. The sun makes differently oriented walls differ in brightness so corners read in RGB.
constexpr float kAmbient = 0.32f, kHeadlight = 0.50f, kSun = 0.38f, kFalloff = 0.045f;
constexpr float kSkyR = 0.55f, kSkyG = 0.62f, kSkyB = 0.72f;  // colour where a ray leaves the scene

// Flattened per-triangle shading record, read once per pixel (one cache line).
struct alignas(64) TriShade {
  float a[4];           // pattern coordinate u = a . p + a[3], in pattern periods
  float b[4];           // v = b . p + b[3]
  float n[3];           // unit geometric normal
  float sun_front, sun_back;  // directional term for the two sides
  float albedo[3];
  int32_t instance;
  uint8_t category;
  uint8_t pattern;
};

inline int fast_floor(float x) {
  int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

inline uint32_t hash2(int a, int b) {
  uint32_t h = static_cast<uint32_t>(a) * 0x8da6b343u ^ static_cast<uint32_t>(b) * 0xd8163841u;
  h ^= h >> 13;
  h *= 0x85ebca6bu;
  h ^= h >> 16;
  return h;
}
inline float rand01(uint32_t h) { return static_cast<float>(h & 0xffffu) * (1.0f / 65535.0f); }
inline float tri_wave(float x) { return std::fabs(2.0f * (x - static_cast<float>(fast_floor(x))) - 1.0f); }

// Multiplicative texture factor of a material pattern at pattern coordinates (u, v) (periods).
inline float pattern_factor(uint8_t pattern, float u, float v) {
  switch (static_cast<Pattern>(pattern)) {
    case Pattern::kWoodPlanks: {
      // Planks a quarter period wide along v, one period long along u, staggered per row.
      float rowf = v * 4.0f;
      int row = fast_floor(rowf);
      float fr = rowf - static_cast<float>(row);
      float uu = u + rand01(hash2(row, 17));
      int seg = fast_floor(uu);
      float fu = uu - static_cast<float>(seg);
      uint32_t id = hash2(row, seg);
      if (fr < 0.06f || fu < 0.012f) return 0.55f;
      return (0.80f + 0.32f * rand01(id)) * (0.92f + 0.08f * tri_wave(fr * 3.0f + rand01(id >> 7)));
    }
    case Pattern::kTiles: {
      int iu = fast_floor(u), iv = fast_floor(v);
      float fu = u - static_cast<float>(iu), fv = v - static_cast<float>(iv);
      if (fu < 0.05f || fv < 0.05f) return 0.62f;
      return 0.94f + 0.12f * rand01(hash2(iu, iv));
    }
    case Pattern::kCarpet: {
      float fine = rand01(hash2(fast_floor(u * 25.0f), fast_floor(v * 25.0f)));
      float coarse = rand01(hash2(fast_floor(u * 2.0f) + 7919, fast_floor(v * 2.0f)));
      return (0.84f + 0.28f * fine) * (0.93f + 0.1f * coarse);
    }
    case Pattern::kStripes:
      return (u - static_cast<float>(fast_floor(u))) < 0.5f ? 1.05f : 0.68f;
    case Pattern::kFabric: {
      int iu = fast_floor(u * 40.0f), iv = fast_floor(v * 40.0f);
      float weave = ((iu + iv) & 1) ? 0.9f : 1.02f;
      return weave * (0.94f + 0.1f * rand01(hash2(fast_floor(u * 4.0f), fast_floor(v * 4.0f))));
    }
    case Pattern::kPlain:
    default:
      return 1.0f;
  }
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

}  // namespace

struct Renderer::Impl {
  const Scene& scene;
  RTCDevice device = nullptr;
  RTCScene rtc_scene = nullptr;
  std::vector<TriShade> tris;
  int native_packet = 8;
  uint8_t gamma_lut[1025];
  mutable std::mutex table_mu;
  mutable std::vector<std::unique_ptr<RayTable>> tables;

  explicit Impl(const Scene& s) : scene(s) {}
  ~Impl() {
    if (rtc_scene) rtcReleaseScene(rtc_scene);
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
  uint8_t* rgb = f.rgb ? out.rgb.data.data() : nullptr;
  float* depth = f.depth ? out.depth.data.data() : nullptr;
  uint8_t* sem = f.semantic ? out.semantic.data.data() : nullptr;
  int32_t* inst = f.instance ? out.instance.data.data() : nullptr;
  const TriShade* tri_table = tris.data();
  const uint8_t sky[3] = {gamma_lut[static_cast<int>(kSkyR * 1024)], gamma_lut[static_cast<int>(kSkyG * 1024)],
                          gamma_lut[static_cast<int>(kSkyB * 1024)]};
  RH rh;
  for (int p = 0; p < t.num_packets; ++p) {
    const size_t base = static_cast<size_t>(p) * P;
    fill_packet(rh, cp, &t.dx[base], &t.dy[base], P);
    Packet<P>::intersect(&t.valid[base], rtc_scene, &ctx, &rh);
    for (int i = 0; i < P; ++i) {
      const int pix = t.pixel[base + i];
      if (pix < 0) continue;
      if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
        if (depth) depth[pix] = dmax;
        if (sem) sem[pix] = 0;
        if (inst) inst[pix] = -1;
        if (rgb) {
          rgb[3 * pix] = sky[0];
          rgb[3 * pix + 1] = sky[1];
          rgb[3 * pix + 2] = sky[2];
        }
        continue;
      }
      const TriShade& ts = tri_table[rh.hit.primID[i]];
      const float z = rh.ray.tfar[i];  // direction has unit forward component: tfar is z-depth
      if (depth) depth[pix] = std::min(dmax, std::max(dmin, z));
      if (sem) sem[pix] = ts.category;
      if (inst) inst[pix] = ts.instance;
      if (rgb) {
        const float dxw = rh.ray.dir_x[i], dyw = rh.ray.dir_y[i], dzw = rh.ray.dir_z[i];
        const float px = cp.ox + z * dxw, py = cp.oy + z * dyw, pz = cp.oz + z * dzw;
        const float u = ts.a[0] * px + ts.a[1] * py + ts.a[2] * pz + ts.a[3];
        const float v = ts.b[0] * px + ts.b[1] * py + ts.b[2] * pz + ts.b[3];
        const float ndd = ts.n[0] * dxw + ts.n[1] * dyw + ts.n[2] * dzw;
        const float head = std::fabs(ndd) * t.inv_len[base + i];
        const float sun = ndd < 0.f ? ts.sun_front : ts.sun_back;
        const float light = (kAmbient + kHeadlight * head + kSun * sun) * pattern_factor(ts.pattern, u, v) /
                            (1.0f + kFalloff * z) * 1024.0f;
        for (int c = 0; c < 3; ++c) {
          int q = static_cast<int>(ts.albedo[c] * light);
          rgb[3 * pix + c] = gamma_lut[q > 1024 ? 1024 : q];
        }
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
  const std::string src = scene.id.empty() ? std::string("scene") : "scene " + scene.id;
  const size_t ntri = scene.num_triangles();
  if (scene.indices.size() % 3 != 0) fail(src, "", "indices", "size is not a multiple of 3");
  if (scene.triangle_surface.size() != ntri) fail(src, "", "triangle_surface", "size differs from the triangle count");
  for (size_t i = 0; i < scene.indices.size(); ++i)
    if (scene.indices[i] >= scene.vertices.size())
      fail(src, "triangle " + std::to_string(i / 3), "indices", "vertex index out of range");

  // Gamma 2.2 encode of linear intensity in [0, 1] (index / 1024).
  for (int i = 0; i <= 1024; ++i)
    m.gamma_lut[i] = static_cast<uint8_t>(std::lround(255.0 * std::pow(i / 1024.0, 1.0 / 2.2)));

  const Vec3 sun_dir = Vec3{0.35, 0.85, 0.40}.normalized();
  m.tris.resize(ntri);
  for (size_t t = 0; t < ntri; ++t) {
    uint32_t si = scene.triangle_surface[t];
    if (si >= scene.surfaces.size()) fail(src, "triangle " + std::to_string(t), "triangle_surface", "surface index out of range");
    const Surface& surf = scene.surfaces[si];
    Material mat;
    mat.albedo = {0.7f, 0.7f, 0.7f};
    if (!scene.materials.empty()) {
      if (surf.material < 0 || static_cast<size_t>(surf.material) >= scene.materials.size())
        fail(src, "surface " + surf.name, "material", "index out of range");
      mat = scene.materials[surf.material];
    }
    if (surf.category < 0 || surf.category >= 256) fail(src, "surface " + surf.name, "category", "out of range");
    const Vec3& a = scene.vertices[scene.indices[3 * t]];
    const Vec3& b = scene.vertices[scene.indices[3 * t + 1]];
    const Vec3& c = scene.vertices[scene.indices[3 * t + 2]];
    Vec3 n = (b - a).cross(c - a).normalized();
    if (n.norm() == 0) n = {0, 1, 0};
    TriShade& ts = m.tris[t];
    for (int k = 0; k < 3; ++k) ts.n[k] = static_cast<float>(k == 0 ? n.x : k == 1 ? n.y : n.z);
    double ns = n.dot(sun_dir);
    ts.sun_front = static_cast<float>(std::max(0.0, ns));
    ts.sun_back = static_cast<float>(std::max(0.0, -ns));
    for (int k = 0; k < 3; ++k) ts.albedo[k] = std::clamp(mat.albedo[k], 0.f, 1.f);
    ts.category = static_cast<uint8_t>(surf.category);
    ts.instance = surf.instance_id;
    ts.pattern = static_cast<uint8_t>(mat.pattern);
    // Pattern plane: the two world axes most parallel to the surface, in pattern periods.
    double inv = 1.0 / std::max(1e-3f, mat.pattern_scale);
    double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
    Vec3 ua, va;
    if (ay >= ax && ay >= az) {
      ua = {1, 0, 0};
      va = {0, 0, 1};
    } else if (ax >= az) {
      ua = {0, 0, 1};
      va = {0, 1, 0};
    } else {
      ua = {1, 0, 0};
      va = {0, 1, 0};
    }
    ts.a[0] = static_cast<float>(ua.x * inv);
    ts.a[1] = static_cast<float>(ua.y * inv);
    ts.a[2] = static_cast<float>(ua.z * inv);
    ts.a[3] = 0.f;
    ts.b[0] = static_cast<float>(va.x * inv);
    ts.b[1] = static_cast<float>(va.y * inv);
    ts.b[2] = static_cast<float>(va.z * inv);
    ts.b[3] = 0.f;
  }

  const std::string config = "threads=" + std::to_string(std::max(1, num_threads())) + ",verbose=0";
  m.device = rtcNewDevice(config.c_str());
  if (!m.device) fail(src, "", "embree", "cannot create an Embree device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  rtcSetDeviceErrorFunction(m.device, embree_error, nullptr);
  if (rtcGetDeviceProperty(m.device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) m.native_packet = 16;
  else if (rtcGetDeviceProperty(m.device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) m.native_packet = 8;
  else m.native_packet = 4;

  m.rtc_scene = rtcNewScene(m.device);
  rtcSetSceneFlags(m.rtc_scene, RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(m.rtc_scene, RTC_BUILD_QUALITY_HIGH);
  if (ntri > 0) {
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), scene.vertices.size()));
    for (size_t i = 0; i < scene.vertices.size(); ++i) {
      vb[3 * i] = static_cast<float>(scene.vertices[i].x);
      vb[3 * i + 1] = static_cast<float>(scene.vertices[i].y);
      vb[3 * i + 2] = static_cast<float>(scene.vertices[i].z);
    }
    auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(uint32_t), ntri));
    std::copy(scene.indices.begin(), scene.indices.end(), ib);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m.rtc_scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(m.rtc_scene);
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
  rtcIntersect1(impl_->rtc_scene, &ctx, &rh);
  Hit hit;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.t = rh.ray.tfar;
    hit.triangle = static_cast<int>(rh.hit.primID);
  }
  return hit;
}

}  // namespace rvinav
