# libFuzzer targets, one per loader (issue 10). Built only with GEPPETTO_FUZZ=ON and clang; the
# libraries are then compiled with -fsanitize=fuzzer-no-link (top CMakeLists.txt) so the same
# objects serve the tests and the fuzzers. scripts/test.sh runs each for a few seconds on its
# corpus (tests/fuzz/corpus/<target>/); a crash there fails CI. Every crash found becomes a
# regression test in the ordinary suite.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GEPPETTO_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()
if(NOT GEPPETTO_SANITIZE)
  message(FATAL_ERROR "GEPPETTO_FUZZ needs GEPPETTO_SANITIZE=ON")
endif()

function(gp_fuzzer name source lib)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${lib})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE ${ARGN})
  list(APPEND GP_FUZZERS ${name})
  set(GP_FUZZERS ${GP_FUZZERS} PARENT_SCOPE)
endfunction()

set(GP_FUZZERS)
gp_fuzzer(fuzz_scene fuzz_scene.cpp gp_world)
gp_fuzzer(fuzz_bvh fuzz_bvh.cpp gp_mannequin)
gp_fuzzer(fuzz_rig fuzz_rig.cpp gp_mannequin)
# One mesh target per format: the loader picks the reader by the file's extension.
gp_fuzzer(fuzz_obj fuzz_mesh.cpp gp_world GP_FUZZ_MESH_EXT=".obj")
gp_fuzzer(fuzz_off fuzz_mesh.cpp gp_world GP_FUZZ_MESH_EXT=".off")
gp_fuzzer(fuzz_ply fuzz_mesh.cpp gp_world GP_FUZZ_MESH_EXT=".ply")
gp_fuzzer(fuzz_gltf fuzz_mesh.cpp gp_world GP_FUZZ_MESH_EXT=".gltf")
gp_fuzzer(fuzz_glb fuzz_mesh.cpp gp_world GP_FUZZ_MESH_EXT=".glb")
# The competence JSON loader (issue 7).
gp_fuzzer(fuzz_competence competence_fuzz.cpp gp_behaviour)
add_custom_target(fuzzers DEPENDS ${GP_FUZZERS})
