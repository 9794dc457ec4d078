# The sanitizer builds (presets debug-asan and tsan). Included by the top-level CMakeLists.txt
# before the parts are added; adcs_sanitizers_finalize() runs after them.
#   ADCS_SANITIZE=ON         AddressSanitizer + UndefinedBehaviorSanitizer
#   ADCS_SANITIZE_THREAD=ON  ThreadSanitizer
# The run-time options (suppression files in deploy/sanitizers/) are set by the test presets'
# environment, so that ctest --preset <name> and every process a test starts (the rig
# processes, the user-mode Linux guest of the vcan tests) get them.

option(ADCS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ADCS_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)

if(ADCS_SANITIZE AND ADCS_SANITIZE_THREAD)
  message(FATAL_ERROR "ADCS_SANITIZE and ADCS_SANITIZE_THREAD exclude each other (ASan and TSan "
                      "cannot share a process)")
endif()

if(ADCS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(ADCS_SANITIZE_THREAD)
  # Only this project's code is instrumented: Fast DDS, libstdc++ and the other Debian
  # libraries are not (their locks are seen through the pthread interceptors, their atomics
  # are not; see deploy/sanitizers/tsan.supp).
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Every executable target under `dir`, recursively.
function(_adcs_executables dir out)
  set(found)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      list(APPEND found ${t})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    _adcs_executables(${sub} sub_found)
    list(APPEND found ${sub_found})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

# After every part was added (the last call of the top-level CMakeLists.txt): the sanitizer
# pieces of deploy/sanitizers/ (its CMakeLists.txt), last so that they see every target and,
# at ctest time, every test.
function(adcs_sanitizers_finalize)
  if(ADCS_SANITIZE OR ADCS_SANITIZE_THREAD)
    add_subdirectory(${PROJECT_SOURCE_DIR}/deploy/sanitizers ${PROJECT_BINARY_DIR}/sanitizers)
  endif()
endfunction()
