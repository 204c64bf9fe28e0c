cmake_minimum_required(VERSION 3.20)
project(cavopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CAVOPT_BUILD_TESTS "Build the test suite" ON)
option(CAVOPT_BUILD_BENCH "Build the benchmark program" ON)

# All dependencies come from Debian 12 packages (scripts/install-deps.sh).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(EIGEN REQUIRED IMPORTED_TARGET eigen3)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
find_package(NLopt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(toml11 REQUIRED)

# `cmake --install build --prefix P`: the program in P/bin (its workers are
# `cavopt worker`, the same program), the report's plotting library in
# P/share/cavopt, found from the program's own path.
include(GNUInstallDirs)
file(RELATIVE_PATH CAVOPT_ASSETS_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_DATADIR}/cavopt")

# Our own code is warning-free; third-party headers are included as SYSTEM.
set(CAVOPT_WARNINGS -Wall -Wextra -Werror)

add_subdirectory(kkt)
add_subdirectory(design)
add_subdirectory(core)
add_subdirectory(case)
add_subdirectory(results_schema)
add_subdirectory(sweep)
add_subdirectory(report)
add_subdirectory(cli)

if(CAVOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAVOPT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
