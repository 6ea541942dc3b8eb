// A wide bounding volume hierarchy over world boxes (eight children a node with AVX-512, four
// otherwise), traversed in double with conservative slab tests of all children at once.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>
#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "rayform/config.hpp"
#include "rayform/numeric.hpp"
#include "rayform/ray.hpp"

namespace rayform {

/// An axis-aligned box [lo, hi] in world space.
struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  void grow(const Bounds& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  Eigen::Vector3d centre() const { return 0.5 * lo + 0.5 * hi; }
  /// Half the surface area (the SAH only compares them).
  double half_area() const {
    const Eigen::Vector3d e = (hi - lo).cwiseMax(0.0);
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  }
};

/// The traversal's range: every box and the ray's origin within 2^500 in magnitude, each
/// direction component 0 or within [2^-500, 2^500]. Inside it no slab distance overflows
/// (|b − o|·|1/v| ≤ 2^501·2^500) and underflow errs by at most a few 2^-1075. Scene tests
/// objects with larger boxes on every ray, and rays outside it against every object.
inline constexpr double k_traversal_limit = 0x1p500;

namespace detail {

/// Children per node: one SIMD register of doubles, eight with AVX-512, four otherwise (chosen
/// at build time, by the compiler's target).
#if defined(__AVX512F__)
inline constexpr int k_bvh_width = 8;
#else
inline constexpr int k_bvh_width = 4;
#endif

/// A node's children's boxes side by side, indexed [0 = lo, 1 = hi][axis][child], so that one
/// ray meets all of them with k_bvh_width-wide arithmetic.
struct alignas(64) WideNode {
  double bound[2][3][k_bvh_width] = {};
  std::uint32_t first[k_bvh_width] = {};  ///< a leaf child's first entry in the leaf order; an inner child's node
  std::uint32_t count[k_bvh_width] = {};  ///< a leaf child's number of entries (≥ 1); 0 for an inner child
  unsigned valid = 0;                     ///< bit k: child k exists
};

/// A ray prepared for slab tests against boxes whose coordinates are within `extent` of 0 per
/// axis (the root box's): per axis the reciprocal of the direction, which plane of a box it
/// reaches first, whether it is parallel to the axis (a zero component), and the two offsets
/// that make each slab distance one FMA (see slab_ray).
struct SlabRay {
  double origin[3] = {}, inverse[3] = {};
  double near_offset[3] = {}, far_offset[3] = {};
  int near_side[3] = {};  ///< 0: lo is entered first (v_i > 0); 1: hi (v_i < 0)
  bool parallel[3] = {};
};

/// The slab ray of `ray` for boxes within `extent` (|b_i| ≤ extent_i), or false when the ray
/// lies outside the traversal's range (or has a NaN): such a ray must be tested against every
/// object.
///
/// A box plane b is reached at t* = (b − o)/v. The test computes it as one FMA,
/// fl(b·w − s) with w = fl(1/v), and s = fl(o·w) moved by a margin m: s + m for a near plane,
/// s − m for a far one, so the result lies at or before t* for a near plane and at or after it
/// for a far one. With T = (extent + |o|)/|v|, a bound on |b/v|, |o/v| and |t*|, the errors
/// are: w's rounding, u·|b/v|; s's two roundings, (2u + u²)·|o/v|; the product b·w's when there
/// is no FMA, u·|b·w|; the offset's own rounding, u·|s ± m|; the final rounding, u·|t*| and
/// more: fewer than 7u·T together. m = 2^-49·T̃ + 2^-1070, with T̃ = (extent + |o|)·|w| in
/// three roundings (T̃ ≥ T·(1 − 4u)), is at least 15u·T, and its absolute part covers results
/// in the subnormal range, where a rounding errs by up to 2^-1075 absolutely.
inline bool slab_ray(const Ray& ray, const Eigen::Vector3d& extent, SlabRay& s) {
  for (int i = 0; i < 3; ++i) {
    const double o = ray.origin[i], v = ray.direction[i];
    if (!(std::abs(o) <= k_traversal_limit)) return false;
    s.origin[i] = o;
    s.parallel[i] = v == 0;
    if (v == 0) continue;
    if (!(std::abs(v) >= 1 / k_traversal_limit && std::abs(v) <= k_traversal_limit)) return false;
    const double w = 1 / v;
    const double margin = 0x1p-49 * ((extent[i] + std::abs(o)) * std::abs(w)) + 0x1p-1070;
    s.inverse[i] = w;
    s.near_offset[i] = o * w + margin;
    s.far_offset[i] = o * w - margin;
    s.near_side[i] = v < 0;
  }
  return true;
}

/// Which children of `n` the ray's (t_min, t_max) meets, as bits, decided conservatively (no
/// child whose closed box the exact ray meets is missed; its boxes must lie within the extent
/// the slab ray was made for), with where the ray enters each (at or before the exact entry).
/// A parallel axis is decided by comparison: the ray then stays in that slab or never enters
/// it. Portable version, one child at a time.
inline unsigned meets_portable(const WideNode& n, const SlabRay& r, double t_min, double t_max,
                               double entry[k_bvh_width]) {
  unsigned hit = 0;
  for (int k = 0; k < k_bvh_width; ++k) {
    double near = t_min, far = t_max;
    bool inside = true;
    for (int i = 0; i < 3; ++i) {
      if (r.parallel[i]) {
        inside = inside && r.origin[i] >= n.bound[0][i][k] && r.origin[i] <= n.bound[1][i][k];
        continue;
      }
      near = std::max(near, fast_mul_add(n.bound[r.near_side[i]][i][k], r.inverse[i], -r.near_offset[i]));
      far = std::min(far, fast_mul_add(n.bound[1 - r.near_side[i]][i][k], r.inverse[i], -r.far_offset[i]));
    }
    entry[k] = near;
    if (inside && near <= far) hit |= 1u << k;
  }
  return hit & n.valid;
}

#if defined(__AVX512F__)
#define RAYFORM_BVH_SIMD 1
/// The same test on eight children at once (AVX-512): the same operations per child as
/// meets_portable, so the same answer bit for bit.
RAYFORM_INLINE unsigned meets_simd(const WideNode& n, const SlabRay& r, double t_min, double t_max, double entry[8]) {
  __m512d near = _mm512_set1_pd(t_min), far = _mm512_set1_pd(t_max);
  __mmask8 inside = 0xFF;
  for (int i = 0; i < 3; ++i) {
    if (r.parallel[i]) {
      const __m512d o = _mm512_set1_pd(r.origin[i]);
      inside &= _mm512_cmp_pd_mask(o, _mm512_load_pd(n.bound[0][i]), _CMP_GE_OQ);
      inside &= _mm512_cmp_pd_mask(o, _mm512_load_pd(n.bound[1][i]), _CMP_LE_OQ);
      continue;
    }
    const __m512d w = _mm512_set1_pd(r.inverse[i]);
    near = _mm512_max_pd(near, _mm512_fmsub_pd(_mm512_load_pd(n.bound[r.near_side[i]][i]), w,
                                               _mm512_set1_pd(r.near_offset[i])));
    far = _mm512_min_pd(far, _mm512_fmsub_pd(_mm512_load_pd(n.bound[1 - r.near_side[i]][i]), w,
                                             _mm512_set1_pd(r.far_offset[i])));
  }
  _mm512_storeu_pd(entry, near);
  return static_cast<unsigned>(_mm512_cmp_pd_mask(near, far, _CMP_LE_OQ) & inside) & n.valid;
}
#elif defined(__AVX2__) && defined(__FMA__)
#define RAYFORM_BVH_SIMD 1
/// The same test on four children at once (AVX2 with FMA): the same operations per child as
/// meets_portable, so the same answer bit for bit.
RAYFORM_INLINE unsigned meets_simd(const WideNode& n, const SlabRay& r, double t_min, double t_max, double entry[4]) {
  __m256d near = _mm256_set1_pd(t_min), far = _mm256_set1_pd(t_max);
  unsigned inside = 0xF;
  for (int i = 0; i < 3; ++i) {
    if (r.parallel[i]) {
      const __m256d o = _mm256_set1_pd(r.origin[i]);
      const __m256d in = _mm256_and_pd(_mm256_cmp_pd(o, _mm256_load_pd(n.bound[0][i]), _CMP_GE_OQ),
                                       _mm256_cmp_pd(o, _mm256_load_pd(n.bound[1][i]), _CMP_LE_OQ));
      inside &= static_cast<unsigned>(_mm256_movemask_pd(in));
      continue;
    }
    const __m256d w = _mm256_set1_pd(r.inverse[i]);
    near = _mm256_max_pd(near, _mm256_fmsub_pd(_mm256_load_pd(n.bound[r.near_side[i]][i]), w,
                                               _mm256_set1_pd(r.near_offset[i])));
    far = _mm256_min_pd(far, _mm256_fmsub_pd(_mm256_load_pd(n.bound[1 - r.near_side[i]][i]), w,
                                             _mm256_set1_pd(r.far_offset[i])));
  }
  _mm256_storeu_pd(entry, near);
  return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(near, far, _CMP_LE_OQ))) & inside & n.valid;
}
#endif

RAYFORM_INLINE unsigned meets(const WideNode& n, const SlabRay& r, double t_min, double t_max,
                              double entry[k_bvh_width]) {
#if defined(RAYFORM_BVH_SIMD)
  return meets_simd(n, r, t_min, t_max, entry);
#else
  return meets_portable(n, r, t_min, t_max, entry);
#endif
}

/// A box and what it holds, the BVH builder's input.
struct BoxRef {
  Bounds bounds;
  std::uint32_t item = 0;
};

/// A wide BVH over boxes. It is built as a binary tree by the binned surface-area heuristic
/// (Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies", 2007; 16 bins),
/// whose costs decide where leaves are made (one box and up; at most k_max_leaf unless no split
/// separates them), then collapsed k_bvh_width wide by opening, at each node, the child of
/// largest area until it has that many children (as Embree's wide BVH builders do).
class WideBvh {
 public:
  /// Builds over `refs` (reordered); leaves then hold ranges of positions in the leaf order,
  /// items() the item at each position.
  void build(std::vector<BoxRef>& refs) {
    nodes_.clear();
    items_.clear();
    if (refs.empty()) return;
    std::vector<Binary> binary;
    binary.reserve(2 * refs.size());
    binary.push_back({});
    split(refs, binary, 0, 0, static_cast<std::uint32_t>(refs.size()));
    nodes_.reserve(binary.size() / 2 + 1);
    collapse(binary, 0);
    extent_ = binary[0].bounds.lo.cwiseAbs().cwiseMax(binary[0].bounds.hi.cwiseAbs());
  }

  bool empty() const { return nodes_.empty(); }
  /// Per axis, the largest magnitude of any box coordinate (the root box's): what slab_ray needs.
  const Eigen::Vector3d& extent() const { return extent_; }
  const std::vector<std::uint32_t>& items() const { return items_; }
  std::size_t node_count() const { return nodes_.size(); }

  /// Calls at_item(position) for the items of every leaf the ray meets in (t_min, t_max), by
  /// their position in the leaf order (items()[position] is the item), nearer boxes first;
  /// at_item returns true to stop. `ray.t_max` is read again at every step, so a
  /// closest-hit search may shrink it as it goes: a box entered beyond it is skipped. The ray
  /// must be inside the traversal's range (slab_ray true).
  template <class F>
  void traverse(const Ray& ray, const SlabRay& slab, F&& at_item) const {
    if (nodes_.empty()) return;
    struct Entry {
      std::uint32_t first, count;
      double t;
    };
    // A fixed stack for the usual depth, spilling into a vector for degenerate trees.
    std::array<Entry, 192> fixed;
    std::vector<Entry> spill;
    std::size_t top = 0;
    const auto push = [&](Entry e) {
      if (top < fixed.size()) {
        fixed[top++] = e;
      } else {
        spill.push_back(e);
      }
    };
    // The entry being visited stays out of the stack: a node meeting one child goes straight
    // on into it, one meeting two pushes only the farther (the usual cases, without a sort).
    Entry current{0, 0, ray.t_min};
    for (;;) {
      if (current.count > 0) {
        for (std::uint32_t i = current.first; i < current.first + current.count; ++i) {
          if (at_item(i)) return;
        }
      } else {
        const WideNode& n = nodes_[current.first];
        double entry[k_bvh_width];
        unsigned hit = meets(n, slab, ray.t_min, ray.t_max, entry);
        if (hit != 0) {
          const auto child = [&](unsigned k) { return Entry{n.first[k], n.count[k], entry[k]}; };
          const Entry first = child(static_cast<unsigned>(__builtin_ctz(hit)));
          hit &= hit - 1;
          if (hit == 0) {
            current = first;
            continue;
          }
          const Entry second = child(static_cast<unsigned>(__builtin_ctz(hit)));
          hit &= hit - 1;
          if (hit == 0) {
            const bool first_nearer = first.t <= second.t;
            push(first_nearer ? second : first);
            current = first_nearer ? first : second;
            continue;
          }
          // Three or more: all sorted, farthest pushed first, the nearest visited next.
          Entry met[k_bvh_width] = {first, second};
          int m = 2;
          if (met[1].t > met[0].t) std::swap(met[0], met[1]);
          while (hit != 0) {
            const Entry c = child(static_cast<unsigned>(__builtin_ctz(hit)));
            hit &= hit - 1;
            int j = m++;
            for (; j > 0 && met[j - 1].t < c.t; --j) met[j] = met[j - 1];
            met[j] = c;
          }
          for (int j = 0; j + 1 < m; ++j) push(met[j]);
          current = met[m - 1];
          continue;
        }
      }
      // The next entry from the stack that is not entered beyond the hit found since it was pushed.
      do {
        if (top == 0) return;
        if (!spill.empty()) {
          current = spill.back();
          spill.pop_back();
        } else {
          current = fixed[--top];
        }
      } while (!(current.t <= ray.t_max));
    }
  }

  /// Every position in leaf order (for rays outside the traversal's range).
  template <class F>
  void each(F&& at_item) const {
    for (std::uint32_t i = 0; i < items_.size(); ++i) {
      if (at_item(i)) return;
    }
  }

 private:
  struct Binary {
    Bounds bounds;
    std::uint32_t first = 0;  ///< a leaf's first entry in items_, or an inner node's left child
    std::uint32_t count = 0;  ///< entries in a leaf; 0 for an inner node (right child = left + 1)
  };

  /// The surface-area heuristic's costs: a box test of one child (in SIMD with its siblings),
  /// and an object test, relative to it; and the largest leaf it may make.
  static constexpr double k_node_cost = 1;
  static constexpr double k_object_cost = 2;
  static constexpr std::uint32_t k_max_leaf = 8;

  /// Binned SAH split of refs[begin, end) into binary node `index`.
  void split(std::vector<BoxRef>& refs, std::vector<Binary>& binary, std::uint32_t index, std::uint32_t begin,
             std::uint32_t end) {
    Bounds bounds, centres;
    for (std::uint32_t i = begin; i < end; ++i) {
      bounds.grow(refs[i].bounds);
      const Eigen::Vector3d c = refs[i].bounds.centre();
      centres.grow({c, c});
    }
    binary[index].bounds = bounds;
    const std::uint32_t count = end - begin;
    const auto make_leaf = [&] {
      binary[index].first = static_cast<std::uint32_t>(items_.size());
      binary[index].count = count;
      for (std::uint32_t i = begin; i < end; ++i) items_.push_back(refs[i].item);
    };
    if (count == 1) return make_leaf();
    constexpr int bins = 16;
    int best_axis = -1;
    int best_bin = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = centres.lo[axis], extent = centres.hi[axis] - lo;
      if (!(extent > 0)) continue;
      std::array<Bounds, bins> bin_bounds;
      std::array<std::uint32_t, bins> bin_count{};
      for (std::uint32_t i = begin; i < end; ++i) {
        const auto b = static_cast<std::size_t>(bin_of(refs[i].bounds.centre()[axis], lo, extent));
        bin_bounds[b].grow(refs[i].bounds);
        ++bin_count[b];
      }
      std::array<double, bins> right_area{};
      std::array<std::uint32_t, bins> right_count{};
      Bounds acc;
      std::uint32_t n = 0;
      for (std::size_t b = bins - 1; b > 0; --b) {
        acc.grow(bin_bounds[b]);
        n += bin_count[b];
        right_area[b] = acc.half_area();
        right_count[b] = n;
      }
      acc = Bounds{};
      n = 0;
      for (std::size_t b = 0; b + 1 < bins; ++b) {
        acc.grow(bin_bounds[b]);
        n += bin_count[b];
        const std::uint32_t right = right_count[b + 1];
        if (n == 0 || right == 0) continue;
        const double cost = acc.half_area() * n + right_area[b + 1] * right;
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_bin = static_cast<int>(b);
        }
      }
    }
    // Leaf or split by their expected costs (a ray through this box meets a child box with
    // probability area ratio); a split is forced while the leaf would be too large.
    const double area = bounds.half_area();
    const bool leaf_cheaper = k_object_cost * area * count <= k_node_cost * area + k_object_cost * best_cost;
    if (best_axis < 0 || (count <= k_max_leaf && leaf_cheaper)) return make_leaf();
    const double lo = centres.lo[best_axis], extent = centres.hi[best_axis] - lo;
    const auto middle = std::partition(refs.begin() + begin, refs.begin() + end, [&](const BoxRef& r) {
      return bin_of(r.bounds.centre()[best_axis], lo, extent) <= best_bin;
    });
    const auto mid = static_cast<std::uint32_t>(middle - refs.begin());
    const auto left = static_cast<std::uint32_t>(binary.size());
    binary[index].first = left;
    binary[index].count = 0;
    binary.push_back({});
    binary.push_back({});
    split(refs, binary, left, begin, mid);
    split(refs, binary, left + 1, mid, end);
  }

  static int bin_of(double centre, double lo, double extent) {
    return std::min(15, static_cast<int>(16 * (centre - lo) / extent));
  }

  /// The wide node for binary node `b` (and, recursively, its subtree); returns its index.
  std::uint32_t collapse(const std::vector<Binary>& binary, std::uint32_t b) {
    std::array<std::uint32_t, k_bvh_width> kids{};
    std::size_t k = 0;
    if (binary[b].count > 0) {
      kids[k++] = b;  // a leaf root: one leaf child
    } else {
      kids[k++] = binary[b].first;
      kids[k++] = binary[b].first + 1;
    }
    while (k < kids.size()) {
      std::size_t open = kids.size();
      double area = -1;
      for (std::size_t j = 0; j < k; ++j) {
        const Binary& c = binary[kids[j]];
        if (c.count == 0 && c.bounds.half_area() > area) {
          area = c.bounds.half_area();
          open = j;
        }
      }
      if (open == kids.size()) break;
      const std::uint32_t opened = kids[open];
      kids[open] = binary[opened].first;
      kids[k++] = binary[opened].first + 1;
    }
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    for (std::size_t j = 0; j < k; ++j) {
      const Binary& c = binary[kids[j]];
      // Children are collapsed first: nodes_ may grow, so the node is written afterwards.
      const std::uint32_t first = c.count > 0 ? c.first : collapse(binary, kids[j]);
      WideNode& n = nodes_[index];
      for (int i = 0; i < 3; ++i) {
        n.bound[0][i][j] = c.bounds.lo[i];
        n.bound[1][i][j] = c.bounds.hi[i];
      }
      n.first[j] = first;
      n.count[j] = c.count;
      n.valid |= 1u << j;
    }
    return index;
  }

  std::vector<WideNode> nodes_;
  std::vector<std::uint32_t> items_;
  Eigen::Vector3d extent_ = Eigen::Vector3d::Zero();
};

}  // namespace detail
}  // namespace rayform
