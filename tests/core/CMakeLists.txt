# Tests of the core libraries, one folder per library (core/<lib>).
# Shared helper: testing_encounters.h (header-only).
foreach(_lib common motion random prediction probability trellis search screening resolver sector validation
             tracking simulation)
  add_subdirectory(${_lib})
endforeach()
