# A program that uses ringtune as a library, built against an installed ringtune:
#   cmake --install build --prefix /opt/ringtune
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=/opt/ringtune
#   cmake --build build-example && build-example/ringtune_example
cmake_minimum_required(VERSION 3.18)
project(ringtune_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ringtune REQUIRED)
add_executable(ringtune_example example.cc)
target_link_libraries(ringtune_example PRIVATE ringtune::ringtune)
# The program of the API reference's main page: a config, a batch evaluation and a short tune.
add_executable(ringtune_quickstart quickstart.cc)
target_link_libraries(ringtune_quickstart PRIVATE ringtune::ringtune)
# Compares its own Simulate() and Evaluate() results with the CLI's JSON, bit for bit: built with
# any flags (say -O3 -march=native -ffp-contract=fast), it must still get the CLI's bits.
add_executable(ringtune_bits bits.cc)
target_link_libraries(ringtune_bits PRIVATE ringtune::ringtune nlohmann_json::nlohmann_json)
