# libFuzzer targets (configure with -DMTP_BUILD_FUZZERS=ON and clang, see the "fuzz" preset).
# Run e.g. `build-fuzz/tests/fuzz/fuzz_setup_parser -max_total_time=300 corpus/`.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "MTP_BUILD_FUZZERS needs clang; fuzz targets skipped")
  return()
endif()

function(mtp_add_fuzzer name source)
  add_executable(${name} ${source})
  # The whole build is instrumented (top-level CMakeLists.txt); this adds libFuzzer's main.
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  mtp_target_defaults(${name})
endfunction()

mtp_add_fuzzer(fuzz_setup_parser SetupParserFuzzer.cpp mtp::io)
# Seed corpus: corpus/profile_codec/ (copy it to a scratch folder: libFuzzer adds to the first one).
mtp_add_fuzzer(fuzz_profile_codec ProfileCodecFuzzer.cpp mtp::io)
# Seed corpora: corpus/path_parser/ (first byte 'c' = CSV, else G-code), corpus/run_file_reader/.
mtp_add_fuzzer(fuzz_path_parser PathParserFuzzer.cpp mtp::command)
mtp_add_fuzzer(fuzz_run_file_reader RunFileReaderFuzzer.cpp mtp::io)
if(TARGET mtp_vision AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/EstimatorFrameFuzzer.cpp)
  mtp_add_fuzzer(fuzz_estimator_image EstimatorImageFuzzer.cpp mtp::vision opencv_imgcodecs)
  mtp_add_fuzzer(fuzz_estimator_frame EstimatorFrameFuzzer.cpp mtp::vision)
endif()
