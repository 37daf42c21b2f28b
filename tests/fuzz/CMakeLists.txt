# libFuzzer harnesses (clang only): cmake -DGEOGRASP_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++
# -DCMAKE_C_COMPILER=clang; scripts/fuzz.sh does this and runs them.
foreach(target pcd ply config reference grasp lzf truth manifest pointcloud2 rosbag)
  add_executable(fuzz_${target} harness.cpp targets.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE GEOGRASP_FUZZ_TARGET=${target})
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/lib)
  target_link_libraries(fuzz_${target} PRIVATE geograsp geograsp_eval geograsp_synth liblzf::liblzf)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
