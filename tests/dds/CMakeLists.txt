# common/dds with real participants, apart from the rig's processes (label unit).
if(NOT ADCS_BUILD_RIG)
  return()
endif()
# DDS Security (deploy/security/): the PKI of deploy/security/make-pki.sh in a temporary folder,
# real participants with Fast DDS's builtin plugins; DDS domains 40..43 (no other test uses them).
adcs_add_gtest(adcs_security_tests LABEL unit TIMEOUT 120
  SOURCES security_test.cpp
  LIBS adcs_dds adcs_test_eventually)
target_compile_definitions(adcs_security_tests PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Under ASan: Fast DDS 2.9.1 leaks a certificate per retried handshake with an identity of another
# CA (AnIdentityFromAnotherCaIsNotAdmitted); deploy/sanitizers/lsan.supp suppresses that one
# function. Its frames are found only with the slow unwinder (libcrypto keeps no frame pointers),
# so this binary alone runs with it.
if(ADCS_SANITIZE)
  set(_lsan ${CMAKE_CURRENT_BINARY_DIR}/adcs_security_tests_lsan.cmake)
  file(WRITE ${_lsan}
       "if(DEFINED adcs_security_tests_TESTS)\n"
       "  set_tests_properties(\${adcs_security_tests_TESTS} PROPERTIES ENVIRONMENT\n"
       "    \"LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/deploy/sanitizers/lsan.supp:fast_unwind_on_malloc=0\")\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_lsan})
endif()
# One DDS partition per satellite (deploy/RIG.md "Many satellites"): real participants on DDS
# domain 88 (no other test uses it).
adcs_add_gtest(adcs_partition_tests LABEL unit TIMEOUT 60
  SOURCES partition_test.cpp
  LIBS adcs_dds adcs_test_eventually)
target_compile_definitions(adcs_partition_tests PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
