# A program outside the tree that links Clastic through find_package (the install test).
cmake_minimum_required(VERSION 3.25)
project(clastic_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Clastic REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE clastic::constitutive)
