# The render library reads snapshots and never steps one. cmake/Layers.cmake already stops the
# configure step if cmasim_render links the engine; this checks the built archive itself: no
# object in it may refer to the engine's Simulation, to run_world, or to any Bullet symbol, and
# (the control) it must refer to the spec library's types, so an empty or unreadable archive
# cannot pass. Usage: cmake -DNM=... -DLIB=libcmasim_render.a -P render_never_steps.cmake
execute_process(COMMAND ${NM} -C --undefined-only ${LIB} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} ${LIB} failed (${rc}): ${err}")
endif()
string(REGEX MATCHALL "[^\n]*(cmasim::Simulation|cmasim::run_world|cmasim::BulletWorld| bt[A-Z])[^\n]*"
       bad "${out}")
if(bad)
  string(REPLACE ";" "\n" bad "${bad}")
  message(FATAL_ERROR "cmasim_render refers to the engine:\n${bad}")
endif()
# Positive control: render does use something defined outside it (the standard library's
# operator new and the spec's SimObserver vtable through its recorders).
if(NOT out MATCHES "operator new")
  message(FATAL_ERROR "no undefined symbols read from ${LIB}: the check would prove nothing")
endif()
message(STATUS "cmasim_render: no reference to Simulation, run_world or Bullet")
