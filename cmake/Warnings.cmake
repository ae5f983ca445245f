# sh_warnings(TARGET): the project's warning set, errors when SH_WERROR is on.
function(sh_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion $<$<BOOL:${SH_WERROR}>:-Werror>)
endfunction()
