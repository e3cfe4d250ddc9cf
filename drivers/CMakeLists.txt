add_subdirectory(serial)
add_subdirectory(laser)
add_subdirectory(odometry)
add_subdirectory(aravis)
