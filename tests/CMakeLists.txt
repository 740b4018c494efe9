include(GoogleTest)
# One test executable per layer: tests/<layer>/*.cpp -> test_<layer>.
set(layer_libs kernel gp_kernel world gp_world mannequin gp_mannequin behaviour gp_behaviour
    render gp_render gui gp_gui cli gp_behaviour)
list(LENGTH layer_libs n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET layer_libs ${i} layer)
  list(GET layer_libs ${j} lib)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(srcs AND TARGET ${lib})
    add_executable(test_${layer} ${srcs})
    target_link_libraries(test_${layer} PRIVATE ${lib} GTest::gtest_main GTest::gmock)
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "GEPPETTO_SHARED=${CMAKE_SOURCE_DIR}/../shared")
  endif()
endforeach()

# Benchmarks (Google Benchmark): not part of the timed suite; `geppetto bench` runs them.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
# Not in the sanitizer build, which never runs them (CI time).
if(bench_srcs AND NOT GEPPETTO_SANITIZE)
  add_executable(geppetto_bench ${bench_srcs})
  target_link_libraries(geppetto_bench PRIVATE gp_behaviour benchmark::benchmark_main)
  target_include_directories(geppetto_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Each benchmark file has its own small helpers of the same names (smoke, Probe, crowd): they
  # are compiled one by one even in a unity build.
  set_target_properties(geppetto_bench PROPERTIES UNITY_BUILD OFF)
  if(TARGET gp_gui)
    # The responsiveness benchmark drives the viewer's model (no window) in both compute modes.
    target_link_libraries(geppetto_bench PRIVATE gp_gui)
    target_compile_definitions(geppetto_bench PRIVATE GEPPETTO_HAVE_GUI_MODEL=1)
  endif()
  # Smoke run: every benchmark once, so a broken benchmark fails the suite.
  add_test(NAME bench_smoke COMMAND geppetto_bench --benchmark_min_time=0 --benchmark_repetitions=1)
  set_tests_properties(bench_smoke PROPERTIES ENVIRONMENT "GEPPETTO_BENCH_SMOKE=1;GEPPETTO_SHARED=${CMAKE_SOURCE_DIR}/../shared")
endif()

# libFuzzer targets for every loader (clang + GEPPETTO_SANITIZE only): tests/fuzz/CMakeLists.txt.
if(GEPPETTO_FUZZ)
  add_subdirectory(fuzz)
endif()

# test_cli runs the real command: it needs the binary built and its path.
if(TARGET test_cli)
  add_dependencies(test_cli geppetto)
  target_compile_definitions(test_cli PRIVATE GEPPETTO_BINARY="$<TARGET_FILE:geppetto>")
endif()

# End-to-end GUI tests: the real `geppetto view` under Xvfb driven by xdotool (77 = skipped).
file(GLOB e2e_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/e2e_*.sh)
if(TARGET geppetto AND GEPPETTO_GUI)
  foreach(script ${e2e_scripts})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME ${name} COMMAND ${script} $<TARGET_FILE:geppetto> ${CMAKE_CURRENT_BINARY_DIR}/${name})
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 RUN_SERIAL TRUE)
  endforeach()
endif()
