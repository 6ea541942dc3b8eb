// Affine object-to-world transforms that carry their inverse and their kind.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rayform/numeric.hpp"

namespace rayform {

/// What a transform's linear part is, from cheapest to most general. Queries use it to skip work:
/// no matrix for identity, an addition for translation, M's own linear part for normals when it is
/// a (scaled) orthogonal matrix.
enum class TransformKind : unsigned char { identity, translation, rigid, similarity, affine };

const char* to_string(TransformKind kind);

/// A transform was refused: non-finite entries, a singular or numerically singular linear part,
/// or a bottom row other than [0,0,0,1].
class InvalidTransform : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Largest accepted condition number κ∞(A) = ‖A‖∞·‖A⁻¹‖∞ of the linear part of a matrix given to
/// `from_matrix`. To first order the computed inverse has a relative error of κ·u (Higham §14.1);
/// 2^43 keeps κ·u ≤ 2^-10, so the inverse keeps at least about 10 good bits and residual bounds
/// such as the certified mode's ‖I − A·X‖∞ < 1 stay provable. Beyond it the matrix is refused
/// as numerically singular.
inline constexpr double k_max_condition_number = 0x1p43;

/// Tolerance on max|AᵀA − c·I| (relative to c) under which `from_matrix` calls a linear part
/// orthogonal (rigid, c = 1) or a scaled orthogonal one (similarity). A product of three rotation
/// matrices rounded to double deviates from orthogonality by a few u, and AᵀA adds gamma(3);
/// 16u covers both. Using A instead of A⁻ᵀ for normals then changes a normal by O(16u).
inline constexpr double k_orthogonality_tolerance = 16 * unit_roundoff<double>;

/// An affine map from object space to world space, stored with its inverse so that no query ever
/// inverts a matrix. Builders compute the inverse in closed form (Tr⁻¹ = Tr(−x), Sc⁻¹ = Sc(1/x),
/// R⁻¹ = Rᵀ); composition multiplies both in opposite orders. Invariants: both matrices are finite
/// with bottom row [0,0,0,1]; under the identity and translation kinds the linear parts are I
/// and the inverse's translation is exactly −c, M's negated (the accurate mode's face hits rely
/// on it: intersect_accurate's face_hit_by_division).
class Transform {
 public:
  using Matrix = Eigen::Matrix4d;

  /// The identity.
  Transform() = default;

  static Transform translate(const Eigen::Vector3d& offset);
  /// Per-axis scale; every factor must be finite and non-zero, and its reciprocal finite.
  static Transform scale(const Eigen::Vector3d& factors);
  /// Rotations by an angle in radians about the x, y or z axis (right-handed).
  static Transform rotate_x(double radians);
  static Transform rotate_y(double radians);
  static Transform rotate_z(double radians);
  /// Rotations by an angle in degrees; multiples of 90° give exact 0 and ±1 entries, because the
  /// angle is reduced exactly to [−45°, 45°] before sin and cos are taken.
  static Transform rotate_x_degrees(double degrees);
  static Transform rotate_y_degrees(double degrees);
  static Transform rotate_z_degrees(double degrees);

  /// A given object-to-world matrix. Its inverse: the adjugate over the determinant of the
  /// linear part, scaled by a power of two first (so that neither can overflow or underflow).
  /// Both residuals A·X − I and X·A − I stay within a few u·κ(A) (measured ≤ 3u·κ∞ on random
  /// matrices with κ up to 10¹²). No residual-refinement step X ← X + X(I − A·X) follows: with
  /// the residual formed in double it improves the right residual by about 1u and makes the
  /// left one grow as κ²u (3·10⁻⁵ at κ = 10¹²), so X·A·p, an object point mapped out and back,
  /// would lose digits. Throws InvalidTransform.
  static Transform from_matrix(const Matrix& world_from_object);

  /// M, taking object-space points to world space.
  const Matrix& world_from_object() const { return forward_; }
  /// M⁻¹, taking world-space points to object space.
  const Matrix& object_from_world() const { return inverse_; }
  TransformKind kind() const { return kind_; }

  /// The inverse transform: the same two matrices, swapped.
  Transform inverse() const { return Transform(inverse_, forward_, kind_); }

  /// Composition: (a * b) applies b first, then a.
  friend Transform operator*(const Transform& a, const Transform& b);

 private:
  Transform(const Matrix& forward, const Matrix& inverse, TransformKind kind)
      : forward_(forward), inverse_(inverse), kind_(kind) {
    // Already so for every builder and composition (products with 0 and 1 are exact, and
    // fl(−a − b) = −fl(a + b)); set here so that it holds by construction.
    if (kind == TransformKind::translation) inverse_.topRightCorner<3, 1>() = -forward_.topRightCorner<3, 1>();
  }
  static Transform rotation(int axis, double cosine, double sine);

  Matrix forward_ = Matrix::Identity();
  Matrix inverse_ = Matrix::Identity();
  TransformKind kind_ = TransformKind::identity;
};

// ---------------------------------------------------------------------------------------------

inline const char* to_string(TransformKind kind) {
  switch (kind) {
    case TransformKind::identity: return "identity";
    case TransformKind::translation: return "translation";
    case TransformKind::rigid: return "rigid";
    case TransformKind::similarity: return "similarity";
    case TransformKind::affine: return "affine";
  }
  return "unknown";
}

namespace detail {

inline void require_finite(const Eigen::Matrix4d& m, const char* what) {
  if (!m.allFinite()) throw InvalidTransform(std::string(what) + " has a non-finite entry");
}

/// max|AᵀA − c·I| / c with c the mean of AᵀA's diagonal, and c itself.
inline std::pair<double, double> orthogonality_defect(const Eigen::Matrix3d& a) {
  const Eigen::Matrix3d gram = a.transpose() * a;
  const double c = gram.trace() / 3;
  return {(gram - c * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() / c, c};
}

inline TransformKind classify(const Eigen::Matrix4d& m) {
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  if (a == Eigen::Matrix3d::Identity()) {
    return m.topRightCorner<3, 1>().isZero(0) ? TransformKind::identity : TransformKind::translation;
  }
  const auto [defect, c] = orthogonality_defect(a);
  if (!(defect <= k_orthogonality_tolerance)) return TransformKind::affine;
  return std::abs(c - 1) <= k_orthogonality_tolerance ? TransformKind::rigid
                                                       : TransformKind::similarity;
}

/// Adjugate/determinant inverse of a 3x3 matrix whose largest entry is in [1, 2); cofactors use
/// difference_of_products so that near-cancelling 2x2 minors keep their digits.
inline Eigen::Matrix3d adjugate_inverse(const Eigen::Matrix3d& a, double& determinant) {
  Eigen::Matrix3d adj;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      adj(i, j) = difference_of_products(a(r0, c0), a(r1, c1), a(r0, c1), a(r1, c0));
    }
  }
  determinant = a(0, 0) * adj(0, 0) + a(0, 1) * adj(1, 0) + a(0, 2) * adj(2, 0);
  return adj / determinant;
}

}  // namespace detail

inline Transform Transform::translate(const Eigen::Vector3d& offset) {
  Matrix forward = Matrix::Identity();
  Matrix inverse = Matrix::Identity();
  forward.topRightCorner<3, 1>() = offset;
  inverse.topRightCorner<3, 1>() = -offset;
  detail::require_finite(forward, "translation");
  const bool zero = offset.isZero(0);
  return {forward, inverse, zero ? TransformKind::identity : TransformKind::translation};
}

inline Transform Transform::scale(const Eigen::Vector3d& factors) {
  if (!factors.allFinite()) throw InvalidTransform("scale has a non-finite factor");
  if ((factors.array() == 0).any()) throw InvalidTransform("scale has a zero factor: singular");
  const Eigen::Vector3d reciprocals = factors.cwiseInverse();
  if (!reciprocals.allFinite()) {
    throw InvalidTransform("scale factor too small: its reciprocal overflows");
  }
  Matrix forward = Matrix::Identity();
  Matrix inverse = Matrix::Identity();
  forward.diagonal().head<3>() = factors;
  inverse.diagonal().head<3>() = reciprocals;
  TransformKind kind = TransformKind::affine;
  const Eigen::Vector3d magnitudes = factors.cwiseAbs();
  if (magnitudes.x() == magnitudes.y() && magnitudes.y() == magnitudes.z()) {
    kind = magnitudes.x() == 1 ? TransformKind::rigid : TransformKind::similarity;
    if (factors == Eigen::Vector3d::Ones()) kind = TransformKind::identity;
  }
  return {forward, inverse, kind};
}

inline Transform Transform::rotation(int axis, double cosine, double sine) {
  if (!std::isfinite(cosine) || !std::isfinite(sine)) {
    throw InvalidTransform("rotation angle is not finite");
  }
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  Matrix forward = Matrix::Identity();
  forward(u, u) = cosine;
  forward(u, v) = -sine;
  forward(v, u) = sine;
  forward(v, v) = cosine;
  const bool identity = cosine == 1 && sine == 0;
  return {forward, forward.transpose(), identity ? TransformKind::identity : TransformKind::rigid};
}

inline Transform Transform::rotate_x(double radians) {
  return rotation(0, std::cos(radians), std::sin(radians));
}
inline Transform Transform::rotate_y(double radians) {
  return rotation(1, std::cos(radians), std::sin(radians));
}
inline Transform Transform::rotate_z(double radians) {
  return rotation(2, std::cos(radians), std::sin(radians));
}

namespace detail {

struct SineCosine {
  double sine, cosine;
};

/// sin and cos of an angle in degrees. fmod is exact, and so is removing the nearest multiple
/// of 90° (the remainder is a multiple of ulp(360) below 45 in magnitude), so quarter turns are
/// exact and the libm call only sees |angle| ≤ 45°.
inline SineCosine sine_cosine_degrees(double degrees) {
  if (!std::isfinite(degrees)) return {degrees - degrees, degrees - degrees};
  const double reduced = std::fmod(degrees, 360.0);
  const double quarter_turns = std::nearbyint(reduced / 90.0);
  const double remainder = reduced - 90.0 * quarter_turns;
  const double radians = remainder * (3.14159265358979323846 / 180.0);
  const double s = remainder == 0 ? 0.0 : std::sin(radians);
  const double c = remainder == 0 ? 1.0 : std::cos(radians);
  switch ((static_cast<int>(quarter_turns) % 4 + 4) % 4) {
    case 0: return {s, c};
    case 1: return {c, -s};
    case 2: return {-s, -c};
    default: return {-c, s};
  }
}

}  // namespace detail

inline Transform Transform::rotate_x_degrees(double degrees) {
  const auto sc = detail::sine_cosine_degrees(degrees);
  return rotation(0, sc.cosine, sc.sine);
}
inline Transform Transform::rotate_y_degrees(double degrees) {
  const auto sc = detail::sine_cosine_degrees(degrees);
  return rotation(1, sc.cosine, sc.sine);
}
inline Transform Transform::rotate_z_degrees(double degrees) {
  const auto sc = detail::sine_cosine_degrees(degrees);
  return rotation(2, sc.cosine, sc.sine);
}

inline Transform Transform::from_matrix(const Matrix& world_from_object) {
  detail::require_finite(world_from_object, "matrix");
  if (world_from_object.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw InvalidTransform("matrix bottom row must be [0,0,0,1]: not an affine transform");
  }
  const Eigen::Matrix3d a = world_from_object.topLeftCorner<3, 3>();
  const double largest = a.cwiseAbs().maxCoeff();
  if (largest == 0) throw InvalidTransform("matrix linear part is zero: singular");
  // Power-of-two scaling is exact and keeps the cofactors and determinant in range.
  const int exponent = std::ilogb(largest);
  const Eigen::Matrix3d scaled = a.unaryExpr([&](double x) { return std::ldexp(x, -exponent); });
  double determinant = 0;
  Eigen::Matrix3d x = detail::adjugate_inverse(scaled, determinant);
  if (determinant == 0 || !x.allFinite()) {
    throw InvalidTransform("matrix linear part is singular (determinant 0)");
  }
  const double condition = scaled.cwiseAbs().rowwise().sum().maxCoeff() *
                           x.cwiseAbs().rowwise().sum().maxCoeff();
  if (!(condition <= k_max_condition_number)) {
    throw InvalidTransform("matrix linear part is numerically singular (condition number " +
                           std::to_string(condition) + " > 2^43)");
  }
  Matrix inverse = Matrix::Identity();
  inverse.topLeftCorner<3, 3>() = x.unaryExpr([&](double v) { return std::ldexp(v, -exponent); });
  inverse.topRightCorner<3, 1>() =
      -(inverse.topLeftCorner<3, 3>() * world_from_object.topRightCorner<3, 1>());
  if (!inverse.allFinite()) throw InvalidTransform("matrix inverse overflows double");
  return {world_from_object, inverse, detail::classify(world_from_object)};
}

inline Transform operator*(const Transform& a, const Transform& b) {
  if (a.kind_ == TransformKind::identity) return b;
  if (b.kind_ == TransformKind::identity) return a;
  const Transform::Matrix forward = a.forward_ * b.forward_;
  const Transform::Matrix inverse = b.inverse_ * a.inverse_;
  if (!forward.allFinite() || !inverse.allFinite()) {
    throw InvalidTransform("composed transform overflows double");
  }
  return {forward, inverse, std::max(a.kind_, b.kind_)};
}

}  // namespace rayform
