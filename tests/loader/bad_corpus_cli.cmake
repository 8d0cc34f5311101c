# Runs `cmasim validate FILE` and `cmasim run FILE --out DIR` on every tests/data/bad/*.yaml.
# Each must exit with code 2 within 30 s, print `FILE:LINE:COL: error:` on stderr (FILE is a
# model file for errors inside one, with a `note:` at the world), and `run`
# must leave no output directory behind. Usage: cmake -DCMASIM=... -DBAD_DIR=... -DOUT_DIR=...
file(GLOB files ${BAD_DIR}/*.yaml)
list(LENGTH files n)
if(n LESS 80)
  message(FATAL_ERROR "only ${n} bad worlds in ${BAD_DIR}")
endif()
set(failures 0)
file(REMOVE_RECURSE ${OUT_DIR})
# validate takes them all at once (one process); each file must still get its own located error.
execute_process(COMMAND ${CMASIM} validate ${files} RESULT_VARIABLE rc ERROR_VARIABLE err
                OUTPUT_QUIET TIMEOUT 120)
if(NOT rc EQUAL 2)
  message(SEND_ERROR "cmasim validate (all bad worlds): exit ${rc}, expected 2")
  math(EXPR failures "${failures} + 1")
endif()
# An error in a model file the world names is reported in that file, with a note at the world.
string(REGEX MATCHALL "[^\n]+:[0-9]+:[0-9]+: (error|note): " located_lines "${err}")
foreach(f IN LISTS files)
  set(found FALSE)
  foreach(l IN LISTS located_lines)
    string(FIND "${l}" "${f}:" at)
    if(at EQUAL 0)
      set(found TRUE)
    endif()
  endforeach()
  if(NOT found)
    message(SEND_ERROR "cmasim validate: no file:line:col: error: (or note:) line for ${f}")
    math(EXPR failures "${failures} + 1")
  endif()
endforeach()
# run: one process per file.
foreach(f IN LISTS files)
  get_filename_component(name ${f} NAME)
  execute_process(COMMAND ${CMASIM} run ${f} --out ${OUT_DIR}/${name} RESULT_VARIABLE rc
                  ERROR_VARIABLE err OUTPUT_QUIET TIMEOUT 30)
  string(REGEX MATCH "(^|\n)[^\n]*:[0-9]+:[0-9]+: error: " located "${err}")
  if(NOT rc EQUAL 2 OR NOT located)
    message(SEND_ERROR "cmasim run ${name}: exit ${rc}, expected 2 and a "
                       "file:line:col: error: line; stderr:\n${err}")
    math(EXPR failures "${failures} + 1")
  endif()
  if(EXISTS ${OUT_DIR}/${name})
    message(SEND_ERROR "cmasim run ${name} wrote ${OUT_DIR}/${name}")
    math(EXPR failures "${failures} + 1")
  endif()
endforeach()
if(failures GREATER 0)
  message(FATAL_ERROR "${failures} of ${n} bad worlds misbehaved")
endif()
message(STATUS "${n} bad worlds: each exits 2 with a located error from validate and run")
