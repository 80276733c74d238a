// The Lie group core, header-only and templated on the scalar: SO(3) and SE(3) with exp and log,
// twists and wrenches (ω first), the adjoint, screws (axis, pitch, Chasles), and the derivative
// of the exponential with its inverse.
#pragma once

#include <reuleaux/lie/dexp.hpp>
#include <reuleaux/lie/screw.hpp>
#include <reuleaux/lie/se3.hpp>
#include <reuleaux/lie/so3.hpp>
