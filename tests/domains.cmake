# The DDS domain allocator (tests/domains.sh over tests/domains.txt), read at configure time: a
# malformed table, an owner listed twice or a range past domain 232 stops the configuration.
set(ILM_DOMAINS_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/domains.sh)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ILM_DOMAINS_SCRIPT}
                                                              ${CMAKE_CURRENT_LIST_DIR}/domains.txt)
execute_process(COMMAND sh ${ILM_DOMAINS_SCRIPT} OUTPUT_VARIABLE ilm_domain_ranges ERROR_VARIABLE ilm_domain_error
                RESULT_VARIABLE ilm_domain_failed)
if(NOT ilm_domain_failed EQUAL 0)
  message(FATAL_ERROR "tests/domains.txt: ${ilm_domain_error}")
endif()
string(REGEX REPLACE "\n$" "" ilm_domain_ranges "${ilm_domain_ranges}")
string(REPLACE "\n" ";" ilm_domain_ranges "${ilm_domain_ranges}")
set(ILM_DOMAIN_OWNERS "")
foreach(line ${ilm_domain_ranges})
  string(REPLACE " " ";" fields "${line}")
  list(GET fields 0 owner)
  list(GET fields 1 first)
  list(GET fields 2 count)
  set(ILM_DOMAINS_FIRST_${owner} ${first})
  set(ILM_DOMAINS_COUNT_${owner} ${count})
  list(APPEND ILM_DOMAIN_OWNERS ${owner})
endforeach()

# Gives test executable `target` its range: ILM_TEST_DOMAIN_FIRST and ILM_TEST_DOMAIN_COUNT, read
# by tests/integration/test_domains.hpp. A target the table does not list stops the configuration.
function(ilm_test_domains target)
  if(NOT DEFINED ILM_DOMAINS_FIRST_${target})
    message(FATAL_ERROR "tests/domains.txt gives no DDS domains to ${target}: add a line for it")
  endif()
  target_compile_definitions(${target} PRIVATE ILM_TEST_DOMAIN_FIRST=${ILM_DOMAINS_FIRST_${target}}
                                               ILM_TEST_DOMAIN_COUNT=${ILM_DOMAINS_COUNT_${target}})
endfunction()

# Every owner the table lists exists (a test target, with the services built; or a script), so
# that no stale line holds domains.
function(ilm_check_domain_owners)
  foreach(owner ${ILM_DOMAIN_OWNERS})
    if(owner MATCHES "/")
      if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${owner})
        message(FATAL_ERROR "tests/domains.txt lists ${owner}, which does not exist")
      endif()
    elseif(ILM_BUILD_SERVICES AND NOT TARGET ${owner})
      message(FATAL_ERROR "tests/domains.txt lists ${owner}, which is no test target")
    endif()
  endforeach()
endfunction()
