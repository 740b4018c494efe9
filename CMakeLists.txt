cmake_minimum_required(VERSION 3.25)
project(Geppetto VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Release keeps assertions: they guard programmer misuse in the kernel and cost little.
set(CMAKE_CXX_FLAGS_RELEASE "-O2")

option(GEPPETTO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (clang)" OFF)
option(GEPPETTO_FUZZ "Build libFuzzer targets (needs clang and GEPPETTO_SANITIZE)" OFF)
option(GEPPETTO_GUI "Build the GLFW/ImGui viewer and the OSMesa renderer" ON)
if(GEPPETTO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # Checks too slow for the optimised build (which keeps its ordinary asserts), run by the whole
  # suite in this one (src/world/world.h: perception's centres equal the objects' own).
  add_compile_definitions(GEPPETTO_EXPENSIVE_CHECKS)
  # Lets the slowest statistical tests run a smaller size here (their statistics are the optimised
  # build's to check).
  add_compile_definitions(GEPPETTO_SANITIZED)
  add_link_options(-fsanitize=address,undefined)
  if(GEPPETTO_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
if(GEPPETTO_GUI)
  find_package(glfw3 3.3 REQUIRED)
  pkg_check_modules(IMGUI  REQUIRED IMPORTED_TARGET imgui)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
endif()

# Recast/Detour ships no CMake config: make imported targets of our own.
find_path(RECAST_INCLUDE_DIR recastnavigation/Recast.h REQUIRED)
foreach(lib Recast Detour DetourCrowd)
  find_library(${lib}_LIBRARY ${lib} REQUIRED)
  add_library(Recast::${lib} UNKNOWN IMPORTED)
  set_target_properties(Recast::${lib} PROPERTIES IMPORTED_LOCATION ${${lib}_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${RECAST_INCLUDE_DIR}/recastnavigation)
endforeach()

add_compile_options(-Wall -Wextra)
add_compile_definitions(GLM_ENABLE_EXPERIMENTAL GEPPETTO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

enable_testing()
add_subdirectory(src)
add_subdirectory(tests)
