# The objects of the lanes' run loop compiled for wider instruction sets than the baseline
# (lib/runner/src/lockstep_avx2.cpp, lockstep_avx512.cpp, and the baseline's lockstep_sse2.cpp)
# must define no function the rest of the program may share with them: the linker keeps one copy
# of an inline function defined in several objects, and a copy compiled for AVX-512 would be the
# one a processor without it runs. Every symbol they define is of their own lane types
# (model::Lanes<W, T>, model::LaneMask<W, T>) or their entry points.
#   cmake -DNM=nm -DOBJECTS="a.o|b.o" -P lockstep_isolation.cmake
string(REPLACE "|" ";" OBJECTS "${OBJECTS}")
foreach(object IN LISTS OBJECTS)
  execute_process(COMMAND ${NM} -C --defined-only ${object} OUTPUT_VARIABLE symbols
                  RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR "${NM} could not read ${object}")
  endif()
  string(REPLACE "\n" ";" lines "${symbols}")
  set(count 0)
  foreach(line IN LISTS lines)
    # Only symbols another object can bind to: global (T, D, B, R), weak (W, V) and unique (u).
    if(NOT line MATCHES "^[0-9a-f]+ [TDBRWVu] ")
      continue()
    endif()
    math(EXPR count "${count} + 1")
    if(line MATCHES "Lanes<|LaneMask<|aic::runner::detail::lockstep_(sse2|avx2|avx512)\\(")
      continue()
    endif()
    message(FATAL_ERROR "${object} defines a symbol the rest of the program may share:\n  "
                        "${line}\nkeep it out of the lanes' objects (lockstep_kernels.hpp)")
  endforeach()
  if(count EQUAL 0)
    message(FATAL_ERROR "${object}: no symbols read")
  endif()
endforeach()
message(STATUS "the lanes' objects define only symbols of their own")
