# A project that uses an installed kinema the way a user would.
cmake_minimum_required(VERSION 3.20)
project(kinema_consumer LANGUAGES CXX)
find_package(kinema REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE kinema::kinema)
