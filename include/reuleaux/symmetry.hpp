// Umbrella header of the symmetry room: the moment matrix, its spectrum, the lower pair, the finite-motion check and the symmetry group.
#pragma once

#include <reuleaux/symmetry/classify.hpp>
#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/symmetry/group.hpp>
#include <reuleaux/symmetry/moment_matrix.hpp>
#include <reuleaux/symmetry/spectrum.hpp>
