# store: the results table, in SQLite (always) or PostgreSQL (when libpq is found); each
# database library stays in its own file behind store.hpp.
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ IMPORTED_TARGET libpq)
add_library(reuleaux_store STATIC store.cpp plan.cpp sha256.cpp sqlite_store.cpp)
target_link_libraries(reuleaux_store PUBLIC reuleaux_schema nlohmann_json::nlohmann_json PRIVATE SQLite::SQLite3 Threads::Threads reuleaux_warnings)
if(LIBPQ_FOUND)
  # Its header only: postgres_store.cpp loads libpq when a PostgreSQL store is first opened, so
  # that the program's every start does not pay for loading it (and TLS, Kerberos and LDAP).
  target_sources(reuleaux_store PRIVATE postgres_store.cpp)
  target_include_directories(reuleaux_store PRIVATE ${LIBPQ_INCLUDE_DIRS})
  target_link_libraries(reuleaux_store PRIVATE ${CMAKE_DL_LIBS})
else()
  message(STATUS "libpq not found: stores are SQLite only (install libpq-dev for postgresql://)")
  target_sources(reuleaux_store PRIVATE no_postgres.cpp)
endif()
