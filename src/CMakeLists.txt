# One static library per layer; each folder's sources are globbed so that work in one folder
# never needs an edit here. Layers, bottom up:
#   gp_kernel    src/comms, src/agents/*.cpp    comms, bundles, agents, timeline, keyed random numbers
#   gp_world     src/world/**                   objects, meshes, spatial index, scene files, vision
#   gp_mannequin src/mannequin/**               skeleton, clips, BVH, IK, eyes, body mesh, export
#   gp_behaviour src/agents/<family>/**         attention, walking, competences, the simulation
#   gp_render    src/gui/render/**              OpenGL renderer (window or OSMesa); knows no GLFW
#   gp_gui       src/gui/*.cpp                  the GLFW + ImGui authoring application
#   geppetto     src/cli/**                     the command: one file per subcommand
function(gp_library name)
  cmake_parse_arguments(GP "" "" "GLOBS;DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${GP_GLOBS})
  if(NOT srcs)
    set(srcs ${CMAKE_CURRENT_SOURCE_DIR}/empty.cpp)
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${GP_DEPS})
endfunction()

file(GLOB kernel_srcs CONFIGURE_DEPENDS comms/*.cpp agents/*.cpp)
add_library(gp_kernel STATIC ${kernel_srcs})
target_include_directories(gp_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gp_kernel PUBLIC glm::glm nlohmann_json::nlohmann_json)

gp_library(gp_mannequin GLOBS mannequin/*.cpp DEPS gp_kernel OpenMeshCore TinyGLTF::TinyGLTF)
gp_library(gp_world GLOBS world/*.cpp DEPS gp_kernel gp_mannequin OpenMeshCore TinyGLTF::TinyGLTF embree)
file(GLOB_RECURSE behaviour_srcs CONFIGURE_DEPENDS agents/*/*.cpp)
if(NOT behaviour_srcs)
  set(behaviour_srcs ${CMAKE_CURRENT_SOURCE_DIR}/empty.cpp)
endif()
add_library(gp_behaviour STATIC ${behaviour_srcs})
target_link_libraries(gp_behaviour PUBLIC gp_world gp_mannequin Recast::Recast Recast::Detour Recast::DetourCrowd)

set(app_deps gp_behaviour CLI11::CLI11)
if(GEPPETTO_GUI)
  gp_library(gp_render GLOBS gui/render/*.cpp DEPS gp_behaviour PkgConfig::OSMESA PkgConfig::STB ${CMAKE_DL_LIBS})
  file(GLOB gui_srcs CONFIGURE_DEPENDS gui/*.cpp)
  if(NOT gui_srcs)
    set(gui_srcs ${CMAKE_CURRENT_SOURCE_DIR}/empty.cpp)
  endif()
  add_library(gp_gui STATIC ${gui_srcs})
  target_link_libraries(gp_gui PUBLIC gp_render glfw PkgConfig::IMGUI)
  list(APPEND app_deps gp_gui)
endif()

file(GLOB_RECURSE cli_srcs CONFIGURE_DEPENDS cli/*.cpp)
add_executable(geppetto ${cli_srcs})
target_link_libraries(geppetto PRIVATE ${app_deps})
if(GEPPETTO_GUI)
  target_compile_definitions(geppetto PRIVATE GEPPETTO_HAVE_GUI=1)
endif()
