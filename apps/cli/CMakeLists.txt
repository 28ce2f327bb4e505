# The command-line reader every program shares (command_line.hpp): one table of options
# per program, the same grammar, help layout, --version and exit statuses for all.
add_library(gcm_cli STATIC command_line.cpp number_option.cpp program.cpp)
add_library(gcm::cli ALIAS gcm_cli)
target_link_libraries(gcm_cli PUBLIC gcm::core PRIVATE gcm::io fmt::fmt)
target_include_directories(gcm_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
gcm_set_warnings(gcm_cli)
