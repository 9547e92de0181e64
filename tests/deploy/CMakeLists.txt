# What the robot gets installed: paths under the install prefix, the unit's device classes.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(name IN ITEMS install_puts_everything_under_the_prefix
                      unit_allows_every_configured_device_class)
  add_test(NAME deploy.${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_deploy.py ${name}
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endforeach()
