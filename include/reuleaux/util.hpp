// Umbrella header of the util room: bytes and text.
#pragma once

#include <reuleaux/util/text.hpp>
