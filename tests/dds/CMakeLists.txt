# common/dds with real participants, apart from the rig's processes (label unit).
if(NOT ADCS_BUILD_RIG)
  return()
endif()
# DDS Security (deploy/security/): the PKI of deploy/security/make-pki.sh in a temporary folder,
# real participants with Fast DDS's builtin plugins; DDS domains 40..43 (no other test uses them).
adcs_add_gtest(adcs_security_tests LABEL unit TIMEOUT 120
  SOURCES security_test.cpp
  LIBS adcs_dds)
target_compile_definitions(adcs_security_tests PRIVATE ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
