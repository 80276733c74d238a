// Umbrella header of the assembly room: parts in contact and the joints they form.
#pragma once

#include <reuleaux/assembly/contact.hpp>
#include <reuleaux/assembly/joints.hpp>
