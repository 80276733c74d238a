// Stands in for postgres_store.cpp when libpq was not found at configure time.
#include "backend.hpp"

#include <stdexcept>

namespace reuleaux::store::detail {

std::unique_ptr<Store> open_postgres(const std::string& uri, Access) {
  throw std::runtime_error(uri.substr(0, uri.find("://") + 3) + "…: this build has no PostgreSQL support (install libpq-dev and build again)");
}

}  // namespace reuleaux::store::detail
