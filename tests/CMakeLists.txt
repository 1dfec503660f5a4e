file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rendezvous_tests test_main.cpp ${test_sources})
target_link_libraries(rendezvous_tests PRIVATE rendezvous_deployment doctest::doctest
                                               yaml-cpp opencv)
target_compile_definitions(rendezvous_tests PRIVATE
  RENDEZVOUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RENDEZVOUS_BINARY="$<TARGET_FILE:rendezvous>"
  RENDEZVOUS_DDS_PROBE="$<TARGET_FILE:dds_probe>")
add_dependencies(rendezvous_tests rendezvous dds_probe)

# An independent DDS participant for the deployment tests.
add_executable(dds_probe dds_probe.cpp)
target_link_libraries(dds_probe PRIVATE rendezvous_ros2_dds ZLIB::ZLIB)

include(doctest)
# A case that cannot run here exits with 77 under ctest: shown as skipped (tests/skip.h).
doctest_discover_tests(rendezvous_tests PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT RENDEZVOUS_SKIP_EXIT_CODE=77)
add_test(NAME test_names_have_no_semicolon
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_names_check.sh $<TARGET_FILE:rendezvous_tests>)

# Fuzz targets (tests/fuzz/): each replays its checked-in corpus as a test;
# scripts/fuzz.sh builds them with clang's libFuzzer (RENDEZVOUS_FUZZ=ON) and
# grows the corpus.
foreach(target config ros_map map_wire)
  if(RENDEZVOUS_FUZZ)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp fuzz/replay_main.cpp)
  endif()
  target_link_libraries(fuzz_${target} PRIVATE rendezvous_simulator rendezvous_transport)
  add_test(NAME fuzz_corpus_${target} COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
endforeach()
