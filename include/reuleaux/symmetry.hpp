// Umbrella header of the symmetry room: the moment matrix, its spectrum, the lower pair and the finite-motion check.
#pragma once

#include <reuleaux/symmetry/classify.hpp>
#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/symmetry/moment_matrix.hpp>
#include <reuleaux/symmetry/spectrum.hpp>
