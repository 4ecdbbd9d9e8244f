# A program built against an installed covsim (tests/install/install_test.cmake builds it):
#   cmake -S tests/install/consumer -B <dir> -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(covsim_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(covsim 0.1 REQUIRED)
message(STATUS "covsim ${covsim_VERSION} from ${covsim_DIR}, assets in ${covsim_ASSET_DIR}")

add_executable(covsim_consumer main.cpp)
target_link_libraries(covsim_consumer PRIVATE covsim::app)
