// Umbrella header of the kinematics room: serial chains as products of exponentials, IK, and the robot parsers.
#pragma once

#include <reuleaux/kinematics/chain.hpp>
#include <reuleaux/kinematics/ik_ipopt.hpp>
#include <reuleaux/kinematics/parsers/chain_json.hpp>
#include <reuleaux/kinematics/parsers/robot.hpp>
#include <reuleaux/kinematics/parsers/urdf.hpp>
