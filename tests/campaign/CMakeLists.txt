# tests/campaign: tiltwin-campaign on the smoke campaign (determinism across --jobs, hand-checked
# scores), malformed specs refused before anything runs, and a clean stop on SIGINT.
add_test(NAME test_campaign COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign.sh $<TARGET_FILE:tiltwin-campaign>
                                    ${PROJECT_SOURCE_DIR})
set_tests_properties(test_campaign PROPERTIES TIMEOUT 120)
tiltwin_unit_test(test_twc_score test_twc_score.c tiltwin_campaign)
# dds mode on loopback: refused specs, process faults through the real programs, Ctrl-C
tiltwin_next_domain(campaign_dds_domain)
add_test(NAME test_campaign_dds COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_dds.sh
                                        $<TARGET_FILE:tiltwin-campaign> ${PROJECT_SOURCE_DIR})
set_tests_properties(test_campaign_dds PROPERTIES TIMEOUT 120 ENVIRONMENT "TILTWIN_DOMAIN=${campaign_dds_domain}")
# dds mode on hosts simulated by network namespaces (root; 77 otherwise): the partition of a plant host
tiltwin_next_domain(campaign_netns_domain)
add_test(NAME test_campaign_netns COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_netns.sh
                                          $<TARGET_FILE:tiltwin-campaign> ${PROJECT_SOURCE_DIR})
set_tests_properties(test_campaign_netns PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
                     ENVIRONMENT "TILTWIN_DOMAIN=${campaign_netns_domain}")
