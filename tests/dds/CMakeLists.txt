# Multi-process DDS tests of the wire contract: separate tw_probe processes
# exchange every topic over loopback (and across two network namespaces), with
# the project's QoS. Each test has its own domain id.
add_executable(tw_probe tw_probe.c)
target_link_libraries(tw_probe PRIVATE tiltwin_wire m)

set(TW_DDS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# tiltwin_dds_test(name script [args...]): a shell driver given the probe, a fresh domain id and the source tree.
function(tiltwin_dds_test name script)
  tiltwin_next_domain(dom)
  add_test(NAME ${name} COMMAND sh ${TW_DDS_DIR}/${script} $<TARGET_FILE:tw_probe> ${dom} ${PROJECT_SOURCE_DIR} ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77 LABELS dds)
endfunction()

tiltwin_dds_test(dds_fields_idl fields_idl.sh)
tiltwin_dds_test(dds_exchange exchange.sh)
tiltwin_dds_test(dds_late_joiner late_joiner.sh)
tiltwin_dds_test(dds_deadline deadline.sh)
tiltwin_dds_test(dds_liveliness liveliness.sh)
tiltwin_dds_test(dds_loopback_only loopback_only.sh)
tiltwin_dds_test(dds_uri_replaces uri_replaces.sh)
tiltwin_dds_test(dds_config_same config_same.sh)
tiltwin_dds_test(dds_multihost_netns multihost_netns.sh)
tiltwin_dds_test(dds_probe_bad_args probe_bad_args.sh)
tiltwin_dds_test(dds_many_participants many_participants.sh)

# The QoS contract, checked in one process (cmocka); its DDS cases use their own domain and tag.
tiltwin_unit_test(test_qos test_qos.c tiltwin_wire)
tiltwin_next_domain(qos_dom)
set_tests_properties(test_qos PROPERTIES ENVIRONMENT "TILTWIN_DOMAIN=${qos_dom}" TIMEOUT 60 LABELS dds)

# The shard rule and the partitions that carry it (idl/tw_shard.h); its DDS case uses its own domain and tag.
tiltwin_unit_test(test_shard test_shard.c tiltwin_wire)
tiltwin_next_domain(shard_dom)
set_tests_properties(test_shard PROPERTIES ENVIRONMENT "TILTWIN_DOMAIN=${shard_dom}" TIMEOUT 60 LABELS dds)

# The shared DDS options (tw_dds_option, TW_DDS_LONG_OPTIONS): pure, no DDS entity.
tiltwin_unit_test(test_dds_opts test_dds_opts.c tiltwin_wire)
