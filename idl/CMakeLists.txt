# The wire contract: generated types (compiled once, here) plus QoS, DDS
# configuration and sample validation, as one static library: tiltwin_wire.
# idlc_generate makes an INTERFACE library that would compile the generated
# .c into every consumer; linking it PRIVATE here compiles it only once.
idlc_generate(TARGET tiltwin_idl_gen FILES tiltwin.idl WARNINGS no-implicit-extensibility)

add_library(tiltwin_wire STATIC tw_qos.c tw_dds.c tw_shard.c tw_validate.c tw_fields.c tw_traj.c)
target_link_libraries(tiltwin_wire PRIVATE tiltwin_idl_gen PUBLIC tiltwin_base CycloneDDS::ddsc m)
target_include_directories(tiltwin_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
