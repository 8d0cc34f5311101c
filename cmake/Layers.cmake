# The layers, checked when the build is configured: a target that links (directly or through
# another library) something its layer must not see fails `cmake` with FATAL_ERROR.
#
#   outdir (the output folder: POSIX and the standard library only)  <-  spec, render, recording
#   planner (Eigen only)  <-  verify
#   planner  <-  spec (WorldSpec, SimState, loader: yaml-cpp, assimp)  <-  render (OSMesa)
#                spec  <-  engine (Simulation, Bullet, control)  <-  recording  <-  stress  <-  cli
#   recording, render  <-  export (MCAP, TUM)  <-  web (replay page);  batch (processes, Slurm,
#   GNU parallel: no world)  <-  sweep (also recording, render, export)  <-  cli
#   recording, render, export  <-  run_job (what `cmasim run` does)  <-  cli, python (the module)
#   spec  <-  perception (depth sensors, blob pipeline, tracker; OpenCV PRIVATE)  <-  run_job
#   perception, verify  <-  perception_figures (Figs. 11, 12)  <-  cli
#
# In particular render reaches spec and never engine: it reads snapshots and cannot step one.

# Every library `target` links, directly or transitively (PRIVATE dependencies of static
# libraries included, as the linker sees them), in `out_var`.
function(cmasim_link_closure target out_var)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(NOT TARGET ${t})
      continue()
    endif()
    get_target_property(aliased ${t} ALIASED_TARGET)
    if(aliased)
      set(t ${aliased})
    endif()
    set(deps "")
    get_target_property(type ${t} TYPE)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${t} LINK_LIBRARIES)
      if(direct)
        list(APPEND deps ${direct})
      endif()
    endif()
    get_target_property(iface ${t} INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND deps ${iface})
    endif()
    foreach(d IN LISTS deps)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" d "${d}")
      if(d MATCHES "^\\$<" OR d IN_LIST seen)
        continue()
      endif()
      list(APPEND seen ${d})
      list(APPEND todo ${d})
    endforeach()
  endwhile()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

# cmasim_forbid_links(target FORBIDDEN...): configure fails if `target` reaches any of them.
function(cmasim_forbid_links target)
  if(NOT TARGET ${target})
    return()
  endif()
  cmasim_link_closure(${target} closure)
  foreach(f IN LISTS ARGN)
    if(f IN_LIST closure)
      message(FATAL_ERROR "layer violation: ${target} links ${f} (see cmake/Layers.cmake); "
                          "${target} links: ${closure}")
    endif()
  endforeach()
endfunction()

# cmasim_allow_only_links(target ALLOWED...): configure fails if `target` reaches anything else.
function(cmasim_allow_only_links target)
  if(NOT TARGET ${target})
    return()
  endif()
  cmasim_link_closure(${target} closure)
  foreach(d IN LISTS closure)
    if(NOT d IN_LIST ARGN)
      message(FATAL_ERROR "layer violation: ${target} links ${d} (see cmake/Layers.cmake); "
                          "it may link only: ${ARGN}")
    endif()
  endforeach()
endfunction()

function(cmasim_check_layers)
  set(bullet PkgConfig::BULLET)
  cmasim_allow_only_links(cmasim_outdir)
  cmasim_allow_only_links(cmasim_planner Eigen3::Eigen)
  cmasim_forbid_links(cmasim_verify cmasim_spec cmasim_engine cmasim_recording cmasim_render
                      ${bullet})
  cmasim_forbid_links(cmasim_spec cmasim_engine cmasim_recording cmasim_render cmasim_stress
                      cmasim_verify ${bullet})
  cmasim_forbid_links(cmasim_engine cmasim_recording cmasim_render cmasim_stress cmasim_verify)
  cmasim_forbid_links(cmasim_recording cmasim_render cmasim_stress cmasim_verify)
  cmasim_forbid_links(cmasim_render cmasim_engine cmasim_recording cmasim_stress ${bullet})
  cmasim_forbid_links(cmasim_stress cmasim_render)
  # Perception reads a world and its state and answers the engine through ObstacleSource: it
  # never steps one, draws its depth with the CPU caster (no OpenGL), and nothing below it sees
  # the sensors or OpenCV.
  cmasim_forbid_links(cmasim_perception cmasim_engine cmasim_recording cmasim_stress
                      cmasim_verify cmasim_render ${bullet})
  foreach(runtime cmasim_planner cmasim_verify cmasim_spec cmasim_engine cmasim_recording
                  cmasim_render cmasim_export)
    cmasim_forbid_links(${runtime} cmasim_perception cmasim_perception_figures cmasim_opencv)
  endforeach()
  cmasim_forbid_links(cmasim_run_job cmasim_perception_figures)
  # The tools on top: no runtime library reaches them (stress may spawn through batch), and
  # batch/ knows nothing of worlds.
  foreach(runtime cmasim_planner cmasim_verify cmasim_spec cmasim_engine cmasim_recording
                  cmasim_render)
    cmasim_forbid_links(${runtime} cmasim_export cmasim_web cmasim_sweep cmasim_batch)
  endforeach()
  cmasim_forbid_links(cmasim_stress cmasim_export cmasim_web cmasim_sweep)
  cmasim_forbid_links(cmasim_batch cmasim_planner cmasim_verify cmasim_spec cmasim_engine
                      cmasim_recording cmasim_render cmasim_stress cmasim_export cmasim_web
                      cmasim_sweep ${bullet})
  cmasim_forbid_links(cmasim_export cmasim_web cmasim_sweep)
  # The Python module drives the simulator through the libraries' public APIs, and none of the
  # command line's other machinery (stress, sweep, batch, web).
  cmasim_forbid_links(cmasim_python cmasim_stress cmasim_sweep cmasim_batch cmasim_web
                      cmasim_verify)
  cmasim_forbid_links(cmasim_run_job cmasim_stress cmasim_sweep cmasim_batch cmasim_web
                      cmasim_verify)
endfunction()
