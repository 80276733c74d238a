// Umbrella header of the store room: the results table and SHA-256.
#pragma once

#include <reuleaux/store/sha256.hpp>
#include <reuleaux/store/plan.hpp>
#include <reuleaux/store/store.hpp>
