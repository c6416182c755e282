# cdr-geodetic: writes the geodetic form of an ENU request file (the tool
# behind clients/scenarios/paper-geodetic, scripts/make_geodetic_scenarios.sh).
add_executable(cdr-geodetic main.cc)
target_link_libraries(cdr-geodetic PRIVATE cdr::version cdr::api CLI11::CLI11)
