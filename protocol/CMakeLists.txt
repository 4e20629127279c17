# protocol/: the ARCOS framing and message codecs, freestanding C++ shared by firmware, simulator and host.
add_library(wmaze_protocol STATIC
  src/wire.cpp
  src/frame_decoder.cpp
  src/args.cpp
  src/fields.cpp
  src/commands.cpp
  src/packet_types.cpp
  src/sip.cpp
  src/config_packet.cpp
  src/server_packets.cpp
  src/ir_board.cpp)
add_library(wmaze::protocol ALIAS wmaze_protocol)
target_include_directories(wmaze_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(wmaze_protocol PUBLIC cxx_std_20)
wmaze_warnings(wmaze_protocol)
wmaze_freestanding(wmaze_protocol)

# Proof that protocol/ needs nothing from the C++ runtime or libc beyond mem*: its sources plus a check
# that instantiates every template, compiled freestanding. On the host it is linked as a shared object
# with -nostdlib and --no-undefined, so any heap, exception, RTTI or library call fails the link.
# In cross builds (toolchain/*.cmake) it is linked as a bare executable with -nostdlib -nostartfiles.
get_target_property(wmaze_protocol_sources wmaze_protocol SOURCES)
list(TRANSFORM wmaze_protocol_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
if(CMAKE_CROSSCOMPILING)
  # A bare image: no C library, no start files, only libgcc's helpers; any other call fails the link.
  add_executable(wmaze_protocol_freestanding_check ${wmaze_protocol_sources} src/freestanding_check.cpp)
  target_link_options(wmaze_protocol_freestanding_check PRIVATE
    -nostdlib -nostartfiles -Wl,--entry=wmaze_protocol_freestanding_check)
  target_link_libraries(wmaze_protocol_freestanding_check PRIVATE gcc)
  target_compile_definitions(wmaze_protocol_freestanding_check PRIVATE WMAZE_PROTOCOL_PROVIDE_MEM_FUNCTIONS)
else()
  add_library(wmaze_protocol_freestanding_check SHARED ${wmaze_protocol_sources} src/freestanding_check.cpp)
  target_link_options(wmaze_protocol_freestanding_check PRIVATE -nostdlib -Wl,--no-undefined)
  target_compile_definitions(wmaze_protocol_freestanding_check PRIVATE WMAZE_PROTOCOL_PROVIDE_MEM_FUNCTIONS)
endif()
target_include_directories(wmaze_protocol_freestanding_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(wmaze_protocol_freestanding_check PRIVATE -fno-stack-protector)
# Never instrumented (a sanitizer build, e.g. the asan preset, sets -fsanitize globally): the runtimes are exactly
# what this check proves protocol/ does not need, and -nostdlib leaves their symbols undefined.
target_compile_options(wmaze_protocol_freestanding_check PRIVATE -fno-sanitize=all)
target_link_options(wmaze_protocol_freestanding_check PRIVATE -fno-sanitize=all)
wmaze_warnings(wmaze_protocol_freestanding_check)
wmaze_freestanding(wmaze_protocol_freestanding_check)
