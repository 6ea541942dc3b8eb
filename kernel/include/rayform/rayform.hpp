// Umbrella header of the rayform kernel: everything a user needs to intersect transformed shapes.
#pragma once

#include "rayform/accurate.hpp"
#include "rayform/hit.hpp"
#include "rayform/instance.hpp"
#include "rayform/numeric.hpp"
#include "rayform/ray.hpp"
#include "rayform/shapes/box.hpp"
#include "rayform/shapes/cone.hpp"
#include "rayform/shapes/cylinder.hpp"
#include "rayform/shapes/disk.hpp"
#include "rayform/shapes/mesh.hpp"
#include "rayform/shapes/plane.hpp"
#include "rayform/shapes/sphere.hpp"
#include "rayform/transform.hpp"
#include "rayform/version.hpp"

/// Ray/transformed-primitive intersection: transforms (Transform), canonical primitives
/// (Sphere, Plane, Disk, Box, Cylinder, Cone, Mesh) placed by them (Instance), and the queries
/// in three modes — intersect/occluded (fast), intersect_accurate, intersect_certified.
namespace rayform {}
