# The wind tunnel's video pipeline (video_bursts.hpp): a library for the cases and the tests, and
# the command build/bin/video_bursts for a user's frames. Not in the core: it reads images, not
# grains, and its edits change no run's physics fingerprint.
add_library(saltation_video frames.cpp bursts.cpp)
target_include_directories(saltation_video PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(saltation_video PUBLIC saltation_core)
add_executable(video_bursts video_bursts_main.cpp)
target_link_libraries(video_bursts PRIVATE saltation_video CLI11::CLI11)
set_target_properties(video_bursts PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS video_bursts)
