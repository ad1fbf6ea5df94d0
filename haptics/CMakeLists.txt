# The device layer (issue #6): the device interface, the PHANTOM backend (OpenHaptics HD through
# dlopen: nothing proprietary at build time), the simulated device, the servo thread and the
# force safety stage.
add_library(kenka_haptics
  src/force_safety.cpp
  src/input_devices.cpp
  src/phantom_device.cpp
  src/servo_stats.cpp
  src/servo_thread.cpp
  src/sim_device.cpp
)
target_include_directories(kenka_haptics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kenka_haptics PUBLIC kenka_core Threads::Threads ${CMAKE_DL_LIBS})
