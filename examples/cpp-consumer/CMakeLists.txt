# A program that uses an installed mscale:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<the prefix mscale was installed to> && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(mscale_consumer LANGUAGES CXX)

find_package(mscale CONFIG REQUIRED)

add_executable(mscale_consumer main.cpp)
target_link_libraries(mscale_consumer PRIVATE mscale::mscale)
