# The libFuzzer build (VSD_FUZZ=ON, clang): one binary, vsd_fuzz, called as fuzz_NAME for target
# NAME (targets.cpp); every folder corpus/NAME is a target's seeds and gets a short ctest run.
add_executable(vsd_fuzz libfuzzer_main.cpp targets.cpp)
target_link_libraries(vsd_fuzz PRIVATE vsd_internal vsd_warnings)
target_link_options(vsd_fuzz PRIVATE -fsanitize=fuzzer)

set(VSD_FUZZ_SECONDS 5 CACHE STRING "Seconds each target mutates in the ctest short run")
file(GLOB corpora LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*)
foreach(corpus IN LISTS corpora)
  get_filename_component(name ${corpus} NAME)
  add_custom_command(TARGET vsd_fuzz POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E create_symlink vsd_fuzz $<TARGET_FILE_DIR:vsd_fuzz>/fuzz_${name})
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE_DIR:vsd_fuzz> ${name}
                   ${VSD_FUZZ_SECONDS} ${CMAKE_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz)
endforeach()
