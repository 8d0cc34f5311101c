# Compiler settings shared by every cmasim target.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(CMASIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# cmasim_defaults(target): warnings as the project requires them, on our own code only.
function(cmasim_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  # No code reads errno after a math call; without this, every sqrt keeps a branch to the
  # library for negative inputs. Results are unchanged (IEEE sqrt is exact either way).
  target_compile_options(${target} PRIVATE -fno-math-errno)
  # GCC 12 reports false -Wrestrict overlaps inside std::string's inlined copies at -O3 and
  # under ASan (GCC bug 105329); the warning says nothing about our code there.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(CMASIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
