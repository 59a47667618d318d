#include "deckland_sim/distortion_map.h"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <mutex>
#include <stdexcept>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace deckland::sim {
namespace {

bool sameModel(const CameraModel& a, const CameraModel& b) {
  return a.width_px == b.width_px && a.height_px == b.height_px && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.distortion == b.distortion;
}

std::shared_ptr<const DistortionMap> makeMap(const CameraModel& camera) {
  auto map = std::make_shared<DistortionMap>();
  const int W = camera.width_px, H = camera.height_px;
  // Where each distorted output pixel lies in the ideal image; the canvas covers all of them.
  std::vector<float> map_u(static_cast<std::size_t>(W) * H), map_v(map_u.size());
  double umin = 0, vmin = 0, umax = W - 1, vmax = H - 1;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector2d p = camera.undistortToIdealPixel(Eigen::Vector2d(u, v));
      map_u[static_cast<std::size_t>(v) * W + u] = static_cast<float>(p.x());
      map_v[static_cast<std::size_t>(v) * W + u] = static_cast<float>(p.y());
      umin = std::min(umin, p.x());
      umax = std::max(umax, p.x());
      vmin = std::min(vmin, p.y());
      vmax = std::max(vmax, p.y());
    }
  umin = std::max(umin, -0.5 * W);
  vmin = std::max(vmin, -0.5 * H);
  umax = std::min(umax, 1.5 * W);
  vmax = std::min(vmax, 1.5 * H);
  map->u0 = static_cast<int>(std::floor(umin)) - 1;
  map->v0 = static_cast<int>(std::floor(vmin)) - 1;
  map->width = static_cast<int>(std::ceil(umax)) + 2 - map->u0;
  map->height = static_cast<int>(std::ceil(vmax)) + 2 - map->v0;
  map->offset.resize(map_u.size());
  map->right.resize(map_u.size());
  map->down.resize(map_u.size());
  map->down_right.resize(map_u.size());
  const int cw = map->width;
  for (std::size_t i = 0; i < map_u.size(); ++i) {
    const float fu = map_u[i] - static_cast<float>(map->u0);
    const float fv = map_v[i] - static_cast<float>(map->v0);
    const double u = std::clamp<double>(fu, 0.0, cw - 1.001);
    const double v = std::clamp<double>(fv, 0.0, map->height - 1.001);
    const int iu = static_cast<int>(u), iv = static_cast<int>(v);
    const double a = u - iu, b = v - iv;
    std::int32_t offset = iv * cw + iu;
    int w10 = static_cast<int>(std::lround(256 * a * (1 - b)));
    int w01 = static_cast<int>(std::lround(256 * (1 - a) * b));
    int w11 = static_cast<int>(std::lround(256 * a * b));
    // The three weights are rounded apart, so that they may sum to 257 (the top-left's is then -1).
    // A weight of 256 is the whole sample on that neighbour: sample it as the top-left instead.
    if (w10 == 256 || w01 == 256 || w11 == 256) {
      if (w10 + w01 + w11 != 256) throw std::logic_error("distortion map: bad bilinear weights");
      offset += w10 == 256 ? 1 : w01 == 256 ? cw : cw + 1;
      w10 = w01 = w11 = 0;
    }
    map->offset[i] = offset;
    map->right[i] = static_cast<std::uint8_t>(w10);
    map->down[i] = static_cast<std::uint8_t>(w01);
    map->down_right[i] = static_cast<std::uint8_t>(w11);
  }
  return map;
}

}  // namespace

std::shared_ptr<const DistortionMap> distortionMap(const CameraModel& camera) {
  static std::mutex mutex;
  static CameraModel last_camera;
  static std::shared_ptr<const DistortionMap> last;
  std::lock_guard<std::mutex> lock(mutex);
  if (!last || !sameModel(camera, last_camera)) {
    last = makeMap(camera);
    last_camera = camera;
  }
  return last;
}

void DistortionMap::remap(const std::uint8_t* canvas, std::uint8_t* out) const {
  // With the top-left's weight 256 - (right + down + down_right) taken modulo 2^16, the weighted
  // sum modulo 2^16 shifted by 8 is the sample also when the three rounded weights sum to 257:
  // 16-bit lanes give it exactly.
  const std::size_t n = offset.size();
  const std::int32_t* __restrict off = offset.data();
  const std::uint8_t* __restrict wr = right.data();
  const std::uint8_t* __restrict wd = down.data();
  const std::uint8_t* __restrict wdr = down_right.data();
  const std::uint8_t* __restrict src = canvas;
  std::uint8_t* __restrict dst = out;
  const std::int32_t below = width;
  std::size_t i = 0;
#ifdef __SSE2__
  const __m128i zero = _mm_setzero_si128(), lo = _mm_set1_epi16(0xFF), w256 = _mm_set1_epi16(256),
                half = _mm_set1_epi16(128);
  auto pair = [](const std::uint8_t* p) {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return static_cast<int>(v);
  };
  for (; i + 8 <= n; i += 8) {
    const std::uint8_t* p[8];
    for (int k = 0; k < 8; ++k) p[k] = src + off[i + k];
    // Each 16-bit lane: a pixel and its right neighbour, on its row (top) and the next (bottom).
    __m128i top = _mm_cvtsi32_si128(pair(p[0]));
    __m128i bot = _mm_cvtsi32_si128(pair(p[0] + below));
#define DECKLAND_LANE(k)                      \
  top = _mm_insert_epi16(top, pair(p[k]), k); \
  bot = _mm_insert_epi16(bot, pair(p[k] + below), k)
    DECKLAND_LANE(1);
    DECKLAND_LANE(2);
    DECKLAND_LANE(3);
    DECKLAND_LANE(4);
    DECKLAND_LANE(5);
    DECKLAND_LANE(6);
    DECKLAND_LANE(7);
#undef DECKLAND_LANE
    const __m128i p00 = _mm_and_si128(top, lo), p10 = _mm_srli_epi16(top, 8);
    const __m128i p01 = _mm_and_si128(bot, lo), p11 = _mm_srli_epi16(bot, 8);
    auto weights = [&](const std::uint8_t* w) {
      return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(w + i)), zero);
    };
    const __m128i w10 = weights(wr), w01 = weights(wd), w11 = weights(wdr);
    const __m128i w00 = _mm_sub_epi16(_mm_sub_epi16(_mm_sub_epi16(w256, w10), w01), w11);
    __m128i s = _mm_add_epi16(_mm_mullo_epi16(w00, p00), _mm_mullo_epi16(w10, p10));
    s = _mm_add_epi16(s, _mm_mullo_epi16(w01, p01));
    s = _mm_add_epi16(s, _mm_mullo_epi16(w11, p11));
    s = _mm_srli_epi16(_mm_add_epi16(s, half), 8);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + i), _mm_packus_epi16(s, zero));
  }
#endif
  for (; i < n; ++i) {
    const std::uint8_t* p = src + off[i];
    const unsigned w00 = 256u - wr[i] - wd[i] - wdr[i];
    const unsigned s = w00 * p[0] + wr[i] * p[1] + wd[i] * p[below] + wdr[i] * p[below + 1] + 128u;
    dst[i] = static_cast<std::uint8_t>((s & 0xFFFFu) >> 8);
  }
}

}  // namespace deckland::sim
