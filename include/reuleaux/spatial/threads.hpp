// How many threads the library's parallel loops (normals, neighbour queries, ray casting, contact
// queries; OpenMP) use in this process.
#pragma once

namespace reuleaux::spatial {

/// Sets the count for the calling process: n > 0 threads, or 0 for one per core (the default).
/// `reuleaux batch --jobs J` gives each of its J worker processes cores / J, so that the workers
/// do not oversubscribe the machine.
void set_threads(int n);
/// The count in effect (≥ 1).
int threads();

}  // namespace reuleaux::spatial
