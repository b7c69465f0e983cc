# link: frame codec, message schema and serialisation, handshake, transports, endpoint (docs/icd.md).
fsvf_add_library(fsvf_link
  SOURCES
    crc32.cpp
    frame_codec.cpp
    schema.cpp
    message_codec.cpp
    handshake.cpp
    link_monitor.cpp
    transport.cpp
    link_spec.cpp
    link_recording.cpp
    link_endpoint.cpp
    icd.cpp
    link_stats_json.cpp
    realtime_health.cpp
  DEPS fsvf_common fsvf_run_record Boost::system fmt::fmt Threads::Threads nlohmann_json::nlohmann_json)

fsvf_add_test(link_codec_test SOURCES codec_test.cpp DEPS fsvf_link)
fsvf_add_test(link_channel_test SOURCES channel_test.cpp DEPS fsvf_link)
fsvf_add_test(link_schema_test SOURCES schema_test.cpp DEPS fsvf_link)
fsvf_add_test(link_transport_test SOURCES transport_test.cpp DEPS fsvf_link)
fsvf_add_test(link_icd_test SOURCES icd_test.cpp DEPS fsvf_link)
fsvf_add_test(link_health_test SOURCES realtime_health_test.cpp DEPS fsvf_link)
fsvf_add_test(link_sequence_test SOURCES sequence_tracker_test.cpp frame_freshness_test.cpp DEPS fsvf_link)
fsvf_add_executable(link_icd SOURCES tools/link_icd.cpp DEPS fsvf_link)
fsvf_add_executable(link_ping SOURCES tools/link_ping.cpp DEPS fsvf_link nlohmann_json::nlohmann_json)

# libFuzzer smoke run (clang, outside this gcc build): ~25 s build + 20 s fuzzing. Labelled fuzz and
# slow; CI may run scripts/fuzz --seconds 60 directly instead.
find_program(FSVF_CLANGXX clang++)
if(FSVF_CLANGXX)
  add_test(NAME link_fuzz_smoke
           COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fuzz --seconds 20 --build-dir ${CMAKE_BINARY_DIR}/fuzz
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(link_fuzz_smoke PROPERTIES LABELS "fuzz;slow" TIMEOUT 300)
endif()
