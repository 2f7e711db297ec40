# A project outside this tree that uses the installed package, as a user's would.
cmake_minimum_required(VERSION 3.16)
project(compliant_consumer LANGUAGES CXX)
find_package(compliant_control REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE compliant::control)
