// Umbrella header of the visibility room: what cameras see of a part and which motions they cannot see.
#pragma once

#include <reuleaux/visibility/visibility.hpp>
