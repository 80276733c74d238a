// Umbrella header of the io room: files in and out (the extension table, the strict readers, assimp's scene reader in its sandbox, the writers).
#pragma once

#include <reuleaux/io/errors.hpp>
#include <reuleaux/io/file_types.hpp>
#include <reuleaux/io/formats.hpp>
#include <reuleaux/io/mesh_file.hpp>
#include <reuleaux/io/sandbox.hpp>
#include <reuleaux/io/write.hpp>
