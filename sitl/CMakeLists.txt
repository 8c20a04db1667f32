# quadwind_sitl: PX4's and ArduPilot's simulator protocols over the io library and the core
# (docs/sitl.md): MAVLink framing (mavlink.c), the autopilot's sensors (apsense.c), the motor
# map (motors.c), the keys sitl.* (config.c), one bridged flight (flight.c), the sockets
# (net.c) and the two bridges (px4.c, ardupilot.c). Public header: include/quadwind/sitl.h.
add_library(quadwind_sitl STATIC
  mavlink.c apsense.c motors.c config.c flight.c net.c px4.c ardupilot.c)
target_include_directories(quadwind_sitl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(quadwind_sitl PUBLIC quadwind_io m)

# the bridge's speed: one vehicle in lockstep with a peer that answers at once, on threads
# over the loopback (docs/performance.md, "The SITL bridges")
add_executable(quadwind-bench-sitl bench_sitl.c)
target_link_libraries(quadwind-bench-sitl PRIVATE quadwind_sitl Threads::Threads)
set_target_properties(quadwind-bench-sitl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
