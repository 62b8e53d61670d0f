# Warnings are set per target (never through CMAKE_CXX_FLAGS) so that consumers and third-party
# code are not affected. HE_WERROR turns them into errors (the test script sets it).
option(HE_WERROR "Treat warnings as errors" OFF)
function(he_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
                                           -Wformat=2)
  if(HE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
