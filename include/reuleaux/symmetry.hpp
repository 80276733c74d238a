// The symmetry engine, stage by stage: moment matrix → spectrum → classification → decision with
// the finite-motion check.
#pragma once

#include <reuleaux/symmetry/classify.hpp>
#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/symmetry/moment_matrix.hpp>
#include <reuleaux/symmetry/spectrum.hpp>
