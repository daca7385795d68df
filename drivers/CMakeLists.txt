# Floor 2: the pure wire codecs of shared/PROTOCOLS.md (robotalk, probocom, motor controller),
# their sans-IO link state machines, and the gazecap capture format. Bytes in, typed frames or
# errors out, and back: no I/O, no clock, no logging, no exceptions (time is an argument).
file(GLOB gazed_drivers_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_drivers ${gazed_drivers_sources})
add_library(gazed::drivers ALIAS gazed_drivers)
target_include_directories(gazed_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# kinematics for the one Axis type (kinematics/axis.hpp; header only here), common for the
# enum name tables.
target_link_libraries(gazed_drivers PUBLIC gazed::kinematics gazed::common PRIVATE gazed_warnings)
target_compile_options(gazed_drivers PRIVATE -fno-exceptions)

# drivers/serial/ (serial lines and ptys on Asio) and any other subfolder with a CMakeLists.txt.
gazed_add_subfolders()
