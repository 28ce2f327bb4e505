# gcm_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One folder, one library target gcm_NAME with the alias gcm::NAME and its own
# include root NAME/include, so that a module can include only what it links.
function(gcm_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(gcm_${name} ${ARG_SOURCES})
  add_library(gcm::${name} ALIAS gcm_${name})
  set_target_properties(gcm_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME gcm_${name}
                                                 POSITION_INDEPENDENT_CODE ON)
  target_include_directories(gcm_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(gcm_${name} PUBLIC cxx_std_20)
  target_link_libraries(gcm_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  gcm_set_warnings(gcm_${name})
  install(TARGETS gcm_${name} EXPORT gcmTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

function(gcm_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(GCM_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
