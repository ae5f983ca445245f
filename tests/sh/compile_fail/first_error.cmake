# Compiles SRC (which must not compile) with the real compiler CXX and
# checks that the compiler's first `error:` line contains the text after
# "// first error: " in SRC: the language's message comes first, not a list
# of candidate overloads. INCLUDES: include directories separated by '|'.
file(STRINGS "${SRC}" expect REGEX "^// first error: ")
string(REGEX REPLACE "^// first error: " "" expect "${expect}")
if(expect STREQUAL "")
  message(FATAL_ERROR "${SRC} has no '// first error: ' line")
endif()
string(REPLACE "|" ";" dirs "${INCLUDES}")
set(args)
foreach(dir IN LISTS dirs)
  list(APPEND args "-I${dir}")
endforeach()
execute_process(COMMAND "${CXX}" -std=c++20 -fsyntax-only -fdiagnostics-color=never ${args} "${SRC}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(rc EQUAL 0)
  message(FATAL_ERROR "${SRC} compiled, but it must not")
endif()
string(REGEX MATCH "[^\n]*error:[^\n]*" first "${out}")
string(FIND "${first}" "${expect}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the first error for ${SRC} is\n  ${first}\nexpected it to contain\n  ${expect}\n"
                      "full output:\n${out}")
endif()
