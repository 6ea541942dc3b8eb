# A project that uses an installed rayform: configure with
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=<rayform's install prefix>
cmake_minimum_required(VERSION 3.25)
project(rayform_consumer LANGUAGES CXX)

find_package(rayform 0.2 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rayform::certified rayform::reference)
