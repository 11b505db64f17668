# The hardware abstraction layer: the bus protocol (generated from excavator.dbc) and the CAN
# bus backends (SocketCAN, in-process virtual bus). The firmware sees only interfaces.
add_subdirectory(protocol)
add_subdirectory(can)

# The OS services of the Linux processes (clock, real-time start-up) and the links that turn
# bus frames into what the firmware and the plant see.
add_library(excavator_hal_os STATIC os/monotonic_clock.cpp os/realtime_process.cpp os/periodic_timer.cpp)
target_link_libraries(excavator_hal_os PUBLIC excavator_firmware excavator_plant)
excavator_target_defaults(excavator_hal_os)

add_library(excavator_hal_link STATIC link/controller_link.cpp link/plant_link.cpp link/link_support.cpp link/bus_round_trip.cpp link/frame_packing.cpp)
target_link_libraries(excavator_hal_link PUBLIC excavator_protocol excavator_can excavator_firmware excavator_plant)
excavator_target_defaults(excavator_hal_link)
