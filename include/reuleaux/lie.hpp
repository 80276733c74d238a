// Umbrella header of the lie room: SO(3), SE(3), twists, screws, dexp, and motions in words.
#pragma once

#include <reuleaux/lie/describe.hpp>
#include <reuleaux/lie/dexp.hpp>
#include <reuleaux/lie/screw.hpp>
#include <reuleaux/lie/se3.hpp>
#include <reuleaux/lie/so3.hpp>
