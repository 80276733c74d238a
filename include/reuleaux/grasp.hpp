// Frictionless grasps: Ferrari–Canny quality and synthesis, the exact form-closure certificate
// (CGAL), and continuous refinement on the surface (Ipopt).
#pragma once

#include <reuleaux/grasp/certificate.hpp>
#include <reuleaux/grasp/grasp.hpp>
#include <reuleaux/grasp/refine.hpp>
