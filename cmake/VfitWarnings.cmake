# An interface target carrying the project's warning flags; every vfit target links it.
add_library(vfit_warnings INTERFACE)
target_compile_options(vfit_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-sign-compare)
