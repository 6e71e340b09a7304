# A project outside illum that uses the installed package, as a user's would: run.sh installs
# illum into a prefix, then configures and builds this against that prefix only.
cmake_minimum_required(VERSION 3.25)
project(illum_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(illum 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE illum::illum)
