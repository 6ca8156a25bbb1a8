find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(ilm-monitor main.cpp monitor_app.cpp monitor_service.cpp report.cpp recovery_report.cpp figure.cpp live_view.cpp team_tracks.cpp web_view.cpp foxglove_channels.cpp
                           replay_player.cpp replay_service.cpp)
ilm_embed_web_files(ilm-monitor ${CMAKE_CURRENT_SOURCE_DIR}/web index.html live_view.css live_view.js)
# OpenCV's headers are system headers here, so the project's warnings stay on our code only.
target_include_directories(ilm-monitor SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ilm-monitor PRIVATE ilm_core ilm_config ilm_recording ilm_dds ilm_mcap ilm_web opencv_core opencv_imgproc
                                          opencv_imgcodecs CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json
                                          ilm_warnings)
set_property(GLOBAL APPEND PROPERTY ILM_SERVICE_TARGETS ilm-monitor)
