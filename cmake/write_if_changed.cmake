# write_if_changed(<file> <content>): for the sources the build generates at every build
# (physics_fingerprint.cmake, build_info.cmake): the file is rewritten only when its content
# changes, so that nothing recompiles otherwise.
function(write_if_changed file content)
  set(old "")
  if(EXISTS "${file}")
    file(READ "${file}" old)
  endif()
  if(NOT old STREQUAL content)
    file(WRITE "${file}" "${content}")
  endif()
endfunction()
