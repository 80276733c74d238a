// Serial chains as products of exponentials: forward kinematics, Jacobians, inverse kinematics
// (damped Newton, the screw path, and Ipopt with joint limits).
#pragma once

#include <reuleaux/kinematics/chain.hpp>
#include <reuleaux/kinematics/ik_ipopt.hpp>
