# The hardware abstraction layer, the bottom of the tree (docs/ARCHITECTURE.md):
#   protocol/  the bus protocol, generated from excavator.dbc (OS-free, allocation-free)
#   can/       CAN bus backends: SocketCAN, the in-process virtual bus, fault injection, candump logs
#   io/        the ports: what a node (the controller firmware, the plant) sees of the hardware
#   link/      the ports implemented over a CAN bus and the protocol
#   os/        the Linux services a node process needs: clock, timer, real-time start-up, signals
# Nothing here includes firmware/, plant_sim/ or tools/ (tests/architecture checks it).
add_subdirectory(protocol)
add_subdirectory(can)

# Header-only: the port interfaces and the types that cross them. The node states are the enums
# generated from the DBC, hence the protocol library.
add_library(excavator_hal_io INTERFACE)
# BUILD_INTERFACE: installed, the headers are found where cmake/ExcavatorInstall.cmake puts them.
target_include_directories(excavator_hal_io INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(excavator_hal_io INTERFACE excavator_protocol Eigen3::Eigen)

add_library(excavator_hal_link STATIC link/controller_link.cpp link/plant_link.cpp link/link_support.cpp
            link/bus_round_trip.cpp link/frame_packing.cpp link/frame_send_queue.cpp)
target_link_libraries(excavator_hal_link PUBLIC excavator_hal_io excavator_protocol excavator_can)
excavator_target_defaults(excavator_hal_link)

add_library(excavator_hal_os STATIC os/monotonic_clock.cpp os/realtime_process.cpp os/periodic_timer.cpp
            os/stop_signal.cpp)
target_link_libraries(excavator_hal_os PUBLIC excavator_hal_io)
excavator_target_defaults(excavator_hal_os)

# Replaces malloc and operator new to count allocations; linked only into the programs and tests
# that prove their loop allocates nothing (hal/os/allocation_counter.hpp).
add_library(excavator_allocation_counter STATIC os/allocation_counter.cpp)
target_include_directories(excavator_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
excavator_target_defaults(excavator_allocation_counter)
