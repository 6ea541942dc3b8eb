// Transform: builders and their closed-form inverses, composition order, from_matrix.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "rayform/transform.hpp"

using rayform::Transform;
using rayform::TransformKind;
using Matrix = Transform::Matrix;

namespace {

constexpr double k_u = rayform::unit_roundoff<double>;

/// Whether both residuals |A·X − I| and |X·A − I| are within gamma(12)·κ∞ + gamma(4)·|A||X|
/// elementwise: the adjugate inverse's residuals are within gamma(12)·κ∞ (Higham §14.1; the
/// adjugate's A·adj(A) = adj(A)·A = det·I makes the bound two-sided), and measuring them in
/// double rounds each entry by gamma(4)·|A||X| (three products, three sums and the −1).
bool inverse_residual_within_bound(const Eigen::Matrix3d& a, const Eigen::Matrix3d& x) {
  const double kappa =
      a.cwiseAbs().rowwise().sum().maxCoeff() * x.cwiseAbs().rowwise().sum().maxCoeff();
  const Eigen::Matrix3d right = (a * x - Eigen::Matrix3d::Identity()).cwiseAbs();
  const Eigen::Matrix3d left = (x * a - Eigen::Matrix3d::Identity()).cwiseAbs();
  const Eigen::Matrix3d bound = (rayform::gamma(4) * (a.cwiseAbs() * x.cwiseAbs())).array() + rayform::gamma(12) * kappa;
  const Eigen::Matrix3d left_bound = (rayform::gamma(4) * (x.cwiseAbs() * a.cwiseAbs())).array() + rayform::gamma(12) * kappa;
  return (right.array() <= bound.array()).all() && (left.array() <= left_bound.array()).all();
}

double max_abs_error(const Matrix& m, const Matrix& expected) {
  return (m - expected).cwiseAbs().maxCoeff();
}

Matrix rotation_matrix(int axis, double c, double s) {
  Matrix m = Matrix::Identity();
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  m(a, a) = c;
  m(a, b) = -s;
  m(b, a) = s;
  m(b, b) = c;
  return m;
}

}  // namespace

TEST_CASE("Transform, translation times its inverse is exactly the identity", "[transform]") {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> coordinate(-1e6, 1e6);
  for (int i = 0; i < 1000; ++i) {
    const Transform t = Transform::translate({coordinate(rng), coordinate(rng), coordinate(rng)});
    CAPTURE(t.world_from_object());
    // The translation column is x + (−x)·1: exact.
    REQUIRE(t.world_from_object() * t.object_from_world() == Matrix::Identity());
    REQUIRE(t.kind() == TransformKind::translation);
  }
}

TEST_CASE("Transform, translation kinds keep the inverse's translation exactly −c", "[transform]") {
  // The accurate mode's face hits under translations take the fast kernel's t as fl(N_hi/v),
  // which holds only if the object origin o + x rounds as −fl(c − o): x = −c exactly. Sums of
  // translations of mixed magnitudes round, in both matrices; composed with builders that give
  // the identity kind (a full turn, unit scales), given as a matrix and inverted. Transform's
  // constructor sets it for the translation kind, so this checks that these all come out as
  // that kind, with identity linear parts, and that the setting holds.
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> exponent(-30, 30);
  const auto offset = [&] {
    return Eigen::Vector3d(std::ldexp(unit(rng), exponent(rng)), std::ldexp(unit(rng), exponent(rng)),
                           std::ldexp(unit(rng), exponent(rng)));
  };
  long rounded = 0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d a = offset(), b = offset(), c = offset();
    Matrix given = Matrix::Identity();
    given.topRightCorner<3, 1>() = offset();
    const Transform composed = Transform::translate(a) * Transform::scale({1, 1, 1}) *
                               (Transform::translate(b) * Transform::rotate_y_degrees(360)) *
                               Transform::translate(c);
    for (const Transform& m : {composed, composed.inverse(), Transform::from_matrix(given),
                               Transform::from_matrix(given) * composed}) {
      CAPTURE(i, m.world_from_object());
      REQUIRE(m.kind() == TransformKind::translation);
      REQUIRE(m.world_from_object().topLeftCorner<3, 3>() == Eigen::Matrix3d::Identity());
      REQUIRE(m.object_from_world().topLeftCorner<3, 3>() == Eigen::Matrix3d::Identity());
      const Eigen::Vector3d forward = m.world_from_object().topRightCorner<3, 1>();
      REQUIRE(m.object_from_world().topRightCorner<3, 1>() == -forward);
    }
    if ((a + b) + c != a + (b + c)) ++rounded;
  }
  // Coverage only: the sums round (their order matters) in 470 of the 1000.
  CHECK(rounded >= 200);
}

TEST_CASE("Transform, scale times its inverse is within one ulp of the identity", "[transform]") {
  // Each diagonal entry is x·fl(1/x) = (1 + δ), |δ| ≤ u, rounded once more: it lands on
  // 1 − u, 1 or 1 + 2u, so it is at most 2u = ε from 1; off-diagonal entries are exact zeros.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-30, 30);
  for (int i = 0; i < 1000; ++i) {
    // Drawn z, y, x, one statement each (a constructor's arguments are evaluated in an
    // unspecified order; this is GCC's).
    const double z = std::exp(exponent(rng)), y = std::exp(exponent(rng)), x = std::exp(exponent(rng));
    const Eigen::Vector3d s(x, -y, z);
    const Transform t = Transform::scale(s);
    CAPTURE(s.transpose());
    REQUIRE(max_abs_error(t.world_from_object() * t.object_from_world(), Matrix::Identity()) <=
            2 * k_u);
  }
}

TEST_CASE("Transform, rotation times its inverse is within 8u of the identity", "[transform]") {
  // R⁻¹ = Rᵀ exactly, so off-diagonal entries are c·s − s·c = 0 exactly; the diagonal is
  // fl(c² + s²) with c, s within one ulp of cos θ, sin θ (glibc's documented bound, ≤ 2u relative):
  // |c² + s² − 1| ≤ 2·2u (inputs) + 3u (two products and a sum) < 8u.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-10, 10);
  for (int i = 0; i < 1000; ++i) {
    const double theta = angle(rng);
    for (const Transform& t : {Transform::rotate_x(theta), Transform::rotate_y(theta),
                               Transform::rotate_z(theta)}) {
      CAPTURE(theta);
      REQUIRE(t.object_from_world() == t.world_from_object().transpose());
      REQUIRE(max_abs_error(t.world_from_object() * t.object_from_world(), Matrix::Identity()) <
              8 * k_u);
      REQUIRE(t.kind() == TransformKind::rigid);
    }
  }
}

TEST_CASE("Transform, rotations in degrees are exact at quarter turns", "[transform]") {
  for (int k = -8; k <= 8; ++k) {
    const Transform t = Transform::rotate_z_degrees(90.0 * k);
    const Matrix m = t.world_from_object();
    const double c = std::array<double, 4>{1, 0, -1, 0}[static_cast<std::size_t>((k % 4 + 4) % 4)];
    const double s = std::array<double, 4>{0, 1, 0, -1}[static_cast<std::size_t>((k % 4 + 4) % 4)];
    CAPTURE(k);
    REQUIRE(m == rotation_matrix(2, c, s));
  }
  // Away from quarter turns: 30·fl(π/180) carries two roundings, a relative argument error of
  // at most 2u, which moves sin(π/6) by at most (π/6)·cos(π/6)·2u ≈ 0.91u and cos(π/6) by at
  // most (π/6)·sin(π/6)·2u ≈ 0.53u; glibc's sin and cos add at most one ulp (2u relative):
  // |s − 1/2| ≤ 0.91u + u < 2u and |c − √3/2| ≤ 0.53u + 1.74u < 3u (√3/2 in double adds u/2).
  const Matrix a = Transform::rotate_x_degrees(30).world_from_object();
  REQUIRE(std::abs(a(2, 1) - 0.5) <= 2 * k_u);
  REQUIRE(std::abs(a(1, 1) - std::sqrt(3.0) / 2) <= 3.5 * k_u);
}

TEST_CASE("Transform, the seed order composes as Tr·Rz·Ry·Rx·Sc with inverse Sc⁻¹·Rx⁻¹·Ry⁻¹·Rz⁻¹·Tr⁻¹",
          "[transform]") {
  const double ax = 0.3, ay = -1.1, az = 2.5;
  const Eigen::Vector3d s(3, 0.5, 7), offset(1, -2, 40);
  const Transform m = Transform::translate(offset) * Transform::rotate_z(az) *
                      Transform::rotate_y(ay) * Transform::rotate_x(ax) * Transform::scale(s);

  Matrix tr = Matrix::Identity(), tr_inv = Matrix::Identity(), sc = Matrix::Identity(),
         sc_inv = Matrix::Identity();
  tr.topRightCorner<3, 1>() = offset;
  tr_inv.topRightCorner<3, 1>() = -offset;
  sc.diagonal().head<3>() = s;
  sc_inv.diagonal().head<3>() = s.cwiseInverse();
  const Matrix rx = rotation_matrix(0, std::cos(ax), std::sin(ax));
  const Matrix ry = rotation_matrix(1, std::cos(ay), std::sin(ay));
  const Matrix rz = rotation_matrix(2, std::cos(az), std::sin(az));

  // C++'s * associates to the left, ((((Tr·Rz)·Ry)·Rx)·Sc), and each step multiplies the
  // inverses in the opposite order: Sc⁻¹·(Rx⁻¹·(Ry⁻¹·(Rz⁻¹·Tr⁻¹))). Same products in the same
  // association: bit-identical.
  REQUIRE(m.world_from_object() == Matrix(Matrix(Matrix(Matrix(tr * rz) * ry) * rx) * sc));
  REQUIRE(m.object_from_world() ==
          Matrix(sc_inv * Matrix(Matrix(rx.transpose()) *
                                 Matrix(Matrix(ry.transpose()) * Matrix(Matrix(rz.transpose()) * tr_inv)))));
  REQUIRE(m.kind() == TransformKind::affine);

  // M·M⁻¹ is a product of ten 4x4 matrices whose entries carry at most 2u each (cos, sin, 1/x);
  // Higham's Lemma 3.5 applied to the chain bounds the error by gamma(10·4 + 10·2) · |factors|.
  const Matrix magnitude = tr.cwiseAbs() * rz.cwiseAbs() * ry.cwiseAbs() * rx.cwiseAbs() *
                           sc.cwiseAbs() * sc_inv.cwiseAbs() * rx.cwiseAbs().transpose() *
                           ry.cwiseAbs().transpose() * rz.cwiseAbs().transpose() * tr_inv.cwiseAbs();
  const Matrix residual = (m.world_from_object() * m.object_from_world() - Matrix::Identity()).cwiseAbs();
  REQUIRE((residual.array() <= rayform::gamma(60) * magnitude.array()).all());
}

TEST_CASE("Transform, composition kinds and inverse() swapping the pair", "[transform]") {
  const Transform r = Transform::rotate_y(0.7);
  const Transform t = Transform::translate({1, 2, 3});
  REQUIRE((t * t).kind() == TransformKind::translation);
  REQUIRE((t * r).kind() == TransformKind::rigid);
  REQUIRE((Transform::scale({2, 2, 2}) * r).kind() == TransformKind::similarity);
  REQUIRE((Transform::scale({2, 2, 3}) * r).kind() == TransformKind::affine);
  REQUIRE(Transform::scale({1, 1, 1}).kind() == TransformKind::identity);
  REQUIRE(Transform::scale({-1, 1, 1}).kind() == TransformKind::rigid);
  REQUIRE((Transform() * Transform()).kind() == TransformKind::identity);
  const Transform m = t * r * Transform::scale({2, 3, 4});
  REQUIRE(m.inverse().world_from_object() == m.object_from_world());
  REQUIRE(m.inverse().object_from_world() == m.world_from_object());
  REQUIRE(m.inverse().inverse().world_from_object() == m.world_from_object());
}

TEST_CASE("Transform, builders refuse singular and non-finite input", "[transform]") {
  const double inf = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_AS(Transform::scale({1, 0, 1}), rayform::InvalidTransform);
  REQUIRE_THROWS_AS(Transform::scale({1, inf, 1}), rayform::InvalidTransform);
  REQUIRE_THROWS_AS(Transform::scale({1e-320, 1, 1}), rayform::InvalidTransform);
  REQUIRE_THROWS_AS(Transform::translate({std::nan(""), 0, 0}), rayform::InvalidTransform);
  REQUIRE_THROWS_AS(Transform::rotate_x(inf), rayform::InvalidTransform);
  REQUIRE_THROWS_AS(Transform::rotate_z_degrees(std::nan("")), rayform::InvalidTransform);
}

TEST_CASE("Transform, from_matrix refuses what is not an invertible affine map", "[transform]") {
  Matrix m = Matrix::Identity();
  m(2, 2) = 0;
  REQUIRE_THROWS_WITH(Transform::from_matrix(m), Catch::Contains("singular"));
  m = Matrix::Identity();
  m(3, 0) = 1e-300;
  REQUIRE_THROWS_WITH(Transform::from_matrix(m), Catch::Contains("bottom row"));
  m = Matrix::Identity();
  m(0, 1) = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_WITH(Transform::from_matrix(m), Catch::Contains("non-finite"));
  // Rank one in exact arithmetic; the determinant is not exactly zero in double.
  m = Matrix::Identity();
  m.topLeftCorner<3, 3>() << 1, 2, 3, 2, 4, 6.000000000000001, 3, 6, 9;
  REQUIRE_THROWS_WITH(Transform::from_matrix(m), Catch::Contains("singular"));
  // κ∞ = 1e14 > 2^43 is refused; κ∞ = 1e12 < 2^43 is accepted.
  m = Matrix::Identity();
  m(2, 2) = 1e-14;
  REQUIRE_THROWS_WITH(Transform::from_matrix(m), Catch::Contains("numerically singular"));
  m(2, 2) = 1e-12;
  REQUIRE_NOTHROW(Transform::from_matrix(m));
}

TEST_CASE("Transform, from_matrix inverts accurately and classifies", "[transform]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> entry(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    Matrix m = Matrix::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) m(r, c) = entry(rng) * (c == 3 ? 100 : 1);
    }
    Transform t;
    try {
      t = Transform::from_matrix(m);
    } catch (const rayform::InvalidTransform&) {
      continue;  // a random matrix may be too ill-conditioned; refusal is checked above
    }
    CAPTURE(m);
    REQUIRE(inverse_residual_within_bound(m.topLeftCorner<3, 3>(),
                                          t.object_from_world().topLeftCorner<3, 3>()));
    REQUIRE(t.kind() == TransformKind::affine);
  }
  REQUIRE(Transform::from_matrix(Matrix::Identity()).kind() == TransformKind::identity);
  Matrix shifted = Matrix::Identity();
  shifted(1, 3) = 5;
  REQUIRE(Transform::from_matrix(shifted).kind() == TransformKind::translation);
  const Transform rotation = Transform::rotate_z(0.4) * Transform::rotate_x(1.3);
  REQUIRE(Transform::from_matrix(rotation.world_from_object()).kind() == TransformKind::rigid);
  const Transform similar = Transform::scale({5, 5, 5}) * rotation;
  REQUIRE(Transform::from_matrix(similar.world_from_object()).kind() == TransformKind::similarity);
}

TEST_CASE("Transform, from_matrix works at magnitudes far from 1", "[transform]") {
  // The power-of-two prescale keeps the determinant (here 1e-600 unscaled) in range.
  Matrix m = Matrix::Identity();
  m.topLeftCorner<3, 3>() << 1e-200, 2e-200, 0, 0, 3e-200, 0, 0, 0, 1e-200;
  const Transform t = Transform::from_matrix(m);
  REQUIRE(t.object_from_world().allFinite());
  REQUIRE(inverse_residual_within_bound(m.topLeftCorner<3, 3>(),
                                        t.object_from_world().topLeftCorner<3, 3>()));
}
