find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_status test_status.cpp)
target_link_libraries(test_status PRIVATE medial_grasp_interfaces GTest::gtest_main)
medial_grasp_configure_target(test_status)
gtest_discover_tests(test_status DISCOVERY_MODE PRE_TEST)

# dds::publish_with_retry with a fake publisher (header only, no DDS traffic).
add_executable(test_write_retry test_write_retry.cpp)
target_link_libraries(test_write_retry PRIVATE medial_grasp_interfaces GTest::gtest_main)
medial_grasp_configure_target(test_write_retry)
gtest_discover_tests(test_write_retry DISCOVERY_MODE PRE_TEST)

# DDS layer tests (link medial_grasp_dds).
foreach(test_name test_cdr_roundtrip test_cdr_corruption test_qos test_domain_id test_message_bounds
                  test_participant test_dds_loopback)
  add_executable(${test_name} ${test_name}.cpp)
  target_link_libraries(${test_name} PRIVATE medial_grasp_dds GTest::gtest_main)
  medial_grasp_configure_target(${test_name})
endforeach()
target_compile_definitions(test_message_bounds PRIVATE
  MEDIAL_GRASP_INTERFACES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Second process of the loopback test.
add_executable(dds_peer dds_peer.cpp)
target_link_libraries(dds_peer PRIVATE medial_grasp_dds)
medial_grasp_configure_target(dds_peer)
add_dependencies(test_dds_loopback dds_peer)
target_compile_definitions(test_dds_loopback PRIVATE MEDIAL_GRASP_DDS_PEER="$<TARGET_FILE:dds_peer>")

foreach(test_name test_cdr_roundtrip test_cdr_corruption test_qos test_domain_id test_message_bounds)
  gtest_discover_tests(${test_name} DISCOVERY_MODE PRE_TEST)
endforeach()
# DDS tests use pid-derived domain ids; give discovery time. RUN_SERIAL: their timeouts and
# 40 % loss repairs are measured on an otherwise idle machine when ctest runs with -j.
gtest_discover_tests(test_participant DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)
gtest_discover_tests(test_dds_loopback DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

# DDS-Security: two keystores (the project's and a foreign CA's) made by scripts/keystore in the
# build tree at test time (never committed), as a ctest fixture of every security test.
set(_keystore_script ${PROJECT_SOURCE_DIR}/../scripts/keystore)
set(_keystore_root ${CMAKE_CURRENT_BINARY_DIR}/security_keystores)
add_test(NAME security_keystore_a COMMAND ${_keystore_script} create ${_keystore_root}/a)
add_test(NAME security_keystore_b COMMAND ${_keystore_script} create ${_keystore_root}/b
         --enclaves /medial_grasp/evaluator,/medial_grasp/client)
set_tests_properties(security_keystore_a security_keystore_b PROPERTIES
  FIXTURES_SETUP security_keystores TIMEOUT 120)
add_executable(test_security test_security.cpp)
target_link_libraries(test_security PRIVATE medial_grasp_dds GTest::gtest_main)
medial_grasp_configure_target(test_security)
target_compile_definitions(test_security PRIVATE
  MEDIAL_GRASP_KEYSTORE_SCRIPT="${_keystore_script}"
  MEDIAL_GRASP_TEST_KEYSTORE_A="${_keystore_root}/a"
  MEDIAL_GRASP_TEST_KEYSTORE_B="${_keystore_root}/b")
# Authentication handshakes take a few seconds under load.
gtest_discover_tests(test_security DISCOVERY_MODE PRE_TEST
  PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED security_keystores RUN_SERIAL TRUE)
