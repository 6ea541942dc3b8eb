// Embree 3 as a peer (see embree_peer.hpp).
#include "embree_peer.hpp"

#include <embree3/rtcore.h>

#include <array>
#include <limits>
#include <stdexcept>

namespace rayform::cases {
namespace {

/// One device for the process. Its default configuration: "threads=1" would cap the whole
/// process's oneTBB at one thread (Debian's Embree schedules with TBB), which serialised
/// rayform's own parallel batches; rtcIntersect1 runs on the calling thread either way.
RTCDevice device() {
  static const RTCDevice d = [] {
    const RTCDevice created = rtcNewDevice(nullptr);
    if (!created) throw std::runtime_error("Embree: rtcNewDevice failed");
    return created;
  }();
  return d;
}

void add_triangles(RTCScene scene, const std::vector<Eigen::Vector3d>& vertices, const std::vector<Mesh::Face>& faces) {
  const RTCGeometry g = rtcNewGeometry(device(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + static_cast<std::size_t>(k)] = static_cast<float>(vertices[i][k]);
  }
  auto* f = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), faces.size()));
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) f[3 * i + k] = faces[i][k];
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
}

/// A point primitive (sphere or oriented disc) of radius 1 at the origin.
void add_point(RTCScene scene, RTCGeometryType type) {
  const RTCGeometry g = rtcNewGeometry(device(), type);
  auto* p = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
  p[0] = p[1] = p[2] = 0;
  p[3] = 1;
  if (type == RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT) {
    auto* n = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 1));
    n[0] = n[1] = 0;
    n[2] = 1;
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
}

/// The cube [-1, 1]³ as 12 triangles wound counter-clockwise seen from outside.
void add_box(RTCScene scene) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  const std::vector<Mesh::Face> faces{{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                      {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  add_triangles(scene, v, faces);
}

/// Embree 3 asserts (and aborts the process, as Debian builds it) on a ray whose origin or
/// direction has a component beyond 1.844·10^18 in float (its FLT_LARGE), in world space or
/// in the instance's space, or whose tnear < 0 or tnear > tfar: such rays, and transforms with
/// entries beyond that, are refused (with a margin of 2 for the float transform's rounding).
/// Small numbers are refused too: in float they flush toward zero (a zero direction, a singular
/// instance matrix whose float inverse overflows), which Embree asserts on just the same.
constexpr double k_embree_large = 1.844e18, k_embree_small = 1e-12;

/// Every component 0 or within [small, large] in magnitude.
bool in_embree_range(const Eigen::Vector3d& v, double small, double large) {
  return ((v.array() == 0) || ((v.cwiseAbs().array() >= small) && (v.cwiseAbs().array() <= large))).all();
}

bool embree_accepts(const Ray& ray) {
  const float t_min = static_cast<float>(ray.t_min), t_max = static_cast<float>(ray.t_max);
  return in_embree_range(ray.origin, 1e-30, k_embree_large) && in_embree_range(ray.direction, 1e-30, k_embree_large) &&
         !ray.direction.isZero(0) && t_min >= 0 && t_min <= t_max;
}

RTCRay embree_ray(const Ray& ray) {
  if (!embree_accepts(ray)) throw CaseError("the ray is outside Embree's range (|coordinates| ≤ 1.8e18, 0 ≤ t_min ≤ t_max)");
  RTCRay r{};
  r.org_x = static_cast<float>(ray.origin.x());
  r.org_y = static_cast<float>(ray.origin.y());
  r.org_z = static_cast<float>(ray.origin.z());
  r.dir_x = static_cast<float>(ray.direction.x());
  r.dir_y = static_cast<float>(ray.direction.y());
  r.dir_z = static_cast<float>(ray.direction.z());
  r.tnear = static_cast<float>(ray.t_min);
  r.tfar = static_cast<float>(ray.t_max);
  r.mask = std::numeric_limits<unsigned>::max();
  return r;
}

/// The child scene with the canonical object of `shape`.
RTCScene child_scene(const AnyShape& shape) {
  const RTCScene child = rtcNewScene(device());
  if (std::holds_alternative<Sphere>(shape)) add_point(child, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  if (std::holds_alternative<Disk>(shape)) add_point(child, RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT);
  if (std::holds_alternative<Box>(shape)) add_box(child);
  if (const auto* mesh = std::get_if<Mesh>(&shape)) add_triangles(child, mesh->vertices(), mesh->faces());
  rtcCommitScene(child);
  return child;
}

/// Attaches an instance of `child` placed by `transform` (as floats) to `top`.
void attach_instance(RTCScene top, RTCScene child, const Transform& transform) {
  const RTCGeometry instance = rtcNewGeometry(device(), RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(instance, child);
  std::array<float, 12> columns{};  // 3x4 column major: the linear part's columns, then the translation
  const Eigen::Matrix4d& f = transform.world_from_object();
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 3; ++i) columns[static_cast<std::size_t>(3 * j + i)] = static_cast<float>(f(i, j));
  }
  rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, columns.data());
  rtcCommitGeometry(instance);
  rtcAttachGeometry(top, instance);
  rtcReleaseGeometry(instance);
}

/// Embree's hit in double: t, o + t·v, its object-space Ng through the inverse transpose.
Hit to_hit(const RTCRayHit& rh, const Ray& ray, const Transform& m) {
  const double t = rh.ray.tfar;
  // Embree reports an instance hit's Ng in the instanced (object) space; a triangle's is
  // (b − a) × (c − a), as rayform's, and its sphere and disc normals point outward and +z.
  const Eigen::Vector3d ng(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  const Eigen::Vector3d point = ray.origin + t * ray.direction;
  const Eigen::Vector3d object_point =
      m.object_from_world().topLeftCorner<3, 3>() * point + m.object_from_world().topRightCorner<3, 1>();
  return Hit{t, point, normal_to_world(m, ng), object_point};
}

RTCRayHit embree_ray_hit(const Ray& ray) {
  RTCRayHit rh{};
  rh.ray = embree_ray(ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace

struct EmbreeScene::State {
  RTCScene child = nullptr, top = nullptr;
  Transform transform;

  ~State() {
    if (top) rtcReleaseScene(top);
    if (child) rtcReleaseScene(child);
  }
};

bool embree_has(const AnyShape& shape) {
  return std::holds_alternative<Sphere>(shape) || std::holds_alternative<Disk>(shape) ||
         std::holds_alternative<Box>(shape) || std::holds_alternative<Mesh>(shape);
}

EmbreeScene::EmbreeScene(const AnyShape& shape, const Transform& transform) : state_(std::make_unique<State>()) {
  if (!embree_has(shape)) throw CaseError("the embree peer has no " + shape_name(shape) + " (Embree 3 has no such primitive)");
  const Eigen::Matrix4d& f = transform.world_from_object();
  for (int j = 0; j < 4; ++j) {
    if (!in_embree_range(f.col(j).head<3>(), j < 3 ? k_embree_small : 1e-30, k_embree_large)) {
      throw CaseError("the transform is outside the embree peer's float range (entries 0 or within [1e-12, 1.8e18])");
    }
  }
  State& s = *state_;
  s.transform = transform;
  s.child = child_scene(shape);
  s.top = rtcNewScene(device());
  attach_instance(s.top, s.child, transform);
  rtcCommitScene(s.top);
  if (rtcGetDeviceError(device()) != RTC_ERROR_NONE) throw CaseError("Embree could not build the scene");
}

EmbreeScene::~EmbreeScene() = default;
EmbreeScene::EmbreeScene(EmbreeScene&&) noexcept = default;
EmbreeScene& EmbreeScene::operator=(EmbreeScene&&) noexcept = default;

void EmbreeScene::check(const Ray& ray) const {
  const Ray object = to_object_space(state_->transform, ray);
  if (!in_embree_range(object.origin, 1e-30, 0.5 * k_embree_large) ||
      !in_embree_range(object.direction, 1e-30, 0.5 * k_embree_large)) {
    throw CaseError("the object-space ray is outside the embree peer's float range");
  }
}

std::optional<Hit> EmbreeScene::intersect(const Ray& ray) const {
  check(ray);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = embree_ray_hit(ray);
  rtcIntersect1(state_->top, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return to_hit(rh, ray, state_->transform);
}

bool EmbreeScene::occluded(const Ray& ray) const {
  check(ray);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r = embree_ray(ray);
  rtcOccluded1(state_->top, &context, &r);
  return r.tfar == -std::numeric_limits<float>::infinity();
}

struct EmbreeInstances::State {
  std::vector<RTCScene> children;  // one per shape type present, shared by its instances
  RTCScene top = nullptr;
  std::vector<Transform> transforms;

  ~State() {
    if (top) rtcReleaseScene(top);
    for (const RTCScene c : children) rtcReleaseScene(c);
  }
};

EmbreeInstances::EmbreeInstances(const std::vector<std::pair<AnyShape, Transform>>& objects)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.top = rtcNewScene(device());
  std::vector<RTCScene> by_type(std::variant_size_v<AnyShape>, nullptr);
  for (const auto& [shape, transform] : objects) {
    if (!embree_has(shape)) throw CaseError("the embree peer has no " + shape_name(shape));
    RTCScene& child = by_type[shape.index()];
    if (!child || std::holds_alternative<Mesh>(shape)) {  // meshes differ: a child each
      child = child_scene(shape);
      s.children.push_back(child);
    }
    attach_instance(s.top, child, transform);  // geometry IDs 0, 1, ... in order
    s.transforms.push_back(transform);
  }
  rtcCommitScene(s.top);
  if (rtcGetDeviceError(device()) != RTC_ERROR_NONE) throw CaseError("Embree could not build the scene");
}

EmbreeInstances::~EmbreeInstances() = default;

std::optional<EmbreeInstances::Found> EmbreeInstances::intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = embree_ray_hit(ray);
  rtcIntersect1(state_->top, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  const std::size_t object = rh.hit.instID[0];
  return Found{to_hit(rh, ray, state_->transforms[object]), object};
}

bool EmbreeInstances::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r = embree_ray(ray);
  rtcOccluded1(state_->top, &context, &r);
  return r.tfar == -std::numeric_limits<float>::infinity();
}

}  // namespace rayform::cases
