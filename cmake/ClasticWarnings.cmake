# Warnings for Clastic's own targets (not for third-party headers, which are SYSTEM includes).
function(clastic_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor
                                           # GCC 12 false positive on std::string concatenation
                                           $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endfunction()
