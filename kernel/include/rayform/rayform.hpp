// Umbrella header of the rayform kernel: everything a user needs to intersect transformed shapes.
#pragma once

#include "rayform/hit.hpp"
#include "rayform/instance.hpp"
#include "rayform/numeric.hpp"
#include "rayform/ray.hpp"
#include "rayform/shapes/sphere.hpp"
#include "rayform/transform.hpp"
