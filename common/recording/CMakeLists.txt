# ilm_recording: the JSON-lines log format shared by ilm-localize, the sample-log generator, the
# perception adapter's replay and the monitor's recordings. Core + nlohmann-json; the camera
# frames' types from ilm_camera_frame.
add_library(ilm_recording STATIC src/jsonl_log.cpp)
target_include_directories(ilm_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilm_recording PUBLIC ilm_core ilm_camera_frame nlohmann_json::nlohmann_json PRIVATE ilm_warnings)
