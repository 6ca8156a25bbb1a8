find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# The monitor's logic and its live view: a library of its own, so that tests/unit can test the view.
add_library(ilm_monitor_app STATIC monitor_app.cpp report.cpp recovery_report.cpp live_view.cpp team_tracks.cpp)
target_include_directories(ilm_monitor_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilm_monitor_app PUBLIC ilm_core ilm_recording ilm_dds nlohmann_json::nlohmann_json
                                      PRIVATE ilm_warnings)
# The page and the Foxglove server (web_view.cpp, foxglove_channels.cpp) and the replay of a run.
add_executable(ilm-monitor main.cpp monitor_service.cpp figure.cpp web_view.cpp foxglove_channels.cpp
                           replay_player.cpp replay_service.cpp)
ilm_embed_web_files(ilm-monitor ${CMAKE_CURRENT_SOURCE_DIR}/web index.html live_view.css live_view.js)
# OpenCV's headers are system headers here, so the project's warnings stay on our code only.
target_include_directories(ilm-monitor SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ilm-monitor PRIVATE ilm_monitor_app ilm_core ilm_config ilm_recording ilm_dds ilm_mcap ilm_web
                                          opencv_core opencv_imgproc opencv_imgcodecs CLI11::CLI11 spdlog::spdlog
                                          nlohmann_json::nlohmann_json ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-monitor)
